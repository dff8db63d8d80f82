//! The refined model (`docs/models/refined.md`): the paper's structure (stages, check
//! valve, water phase, air phase, coast) with seven mends, each of which can be switched off
//! alone ([`Mends`]); with a mend off, that aspect falls back to the paper's treatment as in
//! [`super::chang_weng`] (its Δt → 0 limit).
//!
//! - [`water`]: the water phase's forms: unsteady outflow under apparent gravity with the
//!   water's inertance (mend 2), its quasi-steady limit, and the paper's form;
//! - [`air`]: the air phase's forms: choked and subsonic compressible nozzle flow (mend 5),
//!   and the paper's form;
//! - this file: the model's state, regimes, gas charge, right-hand side and phase ends.
//!
//! # Tank slots
//!
//! `[m_w (kg of water), slot 1, slot 2]`, where slot 1 is the gas pressure P, Pa, while the
//! stage holds its water (`dP/dt = −n P (dΨ/dt)/Ψ`, the gas law differentiated; the gas
//! mass is the charge's then), and the gas mass m_a, kg, after the water; slot 2 is the
//! outlet velocity u, m/s, in the unsteady water regime (unused where u is algebraic) and
//! `σ = √(P − P_a)`, √Pa, in the air phase, where the outflow's `√(P − P_a)` would make
//! `dP/dt` unbounded at the phase's end (σ crosses zero at a finite slope).
//!
//! # Sources
//!
//! Chang & Weng (the paper); Prusa, "Hydrodynamics of a water rocket", SIAM Review 42(4),
//! 2000; Gommes, "A more thorough analysis of water rockets", Am. J. Phys. 78(3), 2010
//! (unsteady outflow, apparent gravity); Barrio-Perotti et al., Eur. J. Phys. 31, 2010 (the
//! air phase); Wheeler, "Modeling the thrust phase", BYU, 2002 (choked blow-down); Romanelli
//! et al., arXiv:1211.1923 (polytropic exponent).

mod air;
mod mends;
mod model;
#[cfg(test)]
mod tests;
mod water;

pub use mends::Mends;

use air::AirConstants;
use water::{Body, WaterConstants};

use super::state::{tank_of, Tank, HEIGHT, TANK, VELOCITY};
use super::{Evaluation, Segment};
use crate::ode::StateVec;
use crate::physics::compressible::{self, IdealGas};
use crate::vehicle::{Environment, Stage};

const WATER_MASS: usize = 0;
/// m_a after the water phase (see the module docs).
const GAS_MASS: usize = 1;
/// P while the stage holds its water (the same slot as [`GAS_MASS`]).
const GAS_PRESSURE: usize = 1;
/// u in the water phase, σ = √(P − P_a) in the air phase.
const OUTLET: usize = 2;

/// Scale of the outlet velocity u, m/s: the unit of the flow-stop event function and of
/// the settled test.
const VELOCITY_SCALE: f64 = 10.0;

/// Scale of u for the adaptive integrator's absolute tolerance, m/s (`atol` times this).
/// Far above u itself, so that u's own error, not its share of the flight's, is what this
/// loosens: u is a fast state that forgets its errors (an error in it decays within the
/// relaxation time τ), and what it leaves on the flight is the column's momentum
/// `m_w r u`, a fraction r of the jet's.
const OUTLET_ERROR_SCALE: f64 = 1000.0;

/// The first step of a start-up transient at the model's default tolerance, in its
/// relaxation times τ (see [`Model::first_step`]): about what the step control settles at
/// in the transient, 0.25 to 0.4 τ.
const START_UP_FIRST_STEP: f64 = 0.3;

/// The first step of the quasi-steady water regime and of the air phase at the model's
/// default tolerance, in units of the time the phase would take at its rates at the start
/// (see [`Model::first_step`]), as the paper model's: the values among those tried with
/// `examples/tolerance_scan` that take the fewest evaluations while keeping the apogee's
/// error well inside the default tolerance's millimetre.
const WATER_FIRST_STEP: f64 = 0.15;
/// See [`WATER_FIRST_STEP`].
const AIR_FIRST_STEP: f64 = 0.2;
/// The first step of an integrated coast, as a fraction of the drag's time scale
/// `1/√(k g)` ([`Model::first_step`](crate::models::Model::first_step)): Table 1 off an 80°
/// rail in wind takes 560 evaluations with 0.05 against 586 with Hairer's estimate (0.02:
/// 572, 0.1: 560, 0.2: 566).
const COAST_FIRST_STEP: f64 = 0.05;

