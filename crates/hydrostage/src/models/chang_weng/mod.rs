//! The Chang & Weng model, made exact as `docs/models/chang-weng.md` describes.
//!
//! Each choice the paper leaves open is marked **Choice:** below.
//!
//! Tank slots: `[Ψ_air (m³), m_i (kg of water), slot 2]`.
//!
//! - With the paper's Euler procedure ([`OutletAcceleration::ForwardDifference`]) the
//!   pressure is not a state: the step-by-step Eq. (13) telescopes to
//!   `P = P_0 (Ψ_0/Ψ_air)^k`, a function of the air volume. Slot 2 is unused.
//! - In the Δt → 0 limit ([`OutletAcceleration::Limit`], for adaptive integrators) slot 2
//!   carries the pressure, so that no power law is evaluated at every stage of every step:
//!   while there is water it is P itself, with `dP/dt = −k P (dΨ_air/dt) / Ψ_air` (Eq. (13)
//!   differentiated; `P Ψ_air^k` is its exact invariant). Once the water is gone it is
//!   `σ = √(P − P_e)`: in the air phase `v_e ∝ √(P − P_e)`, whose derivative is unbounded
//!   as the pressure reaches ambient, so an integrator in P would shrink its step to
//!   nothing at the end of the phase; in σ the same equations read `v_e = c σ`,
//!   `dσ/dt = −k P A_e c / (2 Ψ_air)` with `c = √(2 / (ρ_air (1 − r²)))` (Eqs. (11), (13),
//!   (14)): smooth, with σ crossing zero at a finite slope where the phase ends.

#[cfg(test)]
mod tests;

use super::state::{Tank, HEIGHT, TANK, VELOCITY};
use super::{End, Evaluation, Model, Phase, PhaseEnd, Segment, TankView};
use crate::ode::StateVec;
use crate::physics::ballistic::Ballistic;
use crate::physics::{drag::drag_force, gas, nozzle};
use crate::vehicle::{Environment, Stage};

/// How the rate of change of the outlet velocity, v̇_e in Eq. (9), is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutletAcceleration {
    /// The paper's Eq. (12) as a forward difference over the Euler step `dt`:
    /// `v̇_e(t) = (v_e(t + dt) − v_e(t)) / dt`, with `v_e(t + dt)` from Eq. (11) at the
    /// pressure and water one Euler step ahead. **Choice:** in the step where the water
    /// runs out, `v̇_e = 0` (`docs/models/chang-weng.md`).
    ForwardDifference {
        /// The Euler step, s.
        dt: f64,
    },
    /// The Δt → 0 limit of the forward difference: `dv_e/dt` along the solution, by the
    /// chain rule through pressure and water height (for adaptive integrators).
    Limit,
}

/// What the Δt → 0 limit's right-hand side works out once per firing stage
/// ([`Model::prepare`]): the constant factors of its equations, so that an evaluation
/// multiplies where it would divide and takes no square root of a constant (an adaptive
/// flight's time is mostly the chain of its right-hand sides, one after another, and a
/// division or a square root is several multiplications' worth of that chain).
#[derive(Debug, Clone, Copy)]
pub struct StageConstants {
    /// `r = A_e/A_i`.
    r: f64,
    /// `1 / (ρ (1 − r²))`, m³/kg: Eq. (11)'s denominator for water.
    water_outflow: f64,
    /// `2 g / A_i`, m/(s² kg): Eq. (11)'s head term per kg of water, `2 ρ g h = 2 g m/A_i`,
    /// under the environment's g.
    head_per_kg: f64,
    /// `2 / A_i`, 1/m²: the head term per kg of water and per m/s² of gravity, for a
    /// flight whose axis is off the vertical (the water's head then weighs the share of g
    /// along the axis).
    head_per_kg_g: f64,
    /// The environment's g the constants were worked out with, m/s².
    gravity: f64,
    /// `c = √(2/(ρ_air (1 − r²)))`: the air phase's `v_e = c σ`.
    air_outflow: f64,
    /// `k A_e c / 2`: the air phase's `dσ/dt = −(k A_e c/2) P/Ψ_air`.
    sigma_rate: f64,
    /// `ρ_air c² A_e`: the air phase's thrust per σ², Eq. (20).
    air_thrust: f64,
    /// `½ ρ_air C_D A_cs`: Eq. (4)'s drag per V|V|.
    drag: f64,
}

