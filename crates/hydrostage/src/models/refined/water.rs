//! The refined model's water phase: unsteady outflow under apparent gravity with the
//! water's inertance (mend 2), its quasi-steady limit, and the paper's form (mend 2 off).
//!
//! For a cylinder of inner area A_i, water height `h = m_w/(ρ A_i)` and `r = A_e'/A_i`
//! (`A_e' = C_d A_e` the jet's effective area, mend 3), the outlet velocity u obeys the
//! unsteady Bernoulli equation `B du/dt + ½ (1 − r²) u² = (P − P_a)/ρ + (g + a) h` with
//! inertance length `B = h r + L_n`, the thrust is `F = ρ A_e' u² (1 − r) + m_w r du/dt`,
//! and `M a = F − D − M g`; both are linear in `(a, du/dt)` and solved in closed form at
//! every evaluation (`docs/models/refined.md` has the derivation).

use super::{Refined, GAS_PRESSURE, MIN_INERTANCE, WATER_MASS};
use crate::models::state::Tank;
use crate::vehicle::{Environment, Stage};

/// The vehicle as the water-phase forms see it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Body {
    /// Mass, kg.
    pub(super) mass: f64,
    /// Drag, N.
    pub(super) drag: f64,
    /// Force that does not depend on the outflow: `P_a A_e` with mend 1 off, N.
    pub(super) extra_thrust: f64,
    /// Resting on the pad.
    pub(super) on_pad: bool,
    /// Held fixed (a test stand): the body does not move (a = 0), whatever the forces.
    pub(super) held: bool,
}

/// The outflow of the water phase.
#[derive(Debug, Clone, Copy)]
pub(super) struct WaterFlow {
    pub(super) thrust: f64,
    pub(super) u: f64,
    pub(super) u_dot: f64,
}

/// The constant factors of a stage's water phase, worked out once per firing stage (in
/// [`StageGas`]) for the right-hand side, so that an evaluation multiplies where it would
/// divide (a division is several multiplications' worth of the chain of right-hand sides
/// an adaptive step is; the event functions work these out as they go).
#[derive(Debug, Clone, Copy)]
pub(super) struct WaterConstants {
    /// Effective outlet area `C_d A_e`, m².
    pub(super) area: f64,
    /// Effective area ratio `r = C_d A_e / A_i`.
    pub(super) r: f64,
    /// `1 − r²`.
    pub(super) one_r2: f64,
    /// `1 / (1 − r²)`.
    pub(super) per_one_r2: f64,
    /// `1 / (ρ A_i)`: the water height per kg, m/kg.
    pub(super) head_per_kg: f64,
    /// `1 / ρ`, m³/kg.
    pub(super) per_rho: f64,
    /// Bottle volume Ψ_b, m³.
    pub(super) bottle_volume: f64,
    /// The floor of the gas volume, m³ (see [`Refined::gas_volume`]).
    pub(super) min_gas_volume: f64,
}

/// The water and gas of a stage in the water phase.
#[derive(Debug, Clone, Copy)]
pub(super) struct Column {
    /// Gas pressure, Pa.
    pub(super) pressure: f64,
    /// Water mass, kg (not clamped: trial stages may pass the end of the phase).
    pub(super) water: f64,
    /// Water height, m.
    pub(super) head: f64,
    /// `(P − P_a)/ρ + g h`, m²/s².
    pub(super) drive: f64,
    /// Effective outlet area, m².
    pub(super) area: f64,
    /// Effective area ratio r.
    pub(super) r: f64,
    /// `1 − r²`.
    pub(super) one_r2: f64,
    /// `1 / (1 − r²)`.
    pub(super) per_one_r2: f64,
    /// `1 / Ψ`, 1/m³, Ψ the gas volume.
    pub(super) per_volume: f64,
    /// `1 / ρ`, m³/kg.
    pub(super) per_rho: f64,
}

