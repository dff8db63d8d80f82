//! The air in a bottle: the isentropic law of the paper's Eq. (13).

/// Pressure after an isentropic change from `(p0, v0)` to volume `v`, Eq. (13):
/// `P V^k = P0 V0^k`. Pa.
///
/// Applying Eq. (13) step by step, as the paper does, telescopes to exactly this, so the
/// pressure is a function of the air volume alone.
pub fn isentropic_pressure(p0: f64, v0: f64, v: f64, k: f64) -> f64 {
    p0 * (v0 / v).powf(k)
}

/// The volume at which the gas of `(p0, v0)` reaches pressure `p`, the inverse of
/// [`isentropic_pressure`]. m³.
pub fn isentropic_volume(p0: f64, v0: f64, p: f64, k: f64) -> f64 {
    v0 * (p0 / p).powf(1.0 / k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq13_by_hand() {
        // Table 1, stage 1 at water burnout: 810 400 Pa · (1.9 L / 2.5 L)^1.4.
        let p = isentropic_pressure(810_400.0, 0.0019, 0.0025, 1.4);
        let by_hand = 810_400.0 * (0.76_f64.ln() * 1.4).exp();
        assert!((p - by_hand).abs() < 1e-6);
        assert!((p - 551_872.13).abs() < 0.01, "{p}");
        let v = isentropic_volume(810_400.0, 0.0019, p, 1.4);
        assert!((v - 0.0025).abs() < 1e-15);
    }
}
