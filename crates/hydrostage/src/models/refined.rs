//! The refined model of `shared/docs/refined-model.md`: the paper's structure (stages, check
//! valve, water phase, air phase, coast) with seven mends, each of which can be switched off
//! alone ([`Mends`]); with a mend off, that aspect falls back to the paper's treatment as in
//! [`super::chang_weng`] (its Δt → 0 limit).
//!
//! Each choice the spec leaves open is marked **Choice:** below.
//!
//! # Tank slots
//!
//! `[m_w (kg of water), slot 1, slot 2]`, where slot 1 is
//!
//! - while the stage holds its water (the water phases, and a stage waiting or coasting
//!   with water in it): the gas pressure P, Pa, with `dP/dt = −n P (dΨ/dt)/Ψ` (the gas law
//!   `P Ψ^n` const differentiated, `Ψ = Ψ_b − m_w/ρ`). The gas mass does not change while
//!   the water is in (no gas leaves), so it is the charge's; and carrying P spares a
//!   `powf` at every evaluation (it was a fifth of a flight's time), at the cost of P
//!   keeping the gas law only to within the integrator's tolerance (Euler: to O(dt));
//! - after the water: m_a, kg of gas in the bottle;
//!
//! and slot 2 is
//!
//! - in the water phase ([`Phase::Water`], mend 2 on): the outlet velocity u, m/s, a state
//!   that starts at 0;
//! - in the quasi-steady water phase ([`Phase::WaterQuasiSteady`]) and in the paper's
//!   water phase (mend 2 off): unused (frozen; u is algebraic);
//! - in the air phase: `σ = √(P − P_a)`, √Pa. Near the end of the air phase the outflow goes
//!   as `√(P − P_a)`, so `dP/dt` has an unbounded derivative where the phase ends and an
//!   integrator in P (or in m_a) shrinks its step to nothing there; in σ the equations are
//!   smooth and σ crosses zero at a finite slope (the device of `chang_weng`'s limit).
//!   `m_a` is integrated alongside with `dm_a/dt = −ṁ`, so that the vehicle's mass loses
//!   exactly the recorded mass flow; `P` and `m_a` keep the isentropic relation to within
//!   the integrator's tolerance.
//!
//! In the water phase the gas mass does not change (no gas leaves), and the pressure
//! follows the gas volume `Ψ = Ψ_b − m_w/ρ` by the gas law (mend 4), as slot 1.
//!
//! # Sources
//!
//! Chang & Weng (the paper, `shared/paper/`); Prusa, "Hydrodynamics of a water rocket",
//! SIAM Review 42(4), 2000; Gommes, "A more thorough analysis of water rockets", Am. J.
//! Phys. 78(3), 2010 (unsteady outflow, apparent gravity); Barrio-Perotti et al., Eur. J.
//! Phys. 31, 2010 (the air phase); Wheeler, "Modeling the thrust phase", BYU, 2002 (choked
//! blow-down); Romanelli et al., arXiv:1211.1923 (polytropic exponent).

use super::{Evaluation, Model, PhaseEnd, Segment, TankView};
use crate::flight::ballistic::Ballistic;
use crate::flight::settings::Mends;
use crate::flight::state::tank_of;
use crate::flight::{
    IntegratorKind, Phase, SimulationSettings, StateVec, Tank, HEIGHT, TANK, VELOCITY,
};
use crate::physics::compressible::{self, IdealGas};
use crate::physics::drag::drag_force;
use crate::vehicle::{Environment, Stage};

const WATER_MASS: usize = 0;
/// m_a after the water phase (see the module docs).
const GAS_MASS: usize = 1;
/// P while the stage holds its water (the same slot as [`GAS_MASS`]).
const GAS_PRESSURE: usize = 1;
/// u in the water phase, σ = √(P − P_a) in the air phase.
const OUTLET: usize = 2;

/// Scale of the outlet velocity u, m/s: the absolute tolerance of u, and the unit of the
/// flow-stop event function.
const VELOCITY_SCALE: f64 = 10.0;

/// Scale of u for the adaptive integrator's absolute tolerance, m/s (`atol` times this).
/// Far above u itself, so that u's own error, not its share of the flight's, is what this
/// loosens: u is a fast state that forgets its errors (an error in it decays within the
/// relaxation time τ), and what it leaves on the flight is the column's momentum
/// `m_w r u`, a fraction r of the jet's. At 10 m/s (the scale of the events) u alone set
/// the steps of every start-up transient; at 1000 m/s, over 135 rockets around Table 1
/// (`examples/tolerance_scan`), the flights take 9 % fewer evaluations and the apogee
/// errors stay where they were (mean 0.056 → 0.057 mm, worst 0.51 mm; Table 1's 0.014 mm).
/// (A looser V instead, whose tolerance is all absolute while the vehicle is near rest,
/// saved 6 % more and cost Table 1 0.3 mm.)
const OUTLET_ERROR_SCALE: f64 = 1000.0;

/// The first step of a start-up transient at the model's default tolerance, in its
/// relaxation times τ (see [`Model::first_step`]): about what the step control settles at
/// in the transient, 0.25 to 0.4 τ.
const START_UP_FIRST_STEP: f64 = 0.3;

/// The first step of the quasi-steady water phase and of the air phases at the model's
/// default tolerance, in units of the time the phase would take at its rates at the start
/// (see [`Model::first_step`]): as the paper model's (`chang_weng::WATER_FIRST_STEP`,
/// `AIR_FIRST_STEP`). Over 135 rockets around Table 1 (`examples/tolerance_scan`): 253.7 →
/// 247.6 evaluations a flight, the mean apogee error 0.057 → 0.020 mm and the worst 0.51 →
/// 0.09 mm; Table 1's error +0.019 mm (−0.014 mm before). (With 0.2 for the water: 245.9
/// evaluations, but Table 1 at −0.14 mm; 0.3 for all three: 237.6 evaluations, a mean
/// error of 0.098 mm.)
const WATER_FIRST_STEP: f64 = 0.15;
/// See [`WATER_FIRST_STEP`].
const AIR_FIRST_STEP: f64 = 0.2;

/// Smallest inertance length B used, m. B = h r + L_n reaches 0 only with the water (and
/// L_n = 0); trial stages of an integrator just past the end of the water phase may see it
/// at or below 0, where `du/dt = …/B` would be infinite. The quasi-steady switch normally
/// takes over long before (see [`Refined`]).
const MIN_INERTANCE: f64 = 1e-9;

/// The start-up transient is over when u is within this fraction of u_qs.
const SETTLED: f64 = 1e-3;

/// With an adaptive integrator, the start-up transient is resolved unless its relaxation
/// time is below this fraction of `quasi_steady_time`.
const START_UP_RESOLUTION: f64 = 1e-3;

