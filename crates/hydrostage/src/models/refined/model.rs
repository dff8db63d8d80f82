//! The refined model as the flight driver flies it: its regimes, their ends, the tank's
//! views and scales, and its first steps.

use super::{
    holds_water, Refined, Regime, StageGas, AIR_FIRST_STEP, COAST_FIRST_STEP, GAS_MASS,
    GAS_PRESSURE, OUTLET, OUTLET_ERROR_SCALE, SETTLED, START_UP_FIRST_STEP, VELOCITY_SCALE,
    WATER_FIRST_STEP, WATER_MASS,
};
use crate::models::state::{tank_of, Tank, VELOCITY};
use crate::models::{End, Evaluation, Model, Phase, PhaseEnd, Segment, TankView};
use crate::ode::StateVec;
use crate::physics::ballistic::Ballistic;
use crate::physics::drag::drag_force;
use crate::vehicle::{Environment, Stage};

impl Model for Refined {
    type Prepared = StageGas;
    type Regime = Regime;

    #[inline]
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

    #[inline]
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

    #[inline]
    fn regime(&self, phase: Phase) -> Regime {
        match phase {
            Phase::Waiting => Regime::Waiting,
            Phase::Water => Regime::Water,
            Phase::Air => Regime::Air,
            Phase::Coast => Regime::Coast,
        }
    }

