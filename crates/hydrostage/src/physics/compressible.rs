//! Compressible outflow of an ideal gas from a tank through a nozzle: choked and subsonic
//! flow, the critical pressure ratio, and the closed-form blow-down of a closed bottle.
//!
//! The tank is at rest at stagnation pressure `P_t` and temperature `T_t`; the gas leaves
//! through an outlet of area `A_e` with discharge coefficient `C_d` into ambient pressure
//! `P_a`. Sources: Wheeler, "Modeling the thrust phase" (BYU, 2002), for the choked
//! blow-down; any gas-dynamics text for the isentropic nozzle relations.

/// An ideal gas: what the nozzle relations need of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    /// Ratio of specific heats k, dimensionless (> 1).
    pub heat_capacity_ratio: f64,
    /// Specific gas constant R, J/(kg K).
    pub gas_constant: f64,
}

/// The flow out of the nozzle at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasOutflow {
    /// Mass flow out of the nozzle, kg/s (0 when `P_t <= P_a`).
    pub mass_flow: f64,
    /// Exit velocity relative to the nozzle, m/s: `u*` when choked, `u_e` when subsonic.
    pub exit_velocity: f64,
    /// Static pressure in the exit plane, Pa: `P*` when choked, `P_a` when subsonic.
    pub exit_pressure: f64,
    /// Whether the nozzle is choked (sonic in the exit plane).
    pub choked: bool,
}

impl GasOutflow {
    /// No flow: the tank is at or below ambient pressure.
    pub const NONE: Self = Self {
        mass_flow: 0.0,
        exit_velocity: 0.0,
        exit_pressure: 0.0,
        choked: false,
    };

    /// Thrust `ṁ u + (P_exit − P_a) A_e`, N, on an outlet of (geometric) area `area` m² in
    /// ambient pressure `ambient_pressure` Pa. Without flow there is no thrust.
    pub fn thrust(&self, area: f64, ambient_pressure: f64) -> f64 {
        if self.mass_flow <= 0.0 {
            return 0.0;
        }
        self.mass_flow * self.exit_velocity + (self.exit_pressure - ambient_pressure) * area
    }
}

/// The critical pressure ratio `P_t / P_a = ((k+1)/2)^(k/(k−1))` at and above which the
/// nozzle is choked (1.8929 for k = 1.4). Dimensionless.
pub fn critical_pressure_ratio(k: f64) -> f64 {
    ((k + 1.0) / 2.0).powf(k / (k - 1.0))
}

/// The choked-flow factor `(2/(k+1))^((k+1)/(2(k−1)))` of the sonic mass flux
/// `P_t sqrt(k/(R T_t)) · factor` (0.5787 for k = 1.4). Dimensionless.
pub fn choked_flow_factor(k: f64) -> f64 {
    (2.0 / (k + 1.0)).powf((k + 1.0) / (2.0 * (k - 1.0)))
}

/// The powers of k that choked flow needs, worked out once for a gas: a right-hand side
/// evaluated hundreds of times per flight should not call `powf` for constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChokedConstants {
    /// The gas.
    pub gas: IdealGas,
    /// [`critical_pressure_ratio`].
    pub critical_pressure_ratio: f64,
    /// [`choked_flow_factor`].
    pub flow_factor: f64,
    /// `P*/P_t = (2/(k+1))^(k/(k−1))`.
    pub exit_pressure_ratio: f64,
}

impl ChokedConstants {
    /// The constants of `gas`.
    pub fn new(gas: IdealGas) -> Self {
        let k = gas.heat_capacity_ratio;
        Self {
            gas,
            critical_pressure_ratio: critical_pressure_ratio(k),
            flow_factor: choked_flow_factor(k),
            exit_pressure_ratio: (2.0 / (k + 1.0)).powf(k / (k - 1.0)),
        }
    }

    /// [`choked_outflow`] of this gas, with the constants at hand.
    pub fn outflow(
        &self,
        tank_pressure: f64,
        tank_temperature: f64,
        area: f64,
        discharge_coefficient: f64,
    ) -> GasOutflow {
        if !(tank_pressure > 0.0 && tank_temperature > 0.0) {
            return GasOutflow::NONE;
        }
        let (k, r) = (self.gas.heat_capacity_ratio, self.gas.gas_constant);
        let mass_flow = discharge_coefficient
            * area
            * tank_pressure
            * (k / (r * tank_temperature)).sqrt()
            * self.flow_factor;
        let exit_temperature = tank_temperature * 2.0 / (k + 1.0);
        GasOutflow {
            mass_flow,
            exit_velocity: (k * r * exit_temperature).sqrt(),
            exit_pressure: tank_pressure * self.exit_pressure_ratio,
            choked: true,
        }
    }
}