impl Refined {
    /// The constant factors of the water phase of `stage`.
    #[inline]
    pub(super) fn water_constants(&self, stage: &Stage, env: &Environment) -> WaterConstants {
        let (area, r) = self.water_outlet(stage);
        let one_r2 = 1.0 - r * r;
        WaterConstants {
            area,
            r,
            one_r2,
            per_one_r2: 1.0 / one_r2,
            head_per_kg: 1.0 / (env.water_density * stage.inner_area()),
            per_rho: 1.0 / env.water_density,
            bottle_volume: stage.bottle_volume(),
            min_gas_volume: 1e-9 * stage.bottle_volume(),
        }
    }

    /// The column of a tank that holds its water (see [`holds_water`]).
    #[inline]
    pub(super) fn column(&self, stage: &Stage, env: &Environment, tank: &Tank) -> Column {
        Self::column_of(&self.water_constants(stage, env), env, tank)
    }

    /// [`Self::column`] from the stage's constant factors.
    #[inline(always)]
    pub(super) fn column_of(w: &WaterConstants, env: &Environment, tank: &Tank) -> Column {
        let water = tank[WATER_MASS];
        // Self::gas_volume, with the constants at hand.
        let gas_volume = (w.bottle_volume - water * w.per_rho).max(w.min_gas_volume);
        let pressure = tank[GAS_PRESSURE];
        let head = water * w.head_per_kg;
        Column {
            pressure,
            water,
            head,
            drive: (pressure - env.ambient_pressure) * w.per_rho + env.gravity * head,
            area: w.area,
            r: w.r,
            one_r2: w.one_r2,
            per_one_r2: w.per_one_r2,
            per_volume: 1.0 / gas_volume,
            per_rho: w.per_rho,
        }
    }

    /// Inertance length `B = h r + L_n`, m.
    #[inline]
    pub(super) fn inertance(stage: &Stage, col: &Column) -> f64 {
        (col.head * col.r + stage.neck_length()).max(MIN_INERTANCE)
    }

    /// The unsteady form: `(a, du/dt)` from the two linear equations, at outlet velocity u.
    #[inline]
    pub(super) fn unsteady(
        &self,
        stage: &Stage,
        env: &Environment,
        col: &Column,
        body: &Body,
        u: f64,
    ) -> WaterFlow {
        let rho = env.water_density;
        let b = Self::inertance(stage, col);
        // Off the chain to a: the division by B waits for nothing else.
        let per_b = 1.0 / b;
        let mr = col.water * col.r;
        // u|u| rather than u²: the same for the outflow, and a smooth continuation through
        // u = 0, where the phase ends.
        let u2 = u * u.abs();
        let jet = rho * col.area * (1.0 - col.r) * u2;
        let loss = 0.5 * col.one_r2 * u2;
        // The force balance with c = m_w r / B, multiplied through by B, so that a waits for
        // one division rather than two:
        // a = (B (F_jet + F_x − D − M g) + m_w r (drive − loss)) / (M B − m_w r h), where
        // M B − m_w r h >= (M − m_w) B > 0 (m_w r h <= m_w B).
        let rest = jet + body.extra_thrust - body.drag - body.mass * env.gravity;
        let a_free = (b * rest + mr * (col.drive - loss)) / (body.mass * b - mr * col.head);
        let a = if body.held || (body.on_pad && a_free <= 0.0) {
            0.0
        } else {
            a_free
        };
        let u_dot = (col.drive + a * col.head - loss) * per_b;
        WaterFlow {
            thrust: jet + mr * u_dot + body.extra_thrust,
            u,
            u_dot,
        }
    }

    /// `−(n P A_e'/(ρ Ψ) + g r)/(1 − r²)` and the coefficient of a in the quasi-steady
    /// `du/dt`: `u_dot = s0 + s1 a`.
    #[inline]
    pub(super) fn quasi_steady_rate(&self, env: &Environment, col: &Column) -> (f64, f64) {
        let expansion =
            self.polytropic_exponent * col.pressure * col.area * col.per_rho * col.per_volume;
        (
            -(expansion + env.gravity * col.r) * col.per_one_r2,
            -col.r * col.per_one_r2,
        )
    }