    #[inline]
    fn label(&self, regime: Regime) -> Option<&'static str> {
        match regime {
            Regime::WaterQuasiSteady => Some("water-quasi-steady"),
            Regime::AirSubsonic => Some("air-subsonic"),
            _ => None,
        }
    }

    #[inline]
    fn firing_phase(&self, _stage: &Stage, _env: &Environment, tank: &Tank) -> Phase {
        // The driver ends a phase at once if one of its ends already holds: a stage whose
        // outflow is quasi-steady from the start passes at once to `WaterQuasiSteady`.
        if tank[WATER_MASS] > 0.0 {
            Phase::Water
        } else {
            Phase::Air
        }
    }

    #[inline]
    fn evaluate(&self, seg: &Segment<'_, StageGas>, phase: Regime, y: &StateVec) -> Evaluation {
        self.right_hand_side(seg, phase, y, false)
    }

    #[inline]
    fn evaluate_held(
        &self,
        seg: &Segment<'_, StageGas>,
        phase: Regime,
        y: &StateVec,
    ) -> Evaluation {
        self.right_hand_side(seg, phase, y, true)
    }

    #[inline]
    fn rate(&self, seg: &Segment<'_, StageGas>, phase: Regime, y: &StateVec) -> StateVec {
        self.right_hand_side(seg, phase, y, false).dy
    }

    #[inline]
    fn tank_view(&self, phase: Regime, stage: &Stage, env: &Environment, tank: &Tank) -> TankView {
        let water = tank[WATER_MASS];
        let (pressure, air_volume) = if holds_water(phase, tank) {
            // (A trial state's P may pass below 0; none reported is.)
            (
                tank[GAS_PRESSURE].max(0.0),
                Self::gas_volume(stage, env, water),
            )
        } else {
            let pressure = if matches!(phase, Regime::Air | Regime::AirSubsonic) {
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

    #[inline]
    fn ends(&self, phase: Regime) -> &'static [End<Regime>] {
        match phase {
            Regime::Water if self.mends.unsteady_outflow => &[
                End::Phase(PhaseEnd::WaterDepleted),
                End::Phase(PhaseEnd::AirDepleted),
                End::Regime(Regime::WaterQuasiSteady),
            ],
            Regime::Water | Regime::WaterQuasiSteady => &[
                End::Phase(PhaseEnd::WaterDepleted),
                End::Phase(PhaseEnd::AirDepleted),
            ],
            Regime::Air if self.mends.compressible_air_phase => &[
                End::Phase(PhaseEnd::AirDepleted),
                End::Regime(Regime::AirSubsonic),
            ],
            Regime::Air | Regime::AirSubsonic => &[End::Phase(PhaseEnd::AirDepleted)],
            Regime::Coast | Regime::Waiting => &[],
        }
    }

    #[inline]
    fn end_value(
        &self,
        end: End<Regime>,
        phase: Regime,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
    ) -> f64 {
        let pa = env.ambient_pressure;
        // Each normalised so that it crosses zero with a slope of order one.
        match end {
            End::Phase(PhaseEnd::WaterDepleted) => {
                -tank[WATER_MASS] / (env.water_density * stage.bottle_volume())
            }
            // Under g alone (the tank's view): the flight asks `end_value_at`, which gives
            // the body's apparent gravity.
            End::Regime(Regime::WaterQuasiSteady) => {
                self.quasi_steady_end(stage, env, tank, || 0.0)
            }
            // P falls to the critical ratio: (P* − P)/P_a with P = P_a + σ².
            End::Regime(Regime::AirSubsonic) => {
                let sigma = tank[OUTLET];
                ((self.choked.critical_pressure_ratio - 1.0) * pa - sigma * sigma) / pa
            }
            // No other change of form is watched.
            End::Regime(_) => -1.0,
            End::Phase(PhaseEnd::AirDepleted) => match phase {
                Regime::Water if self.mends.unsteady_outflow => {
                    // u falls through 0: the flow would reverse. u = 0 at the start of the
                    // phase, so the end is at u = −1e-12 × 10 m/s, not at 0.
                    -tank[OUTLET] / VELOCITY_SCALE - 1e-12
                }
                Regime::WaterQuasiSteady => (pa - tank[GAS_PRESSURE]) / pa,
                Regime::Water => {
                    // The paper's: Eq. (11)'s drive 2 (P − P_e) + 2 ρ g h reaches zero.
                    let col = self.column(stage, env, tank);
                    -col.drive * env.water_density / pa
                }
                // σ = √(P − P_a) reaches 0.
                Regime::Air | Regime::AirSubsonic => -tank[OUTLET] / pa.sqrt(),
                Regime::Coast | Regime::Waiting => -1.0,
            },
        }
    }

    #[inline]
    fn end_reads_motion(&self, end: End<Regime>, phase: Regime) -> bool {
        // The quasi-steady switch (τ under the gravity along the axis, the settling under
        // the apparent gravity), and the paper's end of the water phase (its drive holds
        // g h); every other end is the tank's alone (`end_value`).
        match end {
            End::Regime(Regime::WaterQuasiSteady) => true,
            End::Phase(PhaseEnd::AirDepleted) => {
                phase == Regime::Water && !self.mends.unsteady_outflow
            }
            _ => false,
        }
    }

    #[inline]
    fn end_value_at(
        &self,
        end: End<Regime>,
        phase: Regime,
        seg: &Segment<'_, StageGas>,
        y: &StateVec,
    ) -> f64 {
        let tank = tank_of(y);
        match end {
            // The unsteady outflow settles to the quasi-steady velocity under the apparent
            // gravity g + a of the body (the water's head weighs that much), not under g.
            End::Regime(Regime::WaterQuasiSteady) => {
                self.quasi_steady_end(seg.stage, seg.env, &tank, || {
                    self.right_hand_side(seg, Regime::Water, y, false).dy[VELOCITY]
                })
            }
            _ => self.end_value(end, phase, seg.stage, seg.env, &tank),
        }
    }

    #[inline]
    fn end(&self, end: End<Regime>, stage: &Stage, env: &Environment, tank: &mut Tank) {
        match end {
            End::Phase(PhaseEnd::WaterDepleted) => {
                // The gas fills the bottle at the burnout state (the gas law's, which slot 1
                // has followed to within the tolerance); the air phase starts with the
                // charge's gas mass at its σ.
                tank[WATER_MASS] = 0.0;
                let charge = self.charge(stage, env);
                tank[GAS_MASS] = charge.mass;
                tank[OUTLET] = (charge.burnout_pressure - env.ambient_pressure)
                    .max(0.0)
                    .sqrt();
            }
            End::Phase(PhaseEnd::AirDepleted) => {
                if tank[WATER_MASS] <= 0.0 {
                    // Clamp the pressure to P_a: the gas mass at which the law gives P_a (never
                    // raising it, so that the vehicle's mass does not rise), nor below
                    // zero (a fixed step may have carried it past zero).
                    let c = self.charge(stage, env);
                    if c.burnout_pressure > env.ambient_pressure {
                        let m = c.mass
                            * (env.ambient_pressure / c.burnout_pressure)
                                .powf(1.0 / self.air_exponent(env));
                        tank[GAS_MASS] = tank[GAS_MASS].min(m);
                    }
                    tank[GAS_MASS] = tank[GAS_MASS].max(0.0);
                }
                tank[OUTLET] = 0.0;
            }
            // A change of form leaves the tank as it is.
            End::Regime(_) => {}
        }
    }

    #[inline]
    fn carried_mass(&self, stage: &Stage, env: &Environment, tank: &Tank) -> f64 {
        // A carried stage waits.
        let gas = self.counted_gas(Regime::Waiting, tank, || Self::charge_mass(stage, env));
        stage.dry_mass() + tank[WATER_MASS].max(0.0) + gas
    }

    #[inline]
    fn tank_scale(&self, phase: Regime, stage: &Stage, env: &Environment) -> Tank {
        let slot = match phase {
            Regime::Air | Regime::AirSubsonic => env.ambient_pressure.sqrt(),
            Regime::Water => OUTLET_ERROR_SCALE,
            _ => VELOCITY_SCALE,
        };
        // The water and gas at launch (the bottle's worth of water for an air-only stage,
        // whose water slot stays 0: a scale must not be 0); the gas pressure in units of the
        // ambient pressure.
        let water = env.water_density * stage.water_volume();
        let gas = match phase {
            Regime::Water | Regime::WaterQuasiSteady => env.ambient_pressure,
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

    #[inline]
    fn gas_exponent(&self, _env: &Environment) -> f64 {
        self.polytropic_exponent
    }

    #[inline]
    fn exact_separation(&self) -> bool {
        self.mends.exact_separation
    }

    #[inline]
    fn first_step(&self, seg: &Segment<'_, StageGas>, phase: Regime, tank: &Tank) -> Option<f64> {
        let (stage, env) = (seg.stage, seg.env);
        let h = match phase {
            // The start-up transient from u = 0 (see the type's docs): u'' = 0 there, so the
            // generic estimate (Hairer's HINIT, from the change of the derivative over a
            // trial step) sees no curvature and proposes some 20 relaxation times, which
            // fails its error test three times over. Its relaxation time τ at the
            // quasi-steady velocity is the time scale.
            Regime::Water if self.mends.unsteady_outflow && tank[OUTLET] == 0.0 => {
                let col = Self::column_of(&seg.prepared.water, env, tank);
                let u_qs = Self::static_velocity(&col);
                START_UP_FIRST_STEP * Self::inertance(stage, &col) / (col.one_r2 * u_qs)
            }
            // The time the phase would take at its rates at the start: the water to leave,
            // σ to reach 0 (HINIT proposed steps that passed with no error at all, or
            // failed).
            Regime::WaterQuasiSteady => {
                let col = Self::column_of(&seg.prepared.water, env, tank);
                let u = Self::static_velocity(&col);
                WATER_FIRST_STEP * col.water / (env.water_density * col.area * u)
            }
            Regime::Air | Regime::AirSubsonic if self.mends.compressible_air_phase => {
                let sigma = tank[OUTLET];
                let (_, _, _, sigma_dot) =
                    self.compressible_air(phase, stage, env, seg.prepared, sigma);
                AIR_FIRST_STEP * sigma / -sigma_dot
            }
            // An integrated coast (off the vertical, in wind, or with `analytic_coast` off):
            // the drag's time scale `1/√(k g)` (k = drag factor over mass; the time in which
            // gravity would bring the body to its terminal speed). HINIT proposed a fiftieth
            // of it, and the steps took three more to grow to the coast's own.
            Regime::Coast => {
                let k = seg.prepared.drag / self.mass(seg, Regime::Coast, tank);
                COAST_FIRST_STEP / (k * env.gravity).sqrt()
            }
            _ => return None,
        };
        (h.is_finite() && h > 0.0).then_some(h)
    }

    #[inline]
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
            self.mass(seg, Regime::Coast, &tank_of(y)),
        ))
    }
}