/// Choked (sonic) outflow, whatever the ambient pressure:
///
/// - `ṁ = C_d A_e P_t sqrt(k/(R T_t)) (2/(k+1))^((k+1)/(2(k−1)))`
/// - `P* = P_t (2/(k+1))^(k/(k−1))`, `T* = T_t 2/(k+1)`, `u* = sqrt(k R T*)`.
///
/// `tank_pressure` Pa, `tank_temperature` K, `area` m², `discharge_coefficient` in (0, 1].
/// A non-positive pressure or temperature gives no flow.
pub fn choked_outflow(
    gas: IdealGas,
    tank_pressure: f64,
    tank_temperature: f64,
    area: f64,
    discharge_coefficient: f64,
) -> GasOutflow {
    ChokedConstants::new(gas).outflow(tank_pressure, tank_temperature, area, discharge_coefficient)
}

/// Subsonic outflow, exit pressure `P_a`:
///
/// - `u_e = sqrt( 2k/(k−1) · R T_t · (1 − (P_a/P_t)^((k−1)/k)) )`
/// - `ρ_e = ρ_t (P_a/P_t)^(1/k)`, with the tank density `ρ_t = P_t / (R T_t)`
/// - `ṁ = C_d ρ_e u_e A_e`.
///
/// Units as [`choked_outflow`]. No flow where `P_t <= P_a`.
pub fn subsonic_outflow(
    gas: IdealGas,
    tank_pressure: f64,
    tank_temperature: f64,
    ambient_pressure: f64,
    area: f64,
    discharge_coefficient: f64,
) -> GasOutflow {
    if !(tank_pressure > ambient_pressure && tank_temperature > 0.0) {
        return GasOutflow::NONE;
    }
    let root = (tank_pressure - ambient_pressure).sqrt();
    let (mass_flow, exit_velocity) = subsonic_outflow_per_root(
        gas,
        tank_pressure,
        tank_temperature,
        ambient_pressure,
        area,
        discharge_coefficient,
    );
    GasOutflow {
        mass_flow: mass_flow * root,
        exit_velocity: exit_velocity * root,
        exit_pressure: ambient_pressure,
        choked: false,
    }
}

/// The subsonic mass flow and exit velocity of [`subsonic_outflow`], each divided by
/// `σ = √(P_t − P_a)`: `(ṁ/σ, u_e/σ)` in kg/(s √Pa) and m/(s √Pa).
///
/// Both go as σ near ambient pressure, so these ratios are finite and smooth there, down to
/// and including `P_t = P_a` (where they take their limits: `1 − (P_a/P_t)^((k−1)/k)` over
/// `P_t − P_a` tends to `(k−1)/(k P_a)`). That lets an integrator carry σ instead of the
/// pressure, in which the end of the outflow is a smooth zero crossing. `(0, 0)` for
/// `P_t < P_a` or a non-positive temperature.
pub fn subsonic_outflow_per_root(
    gas: IdealGas,
    tank_pressure: f64,
    tank_temperature: f64,
    ambient_pressure: f64,
    area: f64,
    discharge_coefficient: f64,
) -> (f64, f64) {
    // subsonic_outflow_per_root_at refuses the states with no flow, whatever the ratio is.
    let density_ratio = (ambient_pressure / tank_pressure).powf(1.0 / gas.heat_capacity_ratio);
    subsonic_outflow_per_root_at(
        gas,
        (tank_pressure, tank_temperature),
        ambient_pressure,
        density_ratio,
        area,
        discharge_coefficient,
    )
}

/// [`subsonic_outflow_per_root`] with the exit-to-tank density ratio `(P_a/P_t)^(1/k)`
/// already known (a caller on an isentrope has it from the gas mass), `(tank_pressure,
/// tank_temperature)` as there.
pub fn subsonic_outflow_per_root_at(
    gas: IdealGas,
    (tank_pressure, tank_temperature): (f64, f64),
    ambient_pressure: f64,
    density_ratio: f64,
    area: f64,
    discharge_coefficient: f64,
) -> (f64, f64) {
    if !(tank_pressure >= ambient_pressure && tank_temperature > 0.0 && ambient_pressure > 0.0) {
        return (0.0, 0.0);
    }
    let (k, r) = (gas.heat_capacity_ratio, gas.gas_constant);
    let beta = (k - 1.0) / k;
    let excess = tank_pressure - ambient_pressure;
    // s = (P_t − P_a)/P_t in [0, 1); 1 − (1 − s)^β without cancellation.
    let s = excess / tank_pressure;
    let per_excess = if s > 0.0 {
        -(beta * (-s).ln_1p()).exp_m1() / excess
    } else {
        beta / tank_pressure
    };
    let velocity = (2.0 * k / (k - 1.0) * r * tank_temperature * per_excess).sqrt();
    let tank_density = tank_pressure / (r * tank_temperature);
    let exit_density = tank_density * density_ratio;
    (
        discharge_coefficient * exit_density * velocity * area,
        velocity,
    )
}