/// The paper's model. See the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChangWeng {
    /// How v̇_e is computed.
    pub outlet_acceleration: OutletAcceleration,
}

const AIR_VOLUME: usize = 0;
const WATER_MASS: usize = 1;
/// P while there is water, σ = √(P − P_e) after (Δt → 0 limit only).
const PRESSURE: usize = 2;

/// The first step of an air phase for an adaptive integrator at the default tolerance, in
/// units of the time σ would take to reach 0 at its rate at the start (see
/// [`Model::first_step`]): the value among those tried with `examples/tolerance_scan` that
/// takes the fewest evaluations while keeping the apogee's error well inside the default
/// tolerance's millimetre.
const AIR_FIRST_STEP: f64 = 0.2;

/// The first step of a water phase, likewise, in units of the time the water would take
/// to leave at its initial flow; larger values save a few evaluations but pass the
/// millimetre on some rockets.
const WATER_FIRST_STEP: f64 = 0.15;

impl ChangWeng {
    /// The model as the paper runs it with Euler steps of `dt`.
    pub fn paper(dt: f64) -> Self {
        Self {
            outlet_acceleration: OutletAcceleration::ForwardDifference { dt },
        }
    }

    /// The model's Δt → 0 limit, for adaptive integrators: v̇_e by the chain rule.
    pub fn limit() -> Self {
        Self {
            outlet_acceleration: OutletAcceleration::Limit,
        }
    }

    fn is_limit(&self) -> bool {
        self.outlet_acceleration == OutletAcceleration::Limit
    }

    /// Eq. (16): the shell, the water left, and everything carried above, kg.
    /// (No clamp of the water at 0: an adaptive integrator's trial stages may pass the end
    /// of the water phase, where the smooth continuation is what it needs; Euler clamps
    /// the water itself at the end of the step that empties it.)
    fn mass(seg: &Segment<'_, StageConstants>, y: &StateVec) -> f64 {
        seg.stage.dry_mass() + y[TANK + WATER_MASS] + seg.payload_mass
    }

    /// The pressure of a tank in `phase`, Pa: from Eq. (13), or from slot 2 in the Δt → 0
    /// limit (see the module docs).
    fn tank_pressure(&self, phase: Phase, stage: &Stage, env: &Environment, tank: &Tank) -> f64 {
        if !self.is_limit() {
            return Self::pressure(stage, env, tank[AIR_VOLUME]);
        }
        let sigma_form = match phase {
            Phase::Water => false,
            Phase::Air => true,
            Phase::Coast | Phase::Waiting => tank[WATER_MASS] <= 0.0,
        };
        if sigma_form {
            // σ|σ|, not σ²: the same for σ >= 0, and monotone past the end of the outflow
            // (trial states only), so that an event on the pressure (the check valve's)
            // cannot cross and cross back within a step that also holds that end.
            env.ambient_pressure + tank[PRESSURE] * tank[PRESSURE].abs()
        } else {
            tank[PRESSURE]
        }
    }

    /// Pressure from Eq. (13) at air volume `air_volume`, Pa.
    fn pressure(stage: &Stage, env: &Environment, air_volume: f64) -> f64 {
        gas::isentropic_pressure(
            stage.pressure(),
            stage.air_volume(),
            air_volume,
            env.heat_capacity_ratio,
        )
    }

    /// Eq. (11) for water. **Choice:** the head h_i − h_e is the height of a cylinder of
    /// the stage's inner area holding the water, `h = m_i / (ρ A_i)`.
    fn water_velocity(stage: &Stage, env: &Environment, pressure: f64, water: f64) -> f64 {
        nozzle::outlet_velocity(
            pressure,
            env.ambient_pressure,
            env.water_density,
            env.gravity,
            water / (env.water_density * stage.inner_area()),
            stage.area_ratio(),
        )
    }

