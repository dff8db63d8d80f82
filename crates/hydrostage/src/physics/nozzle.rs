//! Outflow through the nozzle: the paper's Eq. (11).

/// Outlet velocity relative to the rocket, Eq. (11), m/s:
///
/// `v_e = sqrt( (2 (P_i − P_e) + 2 ρ g h) / (ρ (1 − r²)) )`, with `r = A_e / A_i`.
///
/// `density` is the density of what flows out (water; in the paper's air phase the
/// ambient air density), `head` the height h of the water column (0 for air). Where the
/// driving term is not positive nothing flows and the result is 0 (our choice: the paper
/// never reaches that case, but a weakly pumped stage can).
pub fn outlet_velocity(
    pressure: f64,
    ambient_pressure: f64,
    density: f64,
    gravity: f64,
    head: f64,
    area_ratio: f64,
) -> f64 {
    let drive = driving_term(pressure, ambient_pressure, density, gravity, head);
    if drive <= 0.0 {
        0.0
    } else {
        (drive / (density * (1.0 - area_ratio * area_ratio))).sqrt()
    }
}

/// The numerator of Eq. (11), `2 (P_i − P_e) + 2 ρ g h`, Pa. Outflow stops where it
/// reaches zero.
pub fn driving_term(
    pressure: f64,
    ambient_pressure: f64,
    density: f64,
    gravity: f64,
    head: f64,
) -> f64 {
    2.0 * (pressure - ambient_pressure) + 2.0 * density * gravity * head
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq11_by_hand() {
        // Table 1 stage 1 at launch: P = 810 400, h = 0.000 6 · 997 / (997 · 0.005 67) m.
        let h = 0.0006 / 0.00567;
        let r: f64 = 0.00028 / 0.00567;
        let v = outlet_velocity(810_400.0, 101_325.0, 997.0, 9.81, h, r);
        let by_hand = ((2.0 * 709_075.0 + 2.0 * 997.0 * 9.81 * h) / (997.0 * (1.0 - r * r))).sqrt();
        assert!((v - by_hand).abs() < 1e-12);
        assert!((v - 37.7886).abs() < 1e-4, "{v}");
    }

    #[test]
    fn no_flow_without_drive() {
        assert_eq!(
            outlet_velocity(101_325.0, 101_325.0, 1.2, 9.81, 0.0, 0.05),
            0.0
        );
        assert_eq!(
            outlet_velocity(90_000.0, 101_325.0, 997.0, 9.81, 0.1, 0.05),
            0.0
        );
    }
}
