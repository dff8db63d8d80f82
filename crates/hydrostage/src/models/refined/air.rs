//! The refined model's air phase: the gas in the bottle at water burnout leaves as
//! compressible nozzle flow, choked above the critical pressure ratio and subsonic below,
//! and expands isentropically from the burnout state (mend 5); with mend 5 off, the
//! paper's air phase (`docs/models/refined.md`).

use super::{GasCharge, Refined, Regime, StageGas};
use crate::physics::compressible;
use crate::vehicle::{Environment, Stage};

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
pub(super) struct AirConstants {
    /// `(k − 1)/(2k)`: q's exponent.
    pub(super) exponent: f64,
    /// `K`, kg/(s Pa).
    pub(super) flow: f64,
    /// `c_u`, m/s.
    pub(super) exit_velocity: f64,
    /// `K c_u + e A_e`, m²: the choked thrust per Pa of tank pressure, before `− P_a A_e`.
    pub(super) thrust_per_pressure: f64,
    /// `S = k P_b/(2 m_b)`, Pa/kg.
    pub(super) sigma_rate: f64,
    /// `1/P_b`, 1/Pa: the pressure ratio by a multiplication, on the chain to q's power.
    pub(super) per_burnout_pressure: f64,
}

impl Refined {
    /// Air phase, mend 5: `(thrust, exit velocity, mass flow, dσ/dt)` at `σ`, choked in
    /// [`Regime::Air`] and subsonic in [`Regime::AirSubsonic`].
    ///
    /// Each form is used on its own side of the critical pressure ratio and continued
    /// smoothly past it (the choked formulas below the ratio, the subsonic ones through
    /// σ = 0 with σ's sign): the two meet with a kink in the derivatives, so the switch is a
    /// located phase change ([`End::Regime(Regime::AirSubsonic)`]) and the end of the outflow a located
    /// zero of σ, and no step of an adaptive integrator straddles either. (Switching on the
    /// pressure inside one phase made every step across it fail its error test up to seven
    /// times.) Only trial stages see the continuations; flows are reported clamped at 0.
    #[inline]
    pub(super) fn compressible_air(
        &self,
        phase: Regime,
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
        let ratio = p * air.per_burnout_pressure;
        let q = ratio.powf(air.exponent);
        // The jet's effective area C_d A_e, where its pressure acts (see air_constants).
        let area = self.discharge_coefficient(stage) * stage.nozzle_area();
        // The choked form's continuation reaches halfway from the critical pressure to
        // ambient; below that (trial states far past a switch that is located anyway) the
        // subsonic form takes over, which stays finite down to σ = 0 where ṁ/σ would not.
        let continued = (self.choked.critical_pressure_ratio - 1.0) * 0.5 * pa;
        let choked = phase == Regime::Air && sigma * sigma >= continued;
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
                stage.nozzle_area(),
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
    #[inline]
    pub(super) fn air_constants(
        &self,
        stage: &Stage,
        env: &Environment,
        charge: &GasCharge,
    ) -> AirConstants {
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
            // The exit pressure acts on the jet's effective area C_d A_e, as the water's
            // momentum does (a vena contracta): on the geometric A_e it would give a stage
            // with a small C_d more impulse from less gas, past what the gas can do.
            thrust_per_pressure: flow * exit_velocity
                + self.choked.exit_pressure_ratio * self.discharge_coefficient(stage) * area,
            sigma_rate: k * charge.burnout_pressure / (2.0 * charge.mass),
            per_burnout_pressure: 1.0 / charge.burnout_pressure,
        }
    }

    /// Air phase, mend 5 off (the paper's): `(thrust, v_e, mass flow, dσ/dt)` at `σ`.
    #[inline]
    pub(super) fn paper_air(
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
}
