//! The Chang & Weng model, as `shared/docs/paper-model.md` makes it exact.
//!
//! Each choice the paper leaves open is marked **Choice:** below.
//!
//! Tank slots: `[Ψ_air (m³), m_i (kg of water), unused]`. The pressure is not a state: the
//! paper's step-by-step Eq. (13) telescopes to `P = P_0 (Ψ_0/Ψ_air)^k`, so it is a
//! function of the air volume.

use super::{Evaluation, Model, PhaseEnd, Segment, TankView};
use crate::flight::{Phase, StateVec, Tank, TANK, VELOCITY};
use crate::physics::{drag::drag_force, gas, nozzle};
use crate::vehicle::{Environment, Stage};

/// How the rate of change of the outlet velocity, v̇_e in Eq. (9), is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutletAcceleration {
    /// The paper's Eq. (12) as a forward difference over the Euler step `dt`:
    /// `v̇_e(t) = (v_e(t + dt) − v_e(t)) / dt`, with `v_e(t + dt)` from Eq. (11) at the
    /// pressure and water one Euler step ahead. **Choice:** in the step where the water
    /// runs out, `v̇_e = 0` (paper-model.md).
    ForwardDifference {
        /// The Euler step, s.
        dt: f64,
    },
    /// The Δt → 0 limit of the forward difference: `dv_e/dt` along the solution, by the
    /// chain rule through pressure and water height (for adaptive integrators).
    Limit,
}

/// The paper's model. See the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChangWeng {
    /// How v̇_e is computed.
    pub outlet_acceleration: OutletAcceleration,
}

const AIR_VOLUME: usize = 0;
const WATER_MASS: usize = 1;