/// The refined model. See the module documentation.
///
/// # Water phase (mend 2, unsteady outflow under apparent gravity)
///
/// For a cylinder of inner area A_i, water height `h = m_w/(ρ A_i)` and `r = A_e'/A_i`
/// (`A_e'` the effective outlet area, see below), the outlet velocity u obeys the unsteady
/// Bernoulli equation `B du/dt + ½ (1 − r²) u² = (P − P_a)/ρ + (g + a) h` with inertance
/// length `B = h r + L_n`, the thrust is `F = ρ A_e' u² (1 − r) + m_w r du/dt`, and
/// `M a = F − D − M g`. Both are linear in `(a, du/dt)`; eliminating du/dt,
/// `(M − c h) a = ρ A_e' u² (1 − r) + c ((P − P_a)/ρ + g h − ½ (1 − r²) u²) − D − M g` with
/// `c = m_w r / B` (`= ρ A_i` when L_n = 0), which is solved in closed form at every
/// evaluation.
///
/// **Quasi-steady switch.** The relaxation time of u is `τ = B / ((1 − r²) u)`. With
/// L_n = 0 it goes to zero with the water, and an explicit integrator would need steps of
/// order τ (the equation is stiff there): so where τ, evaluated at the quasi-steady
/// velocity u_qs, falls below `quasi_steady_time`, the water phase ends with
/// [`PhaseEnd::QuasiSteady`] and goes on as [`Phase::WaterQuasiSteady`], one way, with u at
/// its quasi-steady value `u² = 2 ((P − P_a)/ρ + (g + a) h) / (1 − r²)`. **Choice:** the
/// event function sees only the tank, not the vehicle's acceleration, so the u_qs in τ is
/// the one with apparent gravity g (a h is a few per cent of the drive at most, and the
/// exact instant of a one-way switch between two forms that agree there is immaterial).
///
/// **Choice (the start-up transient):** the switch also waits until u has risen to within
/// 0.1 % of that u_qs, so the start-up transient from u = 0 is always resolved (it lasts
/// about 8 τ: a few dozen steps), unless τ is already below
/// [`shortest_resolved_time`](Self::shortest_resolved_time), in which case the stage starts
/// quasi-steady at once. The transient matters: in it the water column inside gains the
/// momentum `m_w r u` relative to the bottle, and its reaction, an impulse `m_w r u_qs` on
/// the vehicle, about a fraction r of the water's impulse, is what a quasi-steady start
/// skips. For Table 1 (r = 0.049 on stage 1) starting quasi-steady at once costs 2.9 % of
/// the apogee; resolving the transient and then switching costs 0.09 % (see the tests).
/// Where τ is below `shortest_resolved_time` (a tiny nozzle, so a tiny r) the impulse
/// skipped is negligible too. Waiting for u to settle is also what keeps the switch
/// continuous: the quasi-steady form is the slow manifold of the unsteady one.
///
/// **Choice:** in the quasi-steady form the thrust keeps the control-volume term
/// `m_w r du/dt`, with du/dt the rate of change of u_qs along the solution (the chain rule
/// through P and h, neglecting the rate of change of a):
/// `du/dt = −(n P A_e'/(ρ Ψ) + (g + a) r) / (1 − r²)`, but never below
/// `−½ (1 − r²) u²/B`, the deceleration of the outflow with no drive at all (the unsteady
/// equation allows none faster). u² and a are then solved together in closed form (both
/// equations are linear in a and u², on either side of the bound). The bound is far away
/// in the ordinary quasi-steady regime (it is `u/(2τ)`, and τ ≪ u/|du/dt| there); it
/// matters where the flow stalls: the chain rule keeps a finite deceleration as u_qs → 0,
/// so the control-volume term would keep a thrust (of either sign) with nothing flowing,
/// and a stall would have no consistent solution (the vehicle's acceleration and u² would
/// chase each other across u = 0). With the bound the thrust goes to 0 with u² and the
/// solution is unique.
///
/// **Choice (the pad):** the model is evaluated before the driver's pad rule; while the
/// vehicle rests on the pad (S ≤ 0, V = 0) and the net force points down, the pad holds it
/// at a = 0, so the water feels g and du/dt (or u_qs) is taken at a = 0. The sign of the
/// returned acceleration, which decides lift-off, is the same either way.
///
/// **The flow stops** (the phase ends with [`PhaseEnd::AirDepleted`], and the stage coasts
/// with its water left): in the unsteady form when u falls through 0 (the drive can no
/// longer push the water out: u would reverse). **Choice:** in the quasi-steady form, whose
/// event function cannot see a, when the gas has expanded to ambient pressure, `P ≤ P_a`;
/// where an apparent gravity `g + a < 0` (drag decelerating the vehicle faster than g)
/// stalls the flow before that, u² is clamped at 0 (no flow, no thrust) until the drive
/// turns positive again.
///
/// # Discharge coefficient (mend 3)
///
/// **Choice:** for the water jet, C_d is a vena contracta: the jet's effective area is
/// `A_e' = C_d A_e`, and it is used for the mass flow, the momentum flux and the area ratio
/// r (so the water's velocity in the bottle is `r u` by continuity with the jet that really
/// leaves). That keeps the momentum and energy balances of the jet exact: the outlet
/// velocity u is the jet's velocity at the vena contracta, where its pressure is ambient.
/// For the gas, C_d multiplies the mass flow of the ideal nozzle and the exit state is the
/// ideal one, as the spec writes it (the pressure term uses the geometric A_e). In the
/// paper's air phase (mend 5 off) C_d scales the volume flow `A_e v_e` and the thrust.
///
/// # Gas law (mend 4)
///
/// `P Ψ^n = P_0 Ψ_0^n` in the water phase, `T = T_0 (Ψ_0/Ψ)^(n−1)` from the launch
/// temperature; n is `polytropic_exponent` (default k). Off: `n = k`, the paper's Eq. (13).
/// With the default n = k the switch changes nothing; it matters only with another n.
///
/// # Air phase (mend 5)
///
/// The gas in the bottle at water burnout, `m_a = P V/(R T)`, at tank density `m_a/Ψ_b`,
/// leaves as compressible nozzle flow (choked above the critical ratio, subsonic below, see
/// [`compressible`]) and expands isentropically (`P/ρ^k` const) from the burnout state;
/// `F = ṁ u_exit + (P_exit − P_a) A_e`. The phase ends when P reaches P_a. **Choice:** the
/// isentropic exponent of the air phase is k whatever n is (the spec's `P/ρ^k`). Off: the
/// paper's air phase: Eq. (11) with the ambient density ρ_air and h = 0, the air volume
/// growing past the bottle at the water phase's gas law, and Eq. (20),
/// `F = ρ_air C_d A_e v_e²`. **Choice:** there the gas still in the bottle is the part of
/// the growing volume inside it, `m_a Ψ_b/Ψ`, which is what mend 6 counts and the mass flow
/// reports (the paper's thrust is not `ṁ v_e` of that flow: it uses ρ_air).
///
/// # Mends 1, 6, 7
///
/// 1: no `P_a A_e` term on the water jet (off: the paper's `+P_e A_e` in the water phase).
/// 6: the gas in the firing stage and in every carried stage is part of M (off: neglected).
/// 7: separation located exactly on the dense output (off: at the end of the step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refined {
    /// Which mends are on.
    pub mends: Mends,
    /// Polytropic exponent n of the water phase (k when mend 4 is off).
    pub polytropic_exponent: f64,
    /// Below this relaxation time of the outflow, s, u is quasi-steady (once the
    /// start-up transient is over).
    pub quasi_steady_time: f64,
    /// Relaxation times below this, s, are not resolved even in the start-up transient:
    /// the outflow starts quasi-steady at once. For adaptive integrators
    /// `quasi_steady_time / 1000`; for a fixed step, the step (it cannot follow anything
    /// faster).
    pub shortest_resolved_time: f64,
    /// The powers of k of choked flow of the flight's air, worked out once: among them the
    /// critical pressure ratio, at and above which (to the ambient pressure) the air flow
    /// is choked (mend 5).
    pub choked: compressible::ChokedConstants,
}

/// What the refined model works out once per firing stage ([`Model::prepare`]): its gas
/// charge, so that with [`Refined::choked`] an evaluation of the air phase needs one `powf`
/// (the gas state on its isentrope) instead of seven.
#[derive(Debug, Clone, Copy)]
pub struct StageGas {
    charge: GasCharge,
    /// The water phase's constant factors.
    water: WaterConstants,
    /// `½ ρ_air C_D A_cs`: the drag per V|V|, N s²/m².
    drag: f64,
    /// `(P_a / P_burnout)^(1/k)`: the exit-to-tank density ratio of subsonic flow is this
    /// over `(P / P_burnout)^(1/k)`.
    ambient_density_ratio: f64,
    /// The air phase's constant factors (mend 5).
    air: AirConstants,
}

/// The constant factors of a stage's compressible air phase (mend 5) on its isentrope from
/// the burnout state (P_b, T_b, m_b), in terms of `q = (P/P_b)^((k−1)/(2k))`, which is
/// `√(T/T_b)`: the gas mass is `m_b (P/P_b)/q²`, and choked flow is
///
/// - `ṁ = C_d A_e P √(k/(R T)) F = K P / q`, `K = C_d A_e F √(k/(R T_b))`
/// - `u* = √(k R T*) = c_u q`, `c_u = √(2 k R T_b/(k+1))`
/// - `F = ṁ u* + (P* − P_a) A_e = (K c_u + e A_e) P − P_a A_e`, `e = P*/P`,
///
/// so that an evaluation takes one power (q) and no square root. With `dP/dt = −k P ṁ/m`
/// and `dσ/dt = (dP/dt)/(2σ)`: `dσ/dt = −S K P q/σ` choked and `−S (ṁ/σ) q²` subsonic, with
/// `S = k P_b/(2 m_b)`.
#[derive(Debug, Clone, Copy)]
struct AirConstants {
    /// `(k − 1)/(2k)`: q's exponent.
    exponent: f64,
    /// `K`, kg/(s Pa).
    flow: f64,
    /// `c_u`, m/s.
    exit_velocity: f64,
    /// `K c_u + e A_e`, m²: the choked thrust per Pa of tank pressure, before `− P_a A_e`.
    thrust_per_pressure: f64,
    /// `S = k P_b/(2 m_b)`, Pa/kg.
    sigma_rate: f64,
}