    /// Eq. (11) for the paper's air phase. **Choice (the paper's words read literally):**
    /// the density is the ambient air density ρ_air and h = 0.
    fn air_velocity(stage: &Stage, env: &Environment, air_volume: f64) -> f64 {
        nozzle::outlet_velocity(
            Self::pressure(stage, env, air_volume),
            env.ambient_pressure,
            env.air_density,
            env.gravity,
            0.0,
            stage.area_ratio(),
        )
    }

    /// Eq. (12) as the paper steps it: v̇_e, m/s², for the water phase at air volume
    /// `air_volume` with water `water` and outlet velocity `ve`, as the forward difference
    /// over the Euler step `dt` ([`OutletAcceleration::ForwardDifference`]).
    fn forward_difference(
        stage: &Stage,
        env: &Environment,
        (air_volume, water): (f64, f64),
        ve: f64,
        dt: f64,
    ) -> f64 {
        let area_flow = stage.nozzle_area() * ve;
        let water_next = water - env.water_density * area_flow * dt;
        if water_next <= 0.0 {
            0.0
        } else {
            let air_next = air_volume + area_flow * dt;
            let p_next = Self::pressure(stage, env, air_next);
            (Self::water_velocity(stage, env, p_next, water_next) - ve) / dt
        }
    }