impl ChangWeng {
    /// The model as the paper runs it with Euler steps of `dt`.
    pub fn paper(dt: f64) -> Self {
        Self {
            outlet_acceleration: OutletAcceleration::ForwardDifference { dt },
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
    fn water_velocity(stage: &Stage, env: &Environment, air_volume: f64, water: f64) -> f64 {
        nozzle::outlet_velocity(
            Self::pressure(stage, env, air_volume),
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

    /// v̇_e, m/s², for the water phase at outlet velocity `ve`.
    fn outlet_acceleration(
        &self,
        stage: &Stage,
        env: &Environment,
        air_volume: f64,
        water: f64,
        ve: f64,
    ) -> f64 {
        let area_flow = stage.nozzle_area() * ve;
        match self.outlet_acceleration {
            OutletAcceleration::ForwardDifference { dt } => {
                let water_next = water - env.water_density * area_flow * dt;
                if water_next <= 0.0 {
                    0.0
                } else {
                    let air_next = air_volume + area_flow * dt;
                    (Self::water_velocity(stage, env, air_next, water_next) - ve) / dt
                }
            }
            OutletAcceleration::Limit => {
                // v_e² = (2(P − P_e) + 2ρgh) / (ρ(1 − r²)), so 2 v_e v̇_e = (2 Ṗ + 2ρg ḣ)/(ρ(1 − r²))
                // with Ṗ = −k P A_e v_e / Ψ_air (Eq. (13) with Eq. (14)) and
                // ḣ = −A_e v_e / A_i: v_e cancels.
                if ve <= 0.0 {
                    return 0.0;
                }
                let r = stage.area_ratio();
                let p = Self::pressure(stage, env, air_volume);
                let k = env.heat_capacity_ratio;
                let rho = env.water_density;
                (-k * p * stage.nozzle_area() / air_volume - rho * env.gravity * r)
                    / (rho * (1.0 - r * r))
            }
        }
    }
}

impl Model for ChangWeng {
    fn initial_tank(&self, stage: &Stage, env: &Environment) -> Tank {
        [
            stage.air_volume(),
            stage.water_volume() * env.water_density,
            0.0,
        ]
    }

    fn initial_phase(&self, _stage: &Stage, _env: &Environment, tank: &Tank) -> Phase {
        // A phase whose end already holds is ended at once by the driver, so a stage with
        // water starts in the water phase and one without in the air phase.
        if tank[WATER_MASS] > 0.0 {
            Phase::Water
        } else {
            Phase::Air
        }
    }

    fn evaluate(&self, seg: &Segment<'_>, phase: Phase, y: &StateVec) -> Evaluation {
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
        let mut dy = [v, 0.0, 0.0, 0.0, 0.0];
        // Eq. (16): the shell, the water left, and everything carried above.
        let mass = stage.dry_mass() + water.max(0.0) + seg.payload_mass;
        let thrust = match phase {
            Phase::Water => {
                let ve = Self::water_velocity(stage, env, air_volume, water);
                let ve_dot = self.outlet_acceleration(stage, env, air_volume, water, ve);
                dy[TANK + AIR_VOLUME] = a_e * ve; // Eq. (14)
                dy[TANK + WATER_MASS] = -env.water_density * ve * a_e; // Eq. (15)
                                                                       // Eq. (9) solved for M V̇: outlet pressure, control volume, control surface.
                env.ambient_pressure * a_e + water * r * ve_dot
                    - (r - 1.0) * env.water_density * a_e * ve * ve
            }
            Phase::Air => {
                let ve = Self::air_velocity(stage, env, air_volume);
                dy[TANK + AIR_VOLUME] = a_e * ve; // Eq. (14), the air "leaving"
                                                  // Eq. (20); the air's own mass is neglected, as in the paper.
                env.air_density * ve * ve * a_e
            }
            // Eq. (21).
            Phase::Coast | Phase::Waiting => 0.0,
        };
        dy[VELOCITY] = (thrust - drag - mass * env.gravity) / mass;
        Evaluation {
            dy,
            thrust,
            drag,
            mass,
        }
    }

    fn tank_view(&self, stage: &Stage, env: &Environment, tank: &Tank) -> TankView {
        TankView {
            pressure: Self::pressure(stage, env, tank[AIR_VOLUME]),
            water_volume: tank[WATER_MASS].max(0.0) / env.water_density,
            // In the air phase this is the paper's growing volume of Eq. (14), which passes
            // the bottle volume: the air that has left is counted at the falling pressure.
            air_volume: tank[AIR_VOLUME],
        }
    }

    fn phase_ends(&self, phase: Phase) -> &'static [PhaseEnd] {
        match phase {
            Phase::Water => &[PhaseEnd::WaterDepleted, PhaseEnd::AirDepleted],
            Phase::Air => &[PhaseEnd::AirDepleted],
            Phase::Coast | Phase::Waiting => &[],
        }
    }

    fn phase_end_value(&self, end: PhaseEnd, stage: &Stage, env: &Environment, tank: &Tank) -> f64 {
        let p = Self::pressure(stage, env, tank[AIR_VOLUME]);
        match end {
            // Normalised so that both cross zero with slopes of order one.
            PhaseEnd::WaterDepleted => {
                -tank[WATER_MASS] / env.water_density / stage.bottle_volume()
            }
            PhaseEnd::AirDepleted => {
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

    fn end_phase(&self, end: PhaseEnd, stage: &Stage, env: &Environment, tank: &mut Tank) -> Phase {
        match end {
            PhaseEnd::WaterDepleted => {
                // Choice (paper-model.md): clamp the water to 0 and the air to the bottle
                // volume; the pressure follows from Eq. (13) at Ψ_b.
                tank[WATER_MASS] = 0.0;
                tank[AIR_VOLUME] = stage.bottle_volume();
                self.initial_phase(stage, env, tank)
            }
            PhaseEnd::AirDepleted => {
                if tank[WATER_MASS] <= 0.0 {
                    // Clamp the pressure to P_e: the volume at which Eq. (13) gives P_e.
                    tank[AIR_VOLUME] = gas::isentropic_volume(
                        stage.pressure(),
                        stage.air_volume(),
                        env.ambient_pressure,
                        env.heat_capacity_ratio,
                    );
                }
                Phase::Coast
            }
        }
    }

    fn carried_mass(&self, stage: &Stage, _env: &Environment, tank: &Tank) -> f64 {
        // The air's mass is neglected, as in the paper.
        stage.dry_mass() + tank[WATER_MASS].max(0.0)
    }
}