/// The gas of a stage at launch and at water burnout.
#[derive(Debug, Clone, Copy)]
struct GasCharge {
    /// Gas mass, kg (the same at launch and at burnout: no gas leaves with the water).
    mass: f64,
    /// Pressure at burnout, Pa.
    burnout_pressure: f64,
    /// Temperature at burnout, K.
    burnout_temperature: f64,
}

/// The vehicle as the water-phase forms see it.
#[derive(Debug, Clone, Copy)]
struct Body {
    /// Mass, kg.
    mass: f64,
    /// Drag, N.
    drag: f64,
    /// Force that does not depend on the outflow: `P_a A_e` with mend 1 off, N.
    extra_thrust: f64,
    /// Resting on the pad.
    on_pad: bool,
}

/// The outflow of the water phase.
#[derive(Debug, Clone, Copy)]
struct WaterFlow {
    thrust: f64,
    u: f64,
    u_dot: f64,
}

/// The constant factors of a stage's water phase, worked out once per firing stage (in
/// [`StageGas`]) for the right-hand side, so that an evaluation multiplies where it would
/// divide (a division is several multiplications' worth of the chain of right-hand sides
/// an adaptive step is; the event functions work these out as they go).
#[derive(Debug, Clone, Copy)]
struct WaterConstants {
    /// Effective outlet area `C_d A_e`, m².
    area: f64,
    /// Effective area ratio `r = C_d A_e / A_i`.
    r: f64,
    /// `1 − r²`.
    one_r2: f64,
    /// `1 / (1 − r²)`.
    per_one_r2: f64,
    /// `1 / (ρ A_i)`: the water height per kg, m/kg.
    head_per_kg: f64,
    /// `1 / ρ`, m³/kg.
    per_rho: f64,
    /// Bottle volume Ψ_b, m³.
    bottle_volume: f64,
    /// The floor of the gas volume, m³ (see [`Refined::gas_volume`]).
    min_gas_volume: f64,
}

/// The water and gas of a stage in the water phase.
#[derive(Debug, Clone, Copy)]
struct Column {
    /// Gas pressure, Pa.
    pressure: f64,
    /// Water mass, kg (not clamped: trial stages may pass the end of the phase).
    water: f64,
    /// Water height, m.
    head: f64,
    /// `(P − P_a)/ρ + g h`, m²/s².
    drive: f64,
    /// Effective outlet area, m².
    area: f64,
    /// Effective area ratio r.
    r: f64,
    /// `1 − r²`.
    one_r2: f64,
    /// `1 / (1 − r²)`.
    per_one_r2: f64,
    /// `1 / Ψ`, 1/m³, Ψ the gas volume.
    per_volume: f64,
    /// `1 / ρ`, m³/kg.
    per_rho: f64,
}

impl Refined {
    /// The model for `settings` (its mends, polytropic exponent and integrator) in `env`,
    /// with quasi-steady outflow below the relaxation time `quasi_steady_time` s.
    pub fn new(settings: &SimulationSettings, env: &Environment, quasi_steady_time: f64) -> Self {
        let k = env.heat_capacity_ratio;
        let polytropic_exponent = if settings.mends.polytropic_gas {
            settings.polytropic_exponent.unwrap_or(k)
        } else {
            k
        };
        let shortest_resolved_time = match settings.integrator {
            IntegratorKind::Euler => settings.dt.min(quasi_steady_time),
            IntegratorKind::Dopri5 => quasi_steady_time * START_UP_RESOLUTION,
        };
        Self {
            mends: settings.mends,
            polytropic_exponent,
            quasi_steady_time,
            shortest_resolved_time,
            choked: compressible::ChokedConstants::new(Self::gas(env)),
        }
    }

    fn gas(env: &Environment) -> IdealGas {
        IdealGas {
            heat_capacity_ratio: env.heat_capacity_ratio,
            gas_constant: env.gas_constant,
        }
    }

    fn discharge_coefficient(&self, stage: &Stage) -> f64 {
        if self.mends.discharge_coefficient {
            stage.discharge_coefficient()
        } else {
            1.0
        }
    }

    /// The water jet's effective area `C_d A_e` and area ratio `C_d A_e / A_i`.
    fn water_outlet(&self, stage: &Stage) -> (f64, f64) {
        let area = self.discharge_coefficient(stage) * stage.nozzle_area();
        (area, area / stage.inner_area())
    }

    /// The exponent of the gas law after the water: k (isentropic, mend 5) or n (the
    /// paper's air phase continues the water phase's law).
    fn air_exponent(&self, env: &Environment) -> f64 {
        if self.mends.compressible_air_phase {
            env.heat_capacity_ratio
        } else {
            self.polytropic_exponent
        }
    }

    /// The gas mass of the charge, kg: `m_a = P V / (R T)` at launch, and so at burnout.
    /// (Without [`Self::charge`]'s powers: for the tolerance's scale and a carried stage's
    /// mass, worked out at every phase.)
    fn charge_mass(stage: &Stage, env: &Environment) -> f64 {
        stage.pressure() * stage.air_volume() / (env.gas_constant * env.temperature)
    }

    fn charge(&self, stage: &Stage, env: &Environment) -> GasCharge {
        let n = self.polytropic_exponent;
        let expansion = stage.air_volume() / stage.bottle_volume();
        GasCharge {
            mass: Self::charge_mass(stage, env),
            burnout_pressure: stage.pressure() * expansion.powf(n),
            burnout_temperature: env.temperature * expansion.powf(n - 1.0),
        }
    }

    /// The gas pressure of a stage after its water phase, from its gas mass, Pa.
    fn pressure_after_water(&self, stage: &Stage, env: &Environment, gas_mass: f64) -> f64 {
        let c = self.charge(stage, env);
        // Clamped at 0: a gas mass cannot be negative, and a negative base has no real power.
        c.burnout_pressure * (gas_mass.max(0.0) / c.mass).powf(self.air_exponent(env))
    }

    /// The gas pressure by the gas law with `water` kg of water left, Pa: what slot 1
    /// starts from and follows.
    #[cfg(test)]
    fn gas_law_pressure(&self, stage: &Stage, env: &Environment, water: f64) -> f64 {
        stage.pressure()
            * (stage.air_volume() / Self::gas_volume(stage, env, water))
                .powf(self.polytropic_exponent)
    }

    /// `Ψ = Ψ_b − m_w/ρ`, m³. Ψ >= Ψ_0 > 0 along any solution (water only leaves); the
    /// floor keeps `dP/dt` finite for any state an integrator may try.
    fn gas_volume(stage: &Stage, env: &Environment, water: f64) -> f64 {
        (stage.bottle_volume() - water / env.water_density).max(1e-9 * stage.bottle_volume())
    }