/// The outflow of a tank at `(tank_pressure, tank_temperature)` into `ambient_pressure`:
/// choked where `P_t / P_a >= ((k+1)/2)^(k/(k−1))`, subsonic below, none at or below
/// ambient pressure. The two forms meet continuously at the critical ratio (there `P* = P_a`
/// and `u_e = u*`). Units as [`choked_outflow`].
pub fn gas_outflow(
    gas: IdealGas,
    tank_pressure: f64,
    tank_temperature: f64,
    ambient_pressure: f64,
    area: f64,
    discharge_coefficient: f64,
) -> GasOutflow {
    if tank_pressure.is_nan() || tank_pressure <= ambient_pressure {
        GasOutflow::NONE
    } else if tank_pressure >= critical_pressure_ratio(gas.heat_capacity_ratio) * ambient_pressure {
        choked_outflow(
            gas,
            tank_pressure,
            tank_temperature,
            area,
            discharge_coefficient,
        )
    } else {
        subsonic_outflow(
            gas,
            tank_pressure,
            tank_temperature,
            ambient_pressure,
            area,
            discharge_coefficient,
        )
    }
}

/// The time constant τ of the choked isentropic blow-down of a closed bottle of volume
/// `volume` m³ through an ideal outlet (C_d = 1) of area `area` m², starting at temperature
/// `start_temperature` K, s:
///
/// `τ = (Ψ_b / (A_e c_b)) · (2/(k−1)) · ((k+1)/2)^((k+1)/(2(k−1)))`, `c_b = sqrt(k R T_b)`.
pub fn blowdown_time_constant(
    gas: IdealGas,
    volume: f64,
    area: f64,
    start_temperature: f64,
) -> f64 {
    let k = gas.heat_capacity_ratio;
    let c_b = (k * gas.gas_constant * start_temperature).sqrt();
    volume / (area * c_b) * (2.0 / (k - 1.0)) / choked_flow_factor(k)
}