/// Smallest inertance length B used, m. B = h r + L_n reaches 0 only with the water (and
/// L_n = 0); trial stages of an integrator just past the end of the water phase may see it
/// at or below 0, where `du/dt = …/B` would be infinite. The quasi-steady switch normally
/// takes over long before.
const MIN_INERTANCE: f64 = 1e-9;

/// The start-up transient is over when u is within this fraction of u_qs.
const SETTLED: f64 = 1e-4;

/// The forms the refined model gives the phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Regime {
    /// Carried, not firing.
    Waiting,
    /// The water phase: unsteady outflow with u a state (mend 2), or the paper's form.
    Water,
    /// The water phase with u at its quasi-steady value, once the outflow's relaxation is
    /// too fast to resolve (one way, from [`Regime::Water`]).
    WaterQuasiSteady,
    /// The air phase: choked flow (mend 5), or the paper's form.
    Air,
    /// The air phase below the critical pressure ratio: subsonic flow (mend 5).
    AirSubsonic,
    /// Spent.
    Coast,
}

/// The refined model: its equations, regimes and every choice the specification leaves
/// open are in `docs/models/refined.md`.
///
/// The water phase flows unsteadily from u = 0 (the start-up transient) and switches, one
/// way, to its quasi-steady form where the outflow's relaxation time `τ = B/((1 − r²) u)`
/// at the quasi-steady velocity falls below [`quasi_steady_time`](Self::quasi_steady_time)
/// and u has settled within 0.1 % of it (unless τ is already below
/// [`shortest_resolved_time`](Self::shortest_resolved_time): the stage then starts
/// quasi-steady). The air phase is choked down to the critical pressure ratio, then
/// subsonic. Each switch is a located end of a regime, so that no adaptive step straddles
/// the kink between two forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Refined {
    /// Which mends are on.
    pub mends: Mends,
    /// Polytropic exponent n of the water phase (k when mend 4 is off).
    pub polytropic_exponent: f64,
    /// Below this relaxation time of the outflow, s, u is quasi-steady (once the
    /// start-up transient is over).
    pub quasi_steady_time: f64,
    /// Relaxation times below this, s, are not resolved even in the start-up transient:
    /// the outflow starts quasi-steady at once.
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
pub(crate) struct StageGas {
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

impl Refined {
    /// The model with the mends `mends` in `env`: polytropic exponent
    /// `polytropic_exponent` in the water phase (`None`: k; k whenever mend 4 is off),
    /// quasi-steady outflow below the relaxation time `quasi_steady_time` s once the
    /// start-up transient is over, and no transient resolved below
    /// `shortest_resolved_time` s.
    pub(crate) fn new(
        mends: Mends,
        polytropic_exponent: Option<f64>,
        env: &Environment,
        quasi_steady_time: f64,
        shortest_resolved_time: f64,
    ) -> Self {
        let k = env.heat_capacity_ratio;
        let polytropic_exponent = if mends.polytropic_gas {
            polytropic_exponent.unwrap_or(k)
        } else {
            k
        };
        Self {
            mends,
            polytropic_exponent,
            quasi_steady_time,
            shortest_resolved_time,
            choked: compressible::ChokedConstants::new(Self::gas(env)),
        }
    }

    #[inline]
    fn gas(env: &Environment) -> IdealGas {
        IdealGas {
            heat_capacity_ratio: env.heat_capacity_ratio,
            gas_constant: env.gas_constant,
        }
    }

    #[inline]
    fn discharge_coefficient(&self, stage: &Stage) -> f64 {
        if self.mends.discharge_coefficient {
            stage.discharge_coefficient()
        } else {
            1.0
        }
    }

    /// The water jet's effective area `C_d A_e` and area ratio `C_d A_e / A_i`.
    #[inline]
    fn water_outlet(&self, stage: &Stage) -> (f64, f64) {
        let area = self.discharge_coefficient(stage) * stage.nozzle_area();
        (area, area / stage.inner_area())
    }

    /// The exponent of the gas law after the water: k (isentropic, mend 5) or n (the
    /// paper's air phase continues the water phase's law).
    #[inline]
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
    #[inline]
    fn charge_mass(stage: &Stage, env: &Environment) -> f64 {
        stage.pressure() * stage.air_volume() / (env.gas_constant * env.temperature)
    }