    /// The constant factors of the water phase of `stage`.
    fn water_constants(&self, stage: &Stage, env: &Environment) -> WaterConstants {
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
    fn column(&self, stage: &Stage, env: &Environment, tank: &Tank) -> Column {
        Self::column_of(&self.water_constants(stage, env), env, tank)
    }

    /// [`Self::column`] from the stage's constant factors.
    #[inline(always)]
    fn column_of(w: &WaterConstants, env: &Environment, tank: &Tank) -> Column {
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
    fn inertance(stage: &Stage, col: &Column) -> f64 {
        (col.head * col.r + stage.neck_length()).max(MIN_INERTANCE)
    }

    /// The unsteady form: `(a, du/dt)` from the two linear equations, at outlet velocity u.
    fn unsteady(
        &self,
        stage: &Stage,
        env: &Environment,
        col: &Column,
        body: &Body,
        u: f64,
    ) -> WaterFlow {
        let rho = env.water_density;
        let per_b = 1.0 / Self::inertance(stage, col);
        let c = col.water * col.r * per_b;
        // u|u| rather than u²: the same for the outflow, and a smooth continuation through
        // u = 0, where the phase ends.
        let u2 = u * u.abs();
        let jet = rho * col.area * (1.0 - col.r) * u2;
        let loss = 0.5 * col.one_r2 * u2;
        let rhs =
            jet + c * (col.drive - loss) + body.extra_thrust - body.drag - body.mass * env.gravity;
        // M − c h >= M − m_w > 0: c h = m_w h r / (h r + L_n) <= m_w.
        let a_free = rhs / (body.mass - c * col.head);
        let a = if body.on_pad && a_free <= 0.0 {
            0.0
        } else {
            a_free
        };
        let u_dot = (col.drive + a * col.head - loss) * per_b;
        WaterFlow {
            thrust: jet + col.water * col.r * u_dot + body.extra_thrust,
            u,
            u_dot,
        }
    }

    /// `−(n P A_e'/(ρ Ψ) + g r)/(1 − r²)` and the coefficient of a in the quasi-steady
    /// `du/dt`: `u_dot = s0 + s1 a`.
    fn quasi_steady_rate(&self, env: &Environment, col: &Column) -> (f64, f64) {
        let expansion =
            self.polytropic_exponent * col.pressure * col.area * col.per_rho * col.per_volume;
        (
            -(expansion + env.gravity * col.r) * col.per_one_r2,
            -col.r * col.per_one_r2,
        )
    }

    /// The quasi-steady form: u² and a together.
    fn quasi_steady(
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
        let c0 = -0.5 * col.one_r2 / Self::inertance(stage, col);
        let mr = col.water * col.r;
        let base = body.extra_thrust - body.drag - body.mass * env.gravity;
        // Both coefficients are positive: M − 2 m_w r/(1 + r) + m_w r²/(1 − r²) and
        // M − 2 m_w r/(1 + r) + m_w r h/B, each more than M − m_w > 0.
        let chain = (jet * q0 + mr * s0 + base) / (body.mass - jet * q1 - mr * s1);
        let a_free = if s0 + s1 * chain >= c0 * (q0 + q1 * chain) {
            chain
        } else {
            ((jet + mr * c0) * q0 + base) / (body.mass - (jet + mr * c0) * q1)
        };
        let a = if body.on_pad && a_free <= 0.0 {
            0.0
        } else {
            a_free
        };
        let q = q0 + q1 * a;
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
    fn paper_water(&self, env: &Environment, col: &Column, body: &Body) -> WaterFlow {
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
    fn static_velocity(col: &Column) -> f64 {
        // Clamped at 0: no outflow where the drive is not positive.
        (2.0 * col.drive * col.per_one_r2).max(0.0).sqrt()
    }

    /// Air phase, mend 5: `(thrust, exit velocity, mass flow, dσ/dt)` at `σ`, choked in
    /// [`Phase::Air`] and subsonic in [`Phase::AirSubsonic`].
    ///
    /// Each form is used on its own side of the critical pressure ratio and continued
    /// smoothly past it (the choked formulas below the ratio, the subsonic ones through
    /// σ = 0 with σ's sign): the two meet with a kink in the derivatives, so the switch is a
    /// located phase change ([`PhaseEnd::Unchoked`]) and the end of the outflow a located
    /// zero of σ, and no step of an adaptive integrator straddles either. (Switching on the
    /// pressure inside one phase made every step across it fail its error test up to seven
    /// times.) Only trial stages see the continuations; flows are reported clamped at 0.
    fn compressible_air(
        &self,
        phase: Phase,
        stage: &Stage,
        env: &Environment,
        prep: &StageGas,
        sigma: f64,
    ) -> (f64, f64, f64, f64) {
        let gas = self.choked.gas;
        let pa = env.ambient_pressure;
        let charge = prep.charge;
        let air = prep.air;
        let p = pa + sigma * sigma;
        // On the isentrope from the burnout state (see AirConstants): q = √(T/T_b).
        let ratio = p / charge.burnout_pressure;
        let q = ratio.powf(air.exponent);
        let area = stage.nozzle_area();
        // The choked form's continuation reaches halfway from the critical pressure to
        // ambient; below that (trial states far past a switch that is located anyway) the
        // subsonic form takes over, which stays finite down to σ = 0 where ṁ/σ would not.
        let continued = (self.choked.critical_pressure_ratio - 1.0) * 0.5 * pa;
        let choked = phase == Phase::Air && sigma * sigma >= continued;
        if choked {
            let mass_flow = air.flow * p / q;
            let sigma_dot = -air.sigma_rate * air.flow * p * q / sigma;
            (
                air.thrust_per_pressure * p - pa * area,
                air.exit_velocity * q,
                mass_flow,
                sigma_dot,
            )
        } else {
            // Per σ, so that dσ/dt stays smooth through σ = 0 (and even in σ beyond); the
            // exit pressure is ambient, so the thrust is ṁ u_e = (ṁ/σ)(u_e/σ) σ².
            let q2 = q * q;
            let (m_per, u_per) = compressible::subsonic_outflow_per_root_at(
                gas,
                (p, charge.burnout_temperature * q2),
                pa,
                prep.ambient_density_ratio * q2 / ratio,
                area,
                self.discharge_coefficient(stage),
            );
            (
                m_per * u_per * sigma * sigma,
                u_per * sigma,
                m_per * sigma,
                -air.sigma_rate * m_per * q2,
            )
        }
    }

    /// The constant factors of the air phase of `stage` with burnout state `charge`.
    fn air_constants(&self, stage: &Stage, env: &Environment, charge: &GasCharge) -> AirConstants {
        let k = env.heat_capacity_ratio;
        let r = env.gas_constant;
        let area = stage.nozzle_area();
        let t_b = charge.burnout_temperature;
        let flow = self.discharge_coefficient(stage)
            * area
            * self.choked.flow_factor
            * (k / (r * t_b)).sqrt();
        let exit_velocity = (2.0 * k * r * t_b / (k + 1.0)).sqrt();
        AirConstants {
            exponent: (k - 1.0) / (2.0 * k),
            flow,
            exit_velocity,
            thrust_per_pressure: flow * exit_velocity + self.choked.exit_pressure_ratio * area,
            sigma_rate: k * charge.burnout_pressure / (2.0 * charge.mass),
        }
    }

    /// Air phase, mend 5 off (the paper's): `(thrust, v_e, mass flow, dσ/dt)` at `σ`.
    fn paper_air(
        &self,
        stage: &Stage,
        env: &Environment,
        prep: &StageGas,
        sigma: f64,
    ) -> (f64, f64, f64, f64) {
        let n = self.polytropic_exponent;
        let charge = prep.charge;
        let (area, r) = self.water_outlet(stage);
        let p = env.ambient_pressure + sigma * sigma;
        // The growing volume at the water phase's law, and the part of the gas still inside.
        let volume = stage.bottle_volume() * (charge.burnout_pressure / p).powf(1.0 / n);
        let inside = charge.mass * stage.bottle_volume() / volume;
        // Eq. (11) with ρ_air and h = 0: v_e = c σ.
        let c = (2.0 / (env.air_density * (1.0 - r * r))).sqrt();
        let ve = c * sigma;
        let volume_flow = area * ve;
        // Eq. (13) with Eq. (14): dP/dt = −n P (dΨ/dt) / Ψ; dσ/dt = (dP/dt) / (2σ).
        let sigma_dot = -n * p * area * c / (2.0 * volume);
        (
            env.air_density * area * ve * ve,
            ve,
            inside * volume_flow / volume,
            sigma_dot,
        )
    }

    /// The right-hand side, for both [`Model::evaluate`] and [`Model::rate`]: inlined into
    /// each, so that the rate's copy keeps only what `dy` needs.
    #[inline(always)]
    fn right_hand_side(
        &self,
        seg: &Segment<'_, StageGas>,
        phase: Phase,
        y: &StateVec,
    ) -> Evaluation {
        let (stage, env) = (seg.stage, seg.env);
        let tank = tank_of(y);
        let v = y[VELOCITY];
        let drag = seg.prepared.drag * v * v.abs();
        let mass = self.mass(seg, phase, &tank);
        // Off the chain through the stages: ready before the forces are.
        let per_mass = 1.0 / mass;
        let mut dy = [v, 0.0, 0.0, 0.0, 0.0];
        let (thrust, jet_velocity, mass_flow) = match phase {
            Phase::Water | Phase::WaterQuasiSteady => {
                let col = Self::column_of(&seg.prepared.water, env, &tank);
                let body = Body {
                    mass,
                    drag,
                    extra_thrust: if self.mends.no_jet_pressure_thrust {
                        0.0
                    } else {
                        env.ambient_pressure * stage.nozzle_area()
                    },
                    on_pad: on_pad(y),
                };
                let flow = if !self.mends.unsteady_outflow {
                    self.paper_water(env, &col, &body)
                } else if phase == Phase::Water {
                    let f = self.unsteady(stage, env, &col, &body, tank[OUTLET]);
                    dy[TANK + OUTLET] = f.u_dot;
                    f
                } else {
                    self.quasi_steady(stage, env, &col, &body)
                };
                let mass_flow = env.water_density * col.area * flow.u;
                dy[TANK + WATER_MASS] = -mass_flow;
                // The gas law: dP/dt = −n P (dΨ/dt)/Ψ, dΨ/dt = ṁ/ρ.
                dy[TANK + GAS_PRESSURE] = -self.polytropic_exponent
                    * col.pressure
                    * mass_flow
                    * col.per_rho
                    * col.per_volume;
                (flow.thrust, flow.u, mass_flow)
            }
            Phase::Air | Phase::AirSubsonic => {
                let (thrust, ve, mass_flow, sigma_dot) = if self.mends.compressible_air_phase {
                    self.compressible_air(phase, stage, env, &seg.prepared, tank[OUTLET])
                } else {
                    self.paper_air(stage, env, &seg.prepared, tank[OUTLET])
                };
                dy[TANK + GAS_MASS] = -mass_flow;
                dy[TANK + OUTLET] = sigma_dot;
                // The continuation past σ = 0 (trial stages only) reports no flow.
                (thrust, ve.max(0.0), mass_flow.max(0.0))
            }
            Phase::Coast | Phase::Waiting => (0.0, 0.0, 0.0),
        };
        dy[VELOCITY] = (thrust - drag) * per_mass - env.gravity;
        Evaluation {
            dy,
            thrust,
            drag,
            mass,
            jet_velocity,
            mass_flow,
        }
    }

    /// Mass of the body firing `seg.stage` with tank `tank`, kg: shell, water, the gas if
    /// mend 6 is on, and everything carried above. No clamp of the water at 0: an adaptive
    /// integrator's trial stages may pass the end of the water phase, where the smooth
    /// continuation is what it needs.
    fn mass(&self, seg: &Segment<'_, StageGas>, phase: Phase, tank: &Tank) -> f64 {
        let gas = self.counted_gas(phase, tank, || seg.prepared.charge.mass);
        seg.stage.dry_mass() + tank[WATER_MASS] + gas + seg.payload_mass
    }

    /// The gas counted in the mass of a stage in `phase` with `tank` (0 with mend 6 off):
    /// slot 1 while it is the gas mass, the charge's (`charge_mass`) while the stage holds
    /// its water and slot 1 is the pressure.
    fn counted_gas(&self, phase: Phase, tank: &Tank, charge_mass: impl FnOnce() -> f64) -> f64 {
        if !self.mends.air_mass {
            0.0
        } else if holds_water(phase, tank) {
            charge_mass()
        } else {
            tank[GAS_MASS]
        }
    }
}

/// Whether slot 1 of `tank` holds the gas pressure (the stage holds its water: a water
/// phase, or waiting or coasting with water in it) rather than the gas mass.
fn holds_water(phase: Phase, tank: &Tank) -> bool {
    match phase {
        Phase::Water | Phase::WaterQuasiSteady => true,
        Phase::Air | Phase::AirSubsonic => false,
        Phase::Coast | Phase::Waiting => tank[WATER_MASS] > 0.0,
    }
}

/// Resting on the pad: the driver holds S = 0 and V = 0 exactly there (it zeroes their
/// rates), so V is exactly 0; a vehicle coming down to land (V < 0) is not on the pad.
fn on_pad(y: &StateVec) -> bool {
    y[HEIGHT] <= 0.0 && y[VELOCITY] == 0.0
}

impl Model for Refined {
    type Prepared = StageGas;

    fn prepare(&self, stage: &Stage, env: &Environment) -> StageGas {
        let charge = self.charge(stage, env);
        StageGas {
            charge,
            water: self.water_constants(stage, env),
            drag: drag_force(
                env.air_density,
                1.0,
                stage.outer_area(),
                stage.drag_coefficient(),
            ),
            ambient_density_ratio: (env.ambient_pressure / charge.burnout_pressure)
                .powf(1.0 / env.heat_capacity_ratio),
            air: self.air_constants(stage, env, &charge),
        }
    }

    fn initial_tank(&self, stage: &Stage, env: &Environment) -> Tank {
        let charge = self.charge(stage, env);
        let water = stage.water_volume() * env.water_density;
        // With water: P_0 and u = 0; an air-only stage starts its air phase with its gas
        // mass at σ = √(P_0 − P_a).
        if water > 0.0 {
            [water, stage.pressure(), 0.0]
        } else {
            [
                water,
                charge.mass,
                (stage.pressure() - env.ambient_pressure).max(0.0).sqrt(),
            ]
        }
    }

    fn initial_phase(&self, _stage: &Stage, _env: &Environment, tank: &Tank) -> Phase {
        // The driver ends a phase at once if one of its ends already holds: a stage whose
        // outflow is quasi-steady from the start passes at once to `WaterQuasiSteady`.
        if tank[WATER_MASS] > 0.0 {
            Phase::Water
        } else {
            Phase::Air
        }
    }

    fn evaluate(&self, seg: &Segment<'_, StageGas>, phase: Phase, y: &StateVec) -> Evaluation {
        self.right_hand_side(seg, phase, y)
    }

    fn rate(&self, seg: &Segment<'_, StageGas>, phase: Phase, y: &StateVec) -> StateVec {
        self.right_hand_side(seg, phase, y).dy
    }

    fn tank_view(&self, phase: Phase, stage: &Stage, env: &Environment, tank: &Tank) -> TankView {
        let water = tank[WATER_MASS];
        let (pressure, air_volume) = if holds_water(phase, tank) {
            // (A trial state's P may pass below 0; none reported is.)
            (
                tank[GAS_PRESSURE].max(0.0),
                Self::gas_volume(stage, env, water),
            )
        } else {
            let pressure = if matches!(phase, Phase::Air | Phase::AirSubsonic) {
                // σ|σ|: monotone past σ = 0 (trial states only), so that the check valve's
                // event cannot cross and cross back within a step that holds that end.
                env.ambient_pressure + tank[OUTLET] * tank[OUTLET].abs()
            } else {
                self.pressure_after_water(stage, env, tank[GAS_MASS])
            };
            let volume = if self.mends.compressible_air_phase {
                stage.bottle_volume()
            } else {
                // The paper's growing volume (Eq. (14)), past the bottle.
                let c = self.charge(stage, env);
                stage.bottle_volume()
                    * (c.burnout_pressure / pressure.max(f64::MIN_POSITIVE))
                        .powf(1.0 / self.polytropic_exponent)
            };
            (pressure, volume)
        };
        TankView {
            pressure,
            water_volume: water.max(0.0) / env.water_density,
            air_volume,
        }
    }

    fn phase_ends(&self, phase: Phase) -> &'static [PhaseEnd] {
        match phase {
            Phase::Water if self.mends.unsteady_outflow => &[
                PhaseEnd::WaterDepleted,
                PhaseEnd::AirDepleted,
                PhaseEnd::QuasiSteady,
            ],
            Phase::Water | Phase::WaterQuasiSteady => {
                &[PhaseEnd::WaterDepleted, PhaseEnd::AirDepleted]
            }
            Phase::Air if self.mends.compressible_air_phase => {
                &[PhaseEnd::AirDepleted, PhaseEnd::Unchoked]
            }
            Phase::Air | Phase::AirSubsonic => &[PhaseEnd::AirDepleted],
            Phase::Coast | Phase::Waiting => &[],
        }
    }

    fn phase_end_value(
        &self,
        end: PhaseEnd,
        phase: Phase,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
    ) -> f64 {
        let pa = env.ambient_pressure;
        // Each normalised so that it crosses zero with a slope of order one.
        match end {
            PhaseEnd::WaterDepleted => {
                -tank[WATER_MASS] / (env.water_density * stage.bottle_volume())
            }
            PhaseEnd::QuasiSteady => {
                // (t_q − τ)/(t_q + τ) with τ = B/((1 − r²) u_qs), multiplied through by
                // (1 − r²) u_qs: bounded in [−1, 1], zero where τ = t_q.
                let col = self.column(stage, env, tank);
                let b = Self::inertance(stage, &col);
                let u_qs = Self::static_velocity(&col);
                let stiff = |time: f64| {
                    let rate = (1.0 - col.r * col.r) * u_qs * time;
                    if rate + b > 0.0 {
                        (rate - b) / (rate + b)
                    } else {
                        -1.0
                    }
                };
                let settled = (tank[OUTLET] - (1.0 - SETTLED) * u_qs) / VELOCITY_SCALE;
                stiff(self.quasi_steady_time).min(settled.max(stiff(self.shortest_resolved_time)))
            }
            // P falls to the critical ratio: (P* − P)/P_a with P = P_a + σ².
            PhaseEnd::Unchoked => {
                let sigma = tank[OUTLET];
                ((self.choked.critical_pressure_ratio - 1.0) * pa - sigma * sigma) / pa
            }
            PhaseEnd::AirDepleted => match phase {
                Phase::Water if self.mends.unsteady_outflow => {
                    // u falls through 0: the flow would reverse. u = 0 at the start of the
                    // phase, so the end is at u = −1e-12 × 10 m/s, not at 0.
                    -tank[OUTLET] / VELOCITY_SCALE - 1e-12
                }
                Phase::WaterQuasiSteady => (pa - tank[GAS_PRESSURE]) / pa,
                Phase::Water => {
                    // The paper's: Eq. (11)'s drive 2 (P − P_e) + 2 ρ g h reaches zero.
                    let col = self.column(stage, env, tank);
                    -col.drive * env.water_density / pa
                }
                // σ = √(P − P_a) reaches 0.
                Phase::Air | Phase::AirSubsonic => -tank[OUTLET] / pa.sqrt(),
                Phase::Coast | Phase::Waiting => -1.0,
            },
        }
    }

    fn end_phase(&self, end: PhaseEnd, stage: &Stage, env: &Environment, tank: &mut Tank) -> Phase {
        match end {
            PhaseEnd::WaterDepleted => {
                // The gas fills the bottle at the burnout state (the gas law's, which slot 1
                // has followed to within the tolerance); the air phase starts with the
                // charge's gas mass at its σ.
                tank[WATER_MASS] = 0.0;
                let charge = self.charge(stage, env);
                tank[GAS_MASS] = charge.mass;
                tank[OUTLET] = (charge.burnout_pressure - env.ambient_pressure)
                    .max(0.0)
                    .sqrt();
                self.initial_phase(stage, env, tank)
            }
            PhaseEnd::AirDepleted => {
                if tank[WATER_MASS] <= 0.0 {
                    // Clamp the pressure to P_a: the gas mass at which the law gives P_a (never
                    // raising it, so that the vehicle's mass does not rise).
                    let c = self.charge(stage, env);
                    if c.burnout_pressure > env.ambient_pressure {
                        let m = c.mass
                            * (env.ambient_pressure / c.burnout_pressure)
                                .powf(1.0 / self.air_exponent(env));
                        tank[GAS_MASS] = tank[GAS_MASS].min(m);
                    }
                }
                tank[OUTLET] = 0.0;
                Phase::Coast
            }
            PhaseEnd::QuasiSteady => Phase::WaterQuasiSteady,
            PhaseEnd::Unchoked => Phase::AirSubsonic,
        }
    }

    fn carried_mass(&self, stage: &Stage, env: &Environment, tank: &Tank) -> f64 {
        // A carried stage waits.
        let gas = self.counted_gas(Phase::Waiting, tank, || Self::charge_mass(stage, env));
        stage.dry_mass() + tank[WATER_MASS].max(0.0) + gas
    }

    fn tank_scale(&self, phase: Phase, stage: &Stage, env: &Environment) -> Tank {
        let slot = match phase {
            Phase::Air | Phase::AirSubsonic => env.ambient_pressure.sqrt(),
            Phase::Water => OUTLET_ERROR_SCALE,
            _ => VELOCITY_SCALE,
        };
        // The water and gas at launch (the bottle's worth of water for an air-only stage,
        // whose water slot stays 0: a scale must not be 0); the gas pressure in units of the
        // ambient pressure.
        let water = env.water_density * stage.water_volume();
        let gas = match phase {
            Phase::Water | Phase::WaterQuasiSteady => env.ambient_pressure,
            _ => Self::charge_mass(stage, env),
        };
        [
            if water > 0.0 {
                water
            } else {
                env.water_density * stage.bottle_volume()
            },
            gas,
            slot,
        ]
    }

    fn exact_separation(&self) -> bool {
        self.mends.exact_separation
    }

    fn first_step(&self, seg: &Segment<'_, StageGas>, phase: Phase, tank: &Tank) -> Option<f64> {
        let (stage, env) = (seg.stage, seg.env);
        let h = match phase {
            // The start-up transient from u = 0 (see the type's docs): u'' = 0 there, so the
            // generic estimate (Hairer's HINIT, from the change of the derivative over a
            // trial step) sees no curvature and proposes some 20 relaxation times, which
            // fails its error test three times over. Its relaxation time τ at the
            // quasi-steady velocity is the time scale (over 135 rockets around Table 1, 6 %
            // fewer evaluations).
            Phase::Water if self.mends.unsteady_outflow && tank[OUTLET] == 0.0 => {
                let col = Self::column_of(&seg.prepared.water, env, tank);
                let u_qs = Self::static_velocity(&col);
                START_UP_FIRST_STEP * Self::inertance(stage, &col) / (col.one_r2 * u_qs)
            }
            // The time the phase would take at its rates at the start: the water to leave,
            // σ to reach 0 (HINIT proposed steps that passed with no error at all, or
            // failed).
            Phase::WaterQuasiSteady => {
                let col = Self::column_of(&seg.prepared.water, env, tank);
                let u = Self::static_velocity(&col);
                WATER_FIRST_STEP * col.water / (env.water_density * col.area * u)
            }
            Phase::Air | Phase::AirSubsonic if self.mends.compressible_air_phase => {
                let sigma = tank[OUTLET];
                let (_, _, _, sigma_dot) =
                    self.compressible_air(phase, stage, env, &seg.prepared, sigma);
                AIR_FIRST_STEP * sigma / -sigma_dot
            }
            _ => return None,
        };
        (h.is_finite() && h > 0.0).then_some(h)
    }

    fn ballistic_coast(&self, seg: &Segment<'_, StageGas>, y: &StateVec) -> Option<Ballistic> {
        // The coast of `evaluate`: gravity and drag on a constant mass, the tank frozen.
        let (stage, env) = (seg.stage, seg.env);
        let drag_factor = drag_force(
            env.air_density,
            1.0,
            stage.outer_area(),
            stage.drag_coefficient(),
        );
        Some(Ballistic::new(
            env.gravity,
            drag_factor,
            self.mass(seg, Phase::Coast, &tank_of(y)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::state::compose;
    use crate::vehicle::{Rocket, StageSpec};

    fn env() -> Environment {
        Environment::default()
    }

    fn model(settings: SimulationSettings) -> Refined {
        Refined::new(&settings, &env(), settings.quasi_steady_time)
    }

    fn adaptive() -> SimulationSettings {
        SimulationSettings {
            model: crate::flight::ModelKind::Refined,
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        }
    }

    fn stage(f: impl FnOnce(&mut StageSpec)) -> Stage {
        let mut spec = Rocket::chang_weng_table1().stages()[0].spec().clone();
        f(&mut spec);
        Stage::new(spec).unwrap()
    }

    /// Relative closeness.
    #[track_caller]
    fn close(what: &str, a: f64, e: f64, rel: f64) {
        assert!(
            (a - e).abs() <= rel * e.abs().max(1e-300),
            "{what}: {a:e} vs {e:e} (rel {:.2e})",
            ((a - e) / e).abs()
        );
    }

    /// The water-phase state of Table 1's stage 1 with `water` kg left, flying at 20 m/s
    /// 10 m up, outlet velocity `u`.
    fn flying(m: &Refined, stage: &Stage, water: f64, u: f64) -> StateVec {
        let mut tank = m.initial_tank(stage, &env());
        tank[WATER_MASS] = water;
        tank[GAS_PRESSURE] = m.gas_law_pressure(stage, &env(), water);
        tank[OUTLET] = u;
        compose(10.0, 20.0, &tank)
    }

    /// The two equations of mend 2 hold for what `evaluate` returns: unsteady Bernoulli
    /// `B du/dt + ½(1 − r²)u² = (P − P_a)/ρ + (g + a)h` and `M a = F − D − M g` with
    /// `F = ρ A_e' u²(1 − r) + m_w r du/dt`; with and without a neck, and with C_d < 1.
    #[test]
    fn unsteady_form_solves_both_equations() {
        let e = env();
        let m = model(adaptive());
        for (neck, cd) in [(0.0, 1.0), (0.05, 1.0), (0.0, 0.8), (0.03, 0.9)] {
            let s = stage(|s| {
                s.neck_length = neck;
                s.discharge_coefficient = cd;
            });
            let seg = Segment {
                stage: &s,
                env: &e,
                payload_mass: 0.3,
                prepared: model(adaptive()).prepare(&s, &e),
            };
            for (water, u) in [(0.5, 5.0), (0.3, 36.0), (0.05, 41.0)] {
                let y = flying(&m, &s, water, u);
                let ev = m.evaluate(&seg, Phase::Water, &y);
                let a = ev.dy[VELOCITY];
                let u_dot = ev.dy[TANK + OUTLET];
                let ae = cd * s.nozzle_area();
                let r = ae / s.inner_area();
                let h = water / (e.water_density * s.inner_area());
                let psi = s.bottle_volume() - water / e.water_density;
                let p = s.pressure() * (s.air_volume() / psi).powf(1.4);
                let b = h * r + neck;
                let lhs = b * u_dot + 0.5 * (1.0 - r * r) * u * u;
                let rhs = (p - e.ambient_pressure) / e.water_density + (e.gravity + a) * h;
                close("Bernoulli", lhs, rhs, 1e-12);
                let f = e.water_density * ae * u * u * (1.0 - r) + water * r * u_dot;
                close("thrust", ev.thrust, f, 1e-12);
                let mass = s.dry_mass() + water + m.charge(&s, &e).mass + 0.3;
                close("mass", ev.mass, mass, 1e-15);
                close("motion", mass * a, f - ev.drag - mass * e.gravity, 1e-12);
                close("mass flow", ev.mass_flow, e.water_density * ae * u, 1e-15);
                assert_eq!(ev.dy[TANK + WATER_MASS], -ev.mass_flow);
            }
        }
    }

    /// The quasi-steady form: `u² = 2((P − P_a)/ρ + (g + a)h)/(1 − r²)` at the acceleration
    /// it returns, and the thrust with du/dt from the chain rule.
    #[test]
    fn quasi_steady_form_solves_its_equations() {
        let e = env();
        let settings = SimulationSettings {
            polytropic_exponent: Some(1.2),
            ..adaptive()
        };
        let m = model(settings);
        let s = stage(|s| s.discharge_coefficient = 0.9);
        let seg = Segment {
            stage: &s,
            env: &e,
            payload_mass: 0.3,
            prepared: model(adaptive()).prepare(&s, &e),
        };
        let y = flying(&m, &s, 0.3, 0.0);
        let ev = m.evaluate(&seg, Phase::WaterQuasiSteady, &y);
        let a = ev.dy[VELOCITY];
        let (ae, n) = (0.9 * s.nozzle_area(), 1.2);
        let r = ae / s.inner_area();
        let h = 0.3 / (e.water_density * s.inner_area());
        let psi = s.bottle_volume() - 0.3 / e.water_density;
        let p = s.pressure() * (s.air_volume() / psi).powf(n);
        let u2 = 2.0 * ((p - e.ambient_pressure) / e.water_density + (e.gravity + a) * h)
            / (1.0 - r * r);
        close("u²", ev.jet_velocity * ev.jet_velocity, u2, 1e-12);
        let u_dot = -(n * p * ae / (e.water_density * psi) + (e.gravity + a) * r) / (1.0 - r * r);
        let f = e.water_density * ae * u2 * (1.0 - r) + 0.3 * r * u_dot;
        close("thrust", ev.thrust, f, 1e-12);
        close(
            "motion",
            ev.mass * a,
            f - ev.drag - ev.mass * e.gravity,
            1e-12,
        );
        // u is algebraic here: slot 2 is frozen.
        assert_eq!(ev.dy[TANK + OUTLET], 0.0);
    }

    /// On the pad with the net force down, the water feels g (a = 0), and the sign of the
    /// returned acceleration is the sign of the net force.
    #[test]
    fn the_pad_holds_the_water_at_g() {
        let e = env();
        let m = model(adaptive());
        let s = stage(|s| s.dry_mass = 1000.0);
        let seg = Segment {
            stage: &s,
            env: &e,
            payload_mass: 0.0,
            prepared: model(adaptive()).prepare(&s, &e),
        };
        let mut y = flying(&m, &s, 0.5, 20.0);
        y[HEIGHT] = 0.0;
        y[VELOCITY] = 0.0;
        let ev = m.evaluate(&seg, Phase::Water, &y);
        assert!(ev.dy[VELOCITY] < 0.0);
        let col = m.column(&s, &e, &tank_of(&y));
        let b = Refined::inertance(&s, &col);
        let u_dot = (col.drive - 0.5 * (1.0 - col.r * col.r) * 400.0) / b;
        close("du/dt at a = 0", ev.dy[TANK + OUTLET], u_dot, 1e-12);
        let qs = m.evaluate(&seg, Phase::WaterQuasiSteady, &y);
        close(
            "u_qs at a = 0",
            qs.jet_velocity,
            Refined::static_velocity(&col),
            1e-12,
        );
    }

    /// Mend 1 off adds the paper's `P_a A_e`; mend 6 off drops the gas from the mass. (In
    /// the paper's water phase, mend 2 off, so that the outflow does not depend on a.)
    #[test]
    fn jet_pressure_thrust_and_gas_mass_switches() {
        let e = env();
        let s = stage(|_| {});
        let seg = Segment {
            stage: &s,
            env: &e,
            payload_mass: 0.0,
            prepared: model(adaptive()).prepare(&s, &e),
        };
        let mut mends = Mends::ALL_ON;
        mends.unsteady_outflow = false;
        let on = model(SimulationSettings {
            mends,
            ..adaptive()
        });
        mends.no_jet_pressure_thrust = false;
        mends.air_mass = false;
        let off = model(SimulationSettings {
            mends,
            ..adaptive()
        });
        let y = flying(&on, &s, 0.4, 0.0);
        let a = on.evaluate(&seg, Phase::Water, &y);
        let b = off.evaluate(&seg, Phase::Water, &y);
        let gas = on.charge(&s, &e).mass;
        close("gas mass", a.mass - b.mass, gas, 1e-9);
        close(
            "P_a A_e",
            b.thrust - a.thrust,
            e.ambient_pressure * s.nozzle_area(),
            1e-9,
        );
        let tank = on.initial_tank(&s, &e);
        close(
            "carried",
            on.carried_mass(&s, &e, &tank) - off.carried_mass(&s, &e, &tank),
            gas,
            1e-12,
        );
    }

    /// The gas: `m_a = P V/(R T)` at launch; the pressure is continuous from the water phase
    /// into the air phase at burnout, and into the coast at the end of the air phase.
    #[test]
    fn gas_state_is_continuous_across_phases() {
        let e = env();
        for compressible in [true, false] {
            let mut mends = Mends::ALL_ON;
            mends.compressible_air_phase = compressible;
            let m = model(SimulationSettings {
                mends,
                polytropic_exponent: Some(1.25),
                ..adaptive()
            });
            let s = stage(|_| {});
            let mut tank = m.initial_tank(&s, &e);
            close(
                "m_a",
                m.charge(&s, &e).mass,
                810_400.0 * 0.0019 / (287.05 * 298.15),
                1e-12,
            );
            let waiting = m.tank_view(Phase::Waiting, &s, &e, &tank);
            close("P at launch", waiting.pressure, 810_400.0, 1e-14);
            // Slot 1 at burnout as the gas law gives it (a flight's follows it to within
            // the tolerance).
            tank[WATER_MASS] = 1e-12;
            tank[GAS_PRESSURE] = m.gas_law_pressure(&s, &e, 1e-12);
            let before = m.tank_view(Phase::WaterQuasiSteady, &s, &e, &tank);
            let next = m.end_phase(PhaseEnd::WaterDepleted, &s, &e, &mut tank);
            assert_eq!(next, Phase::Air);
            let after = m.tank_view(Phase::Air, &s, &e, &tank);
            let p_b = 810_400.0 * (0.0019_f64 / 0.0025).powf(1.25);
            close("P_b (water)", before.pressure, p_b, 1e-9);
            close("P_b (air)", after.pressure, p_b, 1e-12);
            close("Ψ_b", after.air_volume, 0.0025, 1e-12);
            // End of the air phase: clamped to P_a, the gas mass lowered to match.
            tank[OUTLET] = 0.0;
            assert!(m.phase_end_value(PhaseEnd::AirDepleted, Phase::Air, &s, &e, &tank) >= 0.0);
            let m0 = tank[GAS_MASS];
            assert_eq!(
                m.end_phase(PhaseEnd::AirDepleted, &s, &e, &mut tank),
                Phase::Coast
            );
            let coast = m.tank_view(Phase::Coast, &s, &e, &tank);
            close("P_a", coast.pressure, e.ambient_pressure, 1e-12);
            assert!(tank[GAS_MASS] < m0);
        }
    }

    /// In the air phase, σ and m_a move together along the isentrope:
    /// `dP/dt = 2σ dσ/dt = k P (dm_a/dt)/m_a` (mend 5), and for the paper's air phase
    /// `dP/dt = −n P (dΨ/dt)/Ψ` with the growing volume.
    #[test]
    fn air_phase_rates_follow_the_isentrope() {
        let e = env();
        let s = stage(|s| s.discharge_coefficient = 0.85);
        let seg = Segment {
            stage: &s,
            env: &e,
            payload_mass: 0.0,
            prepared: model(adaptive()).prepare(&s, &e),
        };
        let m = model(adaptive());
        let charge = m.charge(&s, &e);
        // Choked, subsonic, and just above ambient.
        for p in [5e5, 1.5e5, 101_325.0 * (1.0 + 1e-10)] {
            let sigma = (p - e.ambient_pressure).sqrt();
            let gas = charge.mass * (p / charge.burnout_pressure).powf(1.0 / 1.4);
            let y = compose(10.0, 20.0, &[0.0, gas, sigma]);
            let phase = if p > 1.9 * e.ambient_pressure {
                Phase::Air
            } else {
                Phase::AirSubsonic
            };
            let ev = m.evaluate(&seg, phase, &y);
            let p_dot = 2.0 * sigma * ev.dy[TANK + OUTLET];
            let by_mass = 1.4 * p * ev.dy[TANK + GAS_MASS] / gas;
            close("dP/dt", p_dot, by_mass, 1e-9);
            assert!(ev.dy[TANK + OUTLET] < 0.0 && ev.dy[TANK + OUTLET].is_finite());
        }
        // At σ = 0 the rate is finite and negative: σ crosses zero at a finite slope.
        let gas = charge.mass * (e.ambient_pressure / charge.burnout_pressure).powf(1.0 / 1.4);
        let ev = m.evaluate(
            &seg,
            Phase::AirSubsonic,
            &compose(10.0, 20.0, &[0.0, gas, 0.0]),
        );
        assert!(ev.dy[TANK + OUTLET] < 0.0 && ev.dy[TANK + OUTLET].is_finite());
        assert_eq!((ev.mass_flow, ev.thrust), (0.0, 0.0));

        let mut mends = Mends::ALL_ON;
        mends.compressible_air_phase = false;
        let paper = model(SimulationSettings {
            mends,
            ..adaptive()
        });
        let p = 3e5;
        let sigma = (p - e.ambient_pressure).sqrt();
        let tank = [0.0, charge.mass * 0.5, sigma];
        let view = paper.tank_view(Phase::Air, &s, &e, &tank);
        let ev = paper.evaluate(&seg, Phase::Air, &compose(10.0, 20.0, &tank));
        let r = 0.85 * s.nozzle_area() / s.inner_area();
        let ve = (2.0 * (p - e.ambient_pressure) / (e.air_density * (1.0 - r * r))).sqrt();
        close("Eq. (11)", ev.jet_velocity, ve, 1e-12);
        close(
            "Eq. (20)",
            ev.thrust,
            e.air_density * 0.85 * s.nozzle_area() * ve * ve,
            1e-12,
        );
        let psi_dot = 0.85 * s.nozzle_area() * ve;
        close(
            "Eq. (13)",
            2.0 * sigma * ev.dy[TANK + OUTLET],
            -1.4 * p * psi_dot / view.air_volume,
            1e-12,
        );
        assert!(view.air_volume > s.bottle_volume());
    }

    /// The quasi-steady switch: Table 1's stage 1 at launch (τ ≈ 0.14 ms < 1 ms) waits for
    /// its start-up transient; once u has settled it switches; a tiny nozzle switches at
    /// once; with `quasi_steady_time = 0` never.
    #[test]
    fn quasi_steady_switch_waits_for_the_start_up_transient() {
        let e = env();
        let m = model(adaptive());
        let s = stage(|_| {});
        let end = |m: &Refined, s: &Stage, tank: &Tank| {
            m.phase_end_value(PhaseEnd::QuasiSteady, Phase::Water, s, &e, tank)
        };
        let mut tank = m.initial_tank(&s, &e);
        let g0 = end(&m, &s, &tank);
        assert!(g0 < 0.0, "{g0}");
        let u_qs = Refined::static_velocity(&m.column(&s, &e, &tank));
        tank[OUTLET] = u_qs;
        assert!(end(&m, &s, &tank) >= 0.0);
        // Every end but the switch is far off at the start.
        let start = m.initial_tank(&s, &e);
        for end in [PhaseEnd::WaterDepleted, PhaseEnd::AirDepleted] {
            assert!(m.phase_end_value(end, Phase::Water, &s, &e, &start) < 0.0);
        }

        let tiny = stage(|s| s.nozzle_area = 1e-6);
        let tank = m.initial_tank(&tiny, &e);
        assert!(end(&m, &tiny, &tank) >= 0.0);

        let never = model(SimulationSettings {
            quasi_steady_time: 0.0,
            ..adaptive()
        });
        let mut tank = never.initial_tank(&s, &e);
        tank[OUTLET] = u_qs;
        assert!(end(&never, &s, &tank) < 0.0);
        assert!(end(&never, &tiny, &tank) < 0.0);
        assert_eq!(
            never.end_phase(PhaseEnd::QuasiSteady, &s, &e, &mut tank),
            Phase::WaterQuasiSteady
        );
    }

    /// Out-of-range states an integrator may try never give NaN.
    #[test]
    fn no_nan_for_odd_trial_states() {
        let e = env();
        for mends in [Mends::ALL_ON, {
            let mut m = Mends::ALL_ON;
            m.unsteady_outflow = false;
            m.compressible_air_phase = false;
            m
        }] {
            let m = model(SimulationSettings {
                mends,
                ..adaptive()
            });
            let s = stage(|_| {});
            let seg = Segment {
                stage: &s,
                env: &e,
                payload_mass: 0.0,
                prepared: model(adaptive()).prepare(&s, &e),
            };
            for tank in [
                [-1e-6, 0.018, 30.0],
                [-1e-6, 0.018, -1e-3],
                [0.0, 0.0, 0.0],
                [0.0, -1e-9, -5.0],
                [1e-15, 0.018, 0.0],
            ] {
                for phase in [
                    Phase::Water,
                    Phase::WaterQuasiSteady,
                    Phase::Air,
                    Phase::Coast,
                    Phase::Waiting,
                ] {
                    // Slot 1 is a pressure while the stage holds water: 0.018 kg of gas
                    // stands for 5.4 bar.
                    let mut tank = tank;
                    if holds_water(phase, &tank) {
                        tank[GAS_PRESSURE] *= 3e7;
                    }
                    let ev = m.evaluate(&seg, phase, &compose(0.0, 0.0, &tank));
                    assert!(
                        ev.dy.iter().all(|x| x.is_finite()) && ev.thrust.is_finite(),
                        "{phase:?} {tank:?} {ev:?}"
                    );
                    let view = m.tank_view(phase, &s, &e, &tank);
                    assert!(view.pressure.is_finite() && view.pressure >= 0.0);
                    for &end in m.phase_ends(phase) {
                        assert!(m.phase_end_value(end, phase, &s, &e, &tank).is_finite());
                    }
                }
            }
        }
    }
}