/// Tank pressure of the choked isentropic blow-down at time `t` s from the start pressure
/// `start_pressure` Pa: `P_t(t) = P_b (1 + t/τ)^(−2k/(k−1))`, with τ from
/// [`blowdown_time_constant`]. Valid while the nozzle stays choked. Pa.
pub fn choked_blowdown_pressure(start_pressure: f64, tau: f64, k: f64, t: f64) -> f64 {
    start_pressure * (1.0 + t / tau).powf(-2.0 * k / (k - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    const AIR: IdealGas = IdealGas {
        heat_capacity_ratio: 1.4,
        gas_constant: 287.05,
    };

    #[test]
    fn critical_ratio_and_factor_for_air() {
        // The spec's figures: 1.8929 and, for the thrust, (k+1) (2/(k+1))^(k/(k−1)) ≈ 1.268.
        assert!((critical_pressure_ratio(1.4) - 1.892_929).abs() < 1e-6);
        assert!((choked_flow_factor(1.4) - 0.578_704).abs() < 1e-6);
        let p_star = 2.4 * (2.0 / 2.4_f64).powf(3.5);
        assert!((p_star - 1.267_9).abs() < 1e-4, "{p_star}");
    }

    #[test]
    fn choked_thrust_is_ae_k_plus_one_p_star_minus_pa() {
        // With C_d = 1, ṁ u* = k P* A_e, so F = A_e ((k+1) P* − P_a).
        let (p, t, pa, ae) = (5.5e5, 260.0, 101_325.0, 2.8e-4);
        let f = gas_outflow(AIR, p, t, pa, ae, 1.0);
        assert!(f.choked);
        let by_hand = ae * (2.4 * f.exit_pressure - pa);
        assert!((f.thrust(ae, pa) - by_hand).abs() < 1e-9 * by_hand);
        assert!((f.exit_pressure / p - (2.0 / 2.4_f64).powf(3.5)).abs() < 1e-15);
        // Mass flow by hand: 2.8e-4 · 5.5e5 · sqrt(1.4/(287.05 · 260)) · 0.578704.
        let m = 2.8e-4 * 5.5e5 * (1.4 / (287.05 * 260.0_f64)).sqrt() * 0.578_704;
        assert!((f.mass_flow - m).abs() < 1e-6 * m, "{} vs {m}", f.mass_flow);
        // The discharge coefficient scales the mass flow, not the exit state.
        let g = gas_outflow(AIR, p, t, pa, ae, 0.8);
        assert!((g.mass_flow - 0.8 * f.mass_flow).abs() < 1e-15);
        assert_eq!(g.exit_velocity, f.exit_velocity);
    }

    #[test]
    fn choked_and_subsonic_meet_at_the_critical_ratio() {
        let pa = 101_325.0;
        let p = critical_pressure_ratio(1.4) * pa;
        let c = choked_outflow(AIR, p, 280.0, 1e-4, 1.0);
        let s = subsonic_outflow(AIR, p, 280.0, pa, 1e-4, 1.0);
        assert!((c.mass_flow - s.mass_flow).abs() < 1e-12 * c.mass_flow);
        assert!((c.exit_velocity - s.exit_velocity).abs() < 1e-9 * c.exit_velocity);
        assert!((c.exit_pressure - pa).abs() < 1e-6);
        assert!((c.thrust(1e-4, pa) - s.thrust(1e-4, pa)).abs() < 1e-9);
    }

    #[test]
    fn per_root_form_is_smooth_down_to_ambient() {
        let pa = 101_325.0;
        // Against the direct formula well above ambient.
        let p = 1.5 * pa;
        let direct = subsonic_outflow(AIR, p, 280.0, pa, 1e-4, 0.9);
        let (m, u) = subsonic_outflow_per_root(AIR, p, 280.0, pa, 1e-4, 0.9);
        let root = (p - pa).sqrt();
        assert!((m * root - direct.mass_flow).abs() < 1e-14 * direct.mass_flow);
        let by_hand = (7.0 * 287.05 * 280.0 * (1.0 - (1.0 / 1.5_f64).powf(0.4 / 1.4))).sqrt();
        assert!(
            (u * root - by_hand).abs() < 1e-9 * by_hand,
            "{} vs {by_hand}",
            u * root
        );
        // At ambient: the limit, (u_e/σ)² = 2k/(k−1) R T (k−1)/(k P_a) = 2 R T / P_a.
        let (m0, u0) = subsonic_outflow_per_root(AIR, pa, 280.0, pa, 1e-4, 0.9);
        assert!((u0 * u0 - 2.0 * 287.05 * 280.0 / pa).abs() < 1e-12 * u0 * u0);
        assert!(m0 > 0.0 && m0.is_finite());
        // And continuous into it.
        let (m1, u1) = subsonic_outflow_per_root(AIR, pa * (1.0 + 1e-9), 280.0, pa, 1e-4, 0.9);
        assert!((u1 - u0).abs() < 1e-8 * u0 && (m1 - m0).abs() < 1e-8 * m0);
    }

    #[test]
    fn no_flow_at_or_below_ambient() {
        assert_eq!(
            gas_outflow(AIR, 101_325.0, 290.0, 101_325.0, 1e-4, 1.0),
            GasOutflow::NONE
        );
        assert_eq!(
            gas_outflow(AIR, 9e4, 290.0, 101_325.0, 1e-4, 1.0),
            GasOutflow::NONE
        );
        assert_eq!(GasOutflow::NONE.thrust(1e-4, 101_325.0), 0.0);
        // Just above ambient the flow is slow and finite.
        let f = gas_outflow(AIR, 101_325.0 * (1.0 + 1e-12), 290.0, 101_325.0, 1e-4, 1.0);
        assert!(f.mass_flow.is_finite() && f.mass_flow >= 0.0 && f.exit_velocity < 1.0);
    }

    #[test]
    fn blowdown_closed_form_solves_the_choked_mass_balance() {
        // dm/dt = −ṁ with P = P_b (m/m_b)^k, T = T_b (m/m_b)^(k−1): check the closed form's
        // derivative against the flow at a few instants (central difference, step 1e-6 τ).
        let (pb, tb, vol, ae) = (8e5, 298.15, 0.0025, 2.8e-4);
        let k = 1.4;
        let tau = blowdown_time_constant(AIR, vol, ae, tb);
        let mb = pb * vol / (287.05 * tb);
        for frac in [0.0, 0.1, 0.3] {
            let t = frac * tau;
            let mass = |t: f64| mb * (choked_blowdown_pressure(pb, tau, k, t) / pb).powf(1.0 / k);
            let h = 1e-6 * tau;
            let dmdt = (mass(t + h) - mass(t - h)) / (2.0 * h);
            let x = mass(t) / mb;
            let f = choked_outflow(AIR, pb * x.powf(k), tb * x.powf(k - 1.0), ae, 1.0);
            assert!(
                (dmdt + f.mass_flow).abs() < 1e-7 * f.mass_flow,
                "t = {t}: {dmdt} vs {}",
                -f.mass_flow
            );
        }
    }
}