    #[inline]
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
    #[inline]
    fn pressure_after_water(&self, stage: &Stage, env: &Environment, gas_mass: f64) -> f64 {
        let c = self.charge(stage, env);
        // Clamped at 0: a gas mass cannot be negative, and a negative base has no real power.
        c.burnout_pressure * (gas_mass.max(0.0) / c.mass).powf(self.air_exponent(env))
    }

    /// The gas pressure by the gas law with `water` kg of water left, Pa: what slot 1
    /// starts from and follows.
    #[cfg(test)]
    #[inline]
    fn gas_law_pressure(&self, stage: &Stage, env: &Environment, water: f64) -> f64 {
        stage.pressure()
            * (stage.air_volume() / Self::gas_volume(stage, env, water))
                .powf(self.polytropic_exponent)
    }

    /// `Ψ = Ψ_b − m_w/ρ`, m³. Ψ >= Ψ_0 > 0 along any solution (water only leaves); the
    /// floor keeps `dP/dt` finite for any state an integrator may try.
    #[inline]
    fn gas_volume(stage: &Stage, env: &Environment, water: f64) -> f64 {
        (stage.bottle_volume() - water / env.water_density).max(1e-9 * stage.bottle_volume())
    }
}

impl Refined {
    /// The right-hand side, for both [`Model::evaluate`] and [`Model::rate`]: inlined into
    /// each, so that the rate's copy keeps only what `dy` needs.
    #[inline(always)]
    fn right_hand_side(
        &self,
        seg: &Segment<'_, StageGas>,
        phase: Regime,
        y: &StateVec,
        held: bool,
    ) -> Evaluation {
        let (stage, env) = (seg.stage, seg.env);
        let tank = tank_of(y);
        let v = y[VELOCITY];
        let drag = seg.prepared.drag * v * v.abs();
        let mass = self.mass(seg, phase, &tank);
        // Off the chain through the stages: ready before the forces are.
        let per_mass = 1.0 / mass;
        let mut dy = [0.0; crate::ode::DIM];
        dy[HEIGHT] = v;
        let (thrust, jet_velocity, mass_flow) = match phase {
            Regime::Water | Regime::WaterQuasiSteady => {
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
                    held,
                };
                let flow = if !self.mends.unsteady_outflow {
                    self.paper_water(env, &col, &body)
                } else if phase == Regime::Water {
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
            Regime::Air | Regime::AirSubsonic => {
                let (thrust, ve, mass_flow, sigma_dot) = if self.mends.compressible_air_phase {
                    self.compressible_air(phase, stage, env, seg.prepared, tank[OUTLET])
                } else {
                    self.paper_air(stage, env, seg.prepared, tank[OUTLET])
                };
                dy[TANK + GAS_MASS] = -mass_flow;
                dy[TANK + OUTLET] = sigma_dot;
                // The continuation past σ = 0 (trial stages only) reports no flow.
                (thrust, ve.max(0.0), mass_flow.max(0.0))
            }
            Regime::Coast | Regime::Waiting => (0.0, 0.0, 0.0),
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
    #[inline]
    fn mass(&self, seg: &Segment<'_, StageGas>, phase: Regime, tank: &Tank) -> f64 {
        let gas = self.counted_gas(phase, tank, || seg.prepared.charge.mass);
        seg.stage.dry_mass() + tank[WATER_MASS] + gas + seg.payload_mass
    }

    /// The gas counted in the mass of a stage in `phase` with `tank` (0 with mend 6 off):
    /// slot 1 while it is the gas mass, the charge's (`charge_mass`) while the stage holds
    /// its water and slot 1 is the pressure.
    #[inline]
    fn counted_gas(&self, phase: Regime, tank: &Tank, charge_mass: impl FnOnce() -> f64) -> f64 {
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
#[inline]
fn holds_water(phase: Regime, tank: &Tank) -> bool {
    match phase {
        Regime::Water | Regime::WaterQuasiSteady => true,
        Regime::Air | Regime::AirSubsonic => false,
        Regime::Coast | Regime::Waiting => tank[WATER_MASS] > 0.0,
    }
}

/// Resting on the pad: the driver holds S = 0 and V = 0 exactly there (it zeroes their
/// rates), so V is exactly 0; a vehicle coming down to land (V < 0) is not on the pad.
#[inline]
fn on_pad(y: &StateVec) -> bool {
    y[HEIGHT] <= 0.0 && y[VELOCITY] == 0.0
}