impl Refined {
    /// The event function of the switch to quasi-steady outflow with the body's
    /// acceleration `accel()` (a: the apparent gravity is g + a):
    /// `min((t_q − τ)/(t_q + τ), max(settled, (t_s − τ)/(t_s + τ)))`,
    /// where τ = B/((1 − r²) u_qs) is the outflow's relaxation time at the quasi-steady
    /// velocity u_qs under g, t_q the quasi-steady time, t_s the shortest resolved time,
    /// and `settled` is positive once u is within [`SETTLED`] of the quasi-steady velocity
    /// under the apparent gravity, the value it settles to. (τ under g: at the start, u = 0
    /// and the outflow's own recoil makes a, and so u_qs under g + a, far larger than the
    /// flow will be, which would judge a resolvable transient too fast to resolve.)
    ///
    /// While τ is more than three times t_q the first term alone is returned, without a
    /// (an evaluation of the right-hand side): the function is then below −½, far from its
    /// root, and its value there only has to be negative.
    fn quasi_steady_end(
        &self,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
        accel: impl FnOnce() -> f64,
    ) -> f64 {
        let mut col = self.column(stage, env, tank);
        let b = Self::inertance(stage, &col);
        let u_qs = Self::static_velocity(&col);
        // (t − τ)/(t + τ), multiplied through by (1 − r²) u_qs: bounded in [−1, 1], zero
        // where τ = t.
        let stiff = |time: f64| {
            let rate = (1.0 - col.r * col.r) * u_qs * time;
            if rate + b > 0.0 {
                (rate - b) / (rate + b)
            } else {
                -1.0
            }
        };
        let slow = stiff(self.quasi_steady_time);
        if slow < -0.5 {
            return slow;
        }
        let fast = stiff(self.shortest_resolved_time);
        col.drive += accel() * col.head;
        let u_settled = Self::static_velocity(&col);
        let settled = (tank[OUTLET] - (1.0 - SETTLED) * u_settled) / VELOCITY_SCALE;
        slow.min(settled.max(fast))
    }
}