    /// The right-hand side of the Δt → 0 limit (adaptive integrators): the equations of
    /// [`Self::paper_right_hand_side`] with v̇_e by the chain rule and the tank in P (water) or σ
    /// (air), their constant factors taken from [`StageConstants`] and each division by a
    /// state (Ψ_air, M) made once. The same model; the roundings differ from the paper's
    /// path by a few ulps.
    #[inline(always)]
    fn limit_right_hand_side(
        seg: &Segment<'_, StageConstants>,
        phase: Phase,
        y: &StateVec,
    ) -> Evaluation {
        let (stage, env, c) = (seg.stage, seg.env, &seg.prepared);
        let v = y[VELOCITY];
        let air_volume = y[TANK + AIR_VOLUME];
        let water = y[TANK + WATER_MASS];
        let drag = c.drag * v * v.abs();
        let a_e = stage.nozzle_area();
        let mass = Self::mass(seg, y);
        // Off the chain through the stages: ready before the forces are.
        let per_mass = 1.0 / mass;
        let mut dy = [0.0; crate::ode::DIM];
        dy[HEIGHT] = v;
        let (thrust, jet_velocity, mass_flow) = match phase {
            Phase::Water => {
                let p = y[TANK + PRESSURE];
                let per_volume = 1.0 / air_volume;
                // Eq. (11): v_e² = (2 (P − P_e) + 2 ρ g h) / (ρ (1 − r²)).
                let drive = 2.0 * (p - env.ambient_pressure) + c.head_per_kg(env) * water;
                let ve = if drive <= 0.0 {
                    0.0
                } else {
                    (drive * c.water_outflow).sqrt()
                };
                // v̇_e by the chain rule: v_e² = (2(P − P_e) + 2ρgh)/(ρ(1 − r²)), so
                // 2 v_e v̇_e = (2 Ṗ + 2ρg ḣ)/(ρ(1 − r²)) with Ṗ = −k P A_e v_e/Ψ_air
                // (Eq. (13) with Eq. (14)) and ḣ = −A_e v_e/A_i: v_e cancels.
                let ve_dot = if ve <= 0.0 {
                    0.0
                } else {
                    (-env.heat_capacity_ratio * p * a_e * per_volume
                        - env.water_density * env.gravity * c.r)
                        * c.water_outflow
                };
                let mass_flow = env.water_density * ve * a_e;
                dy[TANK + AIR_VOLUME] = a_e * ve;
                dy[TANK + WATER_MASS] = -mass_flow;
                dy[TANK + PRESSURE] = -env.heat_capacity_ratio * p * a_e * ve * per_volume;
                let thrust = env.ambient_pressure * a_e + water * c.r * ve_dot
                    - (c.r - 1.0) * env.water_density * a_e * ve * ve;
                (thrust, ve, mass_flow)
            }
            Phase::Air => {
                let sigma = y[TANK + PRESSURE];
                let p = env.ambient_pressure + sigma * sigma;
                dy[TANK + PRESSURE] = -c.sigma_rate * p / air_volume;
                let ve = c.air_outflow * sigma;
                dy[TANK + AIR_VOLUME] = a_e * ve;
                (c.air_thrust * sigma * sigma, ve, env.air_density * ve * a_e)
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

    /// The right-hand side of the paper's procedure (Euler at `dt`), for both
    /// [`Model::evaluate`] and [`Model::rate`]: inlined into each, so that the rate's copy
    /// keeps only what `dy` needs.
    #[inline(always)]
    fn paper_right_hand_side(
        seg: &Segment<'_, StageConstants>,
        phase: Phase,
        y: &StateVec,
        dt: f64,
    ) -> Evaluation {
        let (stage, env) = (seg.stage, seg.env);
        let v = y[VELOCITY];
        let air_volume = y[TANK + AIR_VOLUME];
        let water = y[TANK + WATER_MASS];
        // Eq. (4): drag on the outer area of the firing (lowest) stage.
        let drag = drag_force(
            env.air_density,
            v,
            stage.outer_area(),
            stage.drag_coefficient(),
        );
        let r = stage.area_ratio();
        let a_e = stage.nozzle_area();
        let mut dy = [0.0; crate::ode::DIM];
        dy[HEIGHT] = v;
        let mass = Self::mass(seg, y);
        let (thrust, jet_velocity, mass_flow) = match phase {
            Phase::Water => {
                let p = Self::pressure(stage, env, air_volume);
                let ve = Self::water_velocity(stage, env, p, water);
                let ve_dot = Self::forward_difference(stage, env, (air_volume, water), ve, dt);
                let mass_flow = env.water_density * ve * a_e;
                // Eq. (14) and Eq. (15).
                dy[TANK + AIR_VOLUME] = a_e * ve;
                dy[TANK + WATER_MASS] = -mass_flow;
                // Eq. (9) solved for M V̇: outlet pressure, control volume, control surface.
                let thrust = env.ambient_pressure * a_e + water * r * ve_dot
                    - (r - 1.0) * env.water_density * a_e * ve * ve;
                (thrust, ve, mass_flow)
            }
            Phase::Air => {
                let ve = Self::air_velocity(stage, env, air_volume);
                // Eq. (14), the air "leaving"; Eq. (20), the air's own mass neglected as in
                // the paper.
                dy[TANK + AIR_VOLUME] = a_e * ve;
                let thrust = env.air_density * ve * ve * a_e;
                (thrust, ve, env.air_density * ve * a_e)
            }
            // Eq. (21).
            Phase::Coast | Phase::Waiting => (0.0, 0.0, 0.0),
        };
        dy[VELOCITY] = (thrust - drag - mass * env.gravity) / mass;
        Evaluation {
            dy,
            thrust,
            drag,
            mass,
            jet_velocity,
            mass_flow,
        }
    }
}

impl StageConstants {
    /// `2 g / A_i` under the gravity of `env` (the flight's share of g along the body's
    /// axis).
    #[inline(always)]
    fn head_per_kg(&self, env: &Environment) -> f64 {
        if env.gravity == self.gravity {
            self.head_per_kg
        } else {
            self.head_per_kg_g * env.gravity
        }
    }
}

impl Model for ChangWeng {
    type Prepared = StageConstants;
    /// The paper's model has one form per phase.
    type Regime = Phase;

    fn prepare(&self, stage: &Stage, env: &Environment) -> StageConstants {
        let r = stage.area_ratio();
        let air_outflow = (2.0 / (env.air_density * (1.0 - r * r))).sqrt();
        StageConstants {
            r,
            water_outflow: 1.0 / (env.water_density * (1.0 - r * r)),
            head_per_kg: 2.0 * env.gravity / stage.inner_area(),
            head_per_kg_g: 2.0 / stage.inner_area(),
            gravity: env.gravity,
            air_outflow,
            sigma_rate: env.heat_capacity_ratio * stage.nozzle_area() * air_outflow / 2.0,
            air_thrust: env.air_density * air_outflow * air_outflow * stage.nozzle_area(),
            drag: drag_force(
                env.air_density,
                1.0,
                stage.outer_area(),
                stage.drag_coefficient(),
            ),
        }
    }

    fn gas_exponent(&self, env: &Environment) -> f64 {
        // The paper's adiabatic expansion, Eq. (13).
        env.heat_capacity_ratio
    }

    fn initial_tank(&self, stage: &Stage, env: &Environment) -> Tank {
        let water = stage.water_volume() * env.water_density;
        let slot = match (self.is_limit(), water > 0.0) {
            (false, _) => 0.0,
            (true, true) => stage.pressure(),
            (true, false) => (stage.pressure() - env.ambient_pressure).max(0.0).sqrt(),
        };
        [stage.air_volume(), water, slot]
    }

    fn regime(&self, phase: Phase) -> Phase {
        phase
    }

    fn firing_phase(&self, _stage: &Stage, _env: &Environment, tank: &Tank) -> Phase {
        // A phase whose end already holds is ended at once by the driver, so a stage with
        // water starts in the water phase and one without in the air phase.
        if tank[WATER_MASS] > 0.0 {
            Phase::Water
        } else {
            Phase::Air
        }
    }

    fn evaluate(
        &self,
        seg: &Segment<'_, StageConstants>,
        phase: Phase,
        y: &StateVec,
    ) -> Evaluation {
        match self.outlet_acceleration {
            OutletAcceleration::ForwardDifference { dt } => {
                Self::paper_right_hand_side(seg, phase, y, dt)
            }
            OutletAcceleration::Limit => Self::limit_right_hand_side(seg, phase, y),
        }
    }

    fn rate(&self, seg: &Segment<'_, StageConstants>, phase: Phase, y: &StateVec) -> StateVec {
        match self.outlet_acceleration {
            OutletAcceleration::ForwardDifference { dt } => {
                Self::paper_right_hand_side(seg, phase, y, dt).dy
            }
            OutletAcceleration::Limit => Self::limit_right_hand_side(seg, phase, y).dy,
        }
    }

    fn tank_view(&self, phase: Phase, stage: &Stage, env: &Environment, tank: &Tank) -> TankView {
        TankView {
            pressure: self.tank_pressure(phase, stage, env, tank),
            water_volume: tank[WATER_MASS].max(0.0) / env.water_density,
            // In the air phase this is the paper's growing volume of Eq. (14), which passes
            // the bottle volume: the air that has left is counted at the falling pressure.
            air_volume: tank[AIR_VOLUME],
        }
    }

    fn ends(&self, phase: Phase) -> &'static [End<Phase>] {
        match phase {
            Phase::Water => &[
                End::Phase(PhaseEnd::WaterDepleted),
                End::Phase(PhaseEnd::AirDepleted),
            ],
            Phase::Air => &[End::Phase(PhaseEnd::AirDepleted)],
            Phase::Coast | Phase::Waiting => &[],
        }
    }

    #[inline]
    fn end_value(
        &self,
        end: End<Phase>,
        phase: Phase,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
    ) -> f64 {
        match end {
            // Normalised so that both cross zero with slopes of order one.
            End::Phase(PhaseEnd::WaterDepleted) => {
                -tank[WATER_MASS] / env.water_density / stage.bottle_volume()
            }
            // The paper's model has no changes of form within a phase.
            End::Regime(_) => -1.0,
            End::Phase(PhaseEnd::AirDepleted) if phase == Phase::Air && self.is_limit() => {
                -tank[PRESSURE] / env.ambient_pressure.sqrt()
            }
            End::Phase(PhaseEnd::AirDepleted) => {
                let p = self.tank_pressure(phase, stage, env, tank);
                let head = tank[WATER_MASS].max(0.0) / (env.water_density * stage.inner_area());
                let density = if tank[WATER_MASS] > 0.0 {
                    env.water_density
                } else {
                    env.air_density
                };
                -nozzle::driving_term(p, env.ambient_pressure, density, env.gravity, head)
                    / env.ambient_pressure
            }
        }
    }

    fn end(&self, end: End<Phase>, stage: &Stage, env: &Environment, tank: &mut Tank) {
        match end {
            End::Phase(PhaseEnd::WaterDepleted) => {
                // Choice (`docs/models/chang-weng.md`): clamp the water to 0 and the air to the bottle
                // volume; the pressure follows from Eq. (13) at Ψ_b.
                tank[WATER_MASS] = 0.0;
                tank[AIR_VOLUME] = stage.bottle_volume();
                if self.is_limit() {
                    let p = Self::pressure(stage, env, tank[AIR_VOLUME]);
                    tank[PRESSURE] = (p - env.ambient_pressure).max(0.0).sqrt();
                }
            }
            End::Phase(PhaseEnd::AirDepleted) => {
                if tank[WATER_MASS] <= 0.0 {
                    // Clamp the pressure to P_e: the volume at which Eq. (13) gives P_e.
                    tank[AIR_VOLUME] = gas::isentropic_volume(
                        stage.pressure(),
                        stage.air_volume(),
                        env.ambient_pressure,
                        env.heat_capacity_ratio,
                    );
                    tank[PRESSURE] = 0.0;
                }
            }
            // Never watched by this model.
            End::Regime(_) => {}
        }
    }

    fn first_step(
        &self,
        seg: &Segment<'_, StageConstants>,
        phase: Phase,
        tank: &Tank,
    ) -> Option<f64> {
        // From the time the phase would take at its rates at the start: the water to leave,
        // σ to reach 0. An estimate from the derivatives there (Hairer's HINIT) misjudges
        // both: far too short a step for a water phase, too long for an air phase.
        if !self.is_limit() {
            return None;
        }
        let (stage, env, c) = (seg.stage, seg.env, &seg.prepared);
        let h = match phase {
            Phase::Water => {
                // Eq. (11) at the start: the water's mass over its initial mass flow.
                let water = tank[WATER_MASS];
                let drive = 2.0 * (tank[PRESSURE] - env.ambient_pressure) + c.head_per_kg * water;
                let ve = (drive * c.water_outflow).sqrt();
                WATER_FIRST_STEP * water / (env.water_density * stage.nozzle_area() * ve)
            }
            Phase::Air => {
                let sigma = tank[PRESSURE];
                let p = env.ambient_pressure + sigma * sigma;
                AIR_FIRST_STEP * sigma * tank[AIR_VOLUME] / (c.sigma_rate * p)
            }
            _ => return None,
        };
        (h.is_finite() && h > 0.0).then_some(h)
    }

    fn ballistic_coast(
        &self,
        seg: &Segment<'_, StageConstants>,
        y: &StateVec,
    ) -> Option<Ballistic> {
        // Eq. (21): gravity and the drag of Eq. (4) on a constant mass, the tank frozen.
        Some(Ballistic::new(
            seg.env.gravity,
            seg.prepared.drag,
            Self::mass(seg, y),
        ))
    }

    /// The water phase's outlet-pressure term `P_e A_e` of Eq. (9): the paper counts the
    /// ambient pressure at the outlet but not on the rest of the body, where it cancels it.
    /// **Choice:** the pad holds the rocket until the thrust without it exceeds the
    /// weight, so that a stage charged to ambient pressure, or just above, stays on the
    /// pad as a real one does (with the term, an uncharged 2 L bottle would lift off on
    /// 28 N it does not have). Once free, the rocket flies by the paper's Eq. (9) as printed.
    fn unfelt_on_pad(&self, seg: &Segment<'_, StageConstants>, phase: Phase, y: &StateVec) -> f64 {
        if phase == Phase::Water {
            seg.env.ambient_pressure * seg.stage.nozzle_area() / Self::mass(seg, y)
        } else {
            0.0
        }
    }

    fn carried_mass(&self, stage: &Stage, _env: &Environment, tank: &Tank) -> f64 {
        // The air's mass is neglected, as in the paper.
        stage.dry_mass() + tank[WATER_MASS].max(0.0)
    }

    fn tank_scale(&self, phase: Phase, stage: &Stage, env: &Environment) -> Tank {
        let pressure = match phase {
            Phase::Air => env.ambient_pressure.sqrt(),
            _ => env.ambient_pressure,
        };
        [
            stage.bottle_volume(),
            stage.bottle_volume() * env.water_density,
            pressure,
        ]
    }
}