    /// The quasi-steady form: u² and a together.
    #[inline]
    pub(super) fn quasi_steady(
        &self,
        stage: &Stage,
        env: &Environment,
        col: &Column,
        body: &Body,
    ) -> WaterFlow {
        let jet = env.water_density * col.area * (1.0 - col.r);
        // u² = q0 + q1 a; m_w r du/dt = m_w r (s0 + s1 a), or m_w r c0 u² at the bound.
        let (q0, q1) = (
            2.0 * col.drive * col.per_one_r2,
            2.0 * col.head * col.per_one_r2,
        );
        let (s0, s1) = self.quasi_steady_rate(env, col);
        let b = Self::inertance(stage, col);
        let c0 = -0.5 * col.one_r2 / b;
        // The unsteady Bernoulli equation gives u² = q0 + q1 a − 2 B u̇/(1 − r²) exactly;
        // the quasi-steady form puts the quasi-steady rate s0 + s1 a for u̇ there: the
        // outflow's lag behind its steady value to first order in τ (u − u_qs ≈ −τ u̇_qs),
        // so that the switch from the unsteady form costs the flight a term of order τ²
        // rather than τ.
        let lag = 2.0 * b * col.per_one_r2;
        let (l0, l1) = (q0 - lag * s0, q1 - lag * s1);
        let mr = col.water * col.r;
        let base = body.extra_thrust - body.drag - body.mass * env.gravity;
        // Both denominators are positive: M − 2 m_w r/(1 + r) + m_w r²/(1 − r²) (less the
        // lag's share, of the order of m_w r² B/h: small beside M − m_w > 0) and
        // M − 2 m_w r/(1 + r) + m_w r h/B, each more than M − m_w > 0.
        let chain = (jet * l0 + mr * s0 + base) / (body.mass - jet * l1 - mr * s1);
        let (a_free, mut lagged) = if s0 + s1 * chain >= c0 * (q0 + q1 * chain) {
            (chain, true)
        } else {
            (
                ((jet + mr * c0) * q0 + base) / (body.mass - (jet + mr * c0) * q1),
                false,
            )
        };
        let a = if body.held {
            // Held at a = 0: the bound is judged there.
            lagged = s0 >= c0 * q0;
            0.0
        } else if body.on_pad && a_free <= 0.0 {
            0.0
        } else {
            a_free
        };
        let q = if lagged { l0 + l1 * a } else { q0 + q1 * a };
        if q > 0.0 {
            let u_dot = (s0 + s1 * a).max(c0 * q);
            WaterFlow {
                thrust: jet * q + mr * u_dot + body.extra_thrust,
                u: q.sqrt(),
                u_dot,
            }
        } else {
            // Stalled: the drive cannot push the water out (see the type's docs).
            WaterFlow {
                thrust: body.extra_thrust,
                u: 0.0,
                u_dot: 0.0,
            }
        }
    }

    /// The paper's water phase (mend 2 off): Eq. (11) with g, v̇_e by the chain rule.
    #[inline]
    pub(super) fn paper_water(&self, env: &Environment, col: &Column, body: &Body) -> WaterFlow {
        let q = (2.0 * col.drive * col.per_one_r2).max(0.0);
        let u = q.sqrt();
        // The chain-rule rate even where the drive has run out (u = 0): the phase ends
        // there, and an integrator's trial stages just past it then see the thrust go on
        // continuously rather than jump (chang_weng sets it to 0, a jump that can lift a
        // stage off the pad in a trial stage).
        let u_dot = self.quasi_steady_rate(env, col).0;
        let jet = env.water_density * col.area * (1.0 - col.r);
        WaterFlow {
            thrust: jet * q + col.water * col.r * u_dot + body.extra_thrust,
            u,
            u_dot,
        }
    }

    /// The quasi-steady outlet velocity with apparent gravity g, m/s (0 without drive).
    #[inline]
    pub(super) fn static_velocity(col: &Column) -> f64 {
        // Clamped at 0: no outflow where the drive is not positive.
        (2.0 * col.drive * col.per_one_r2).max(0.0).sqrt()
    }
}
