//! Aerodynamic drag.

/// Drag force `½ ρ_air V|V| A C_D`, N, positive when it acts downward.
///
/// `V|V|` rather than the paper's `V²` is our choice, so that drag opposes the motion on
/// the way down too (the paper only writes the upward leg).
pub fn drag_force(air_density: f64, velocity: f64, area: f64, drag_coefficient: f64) -> f64 {
    0.5 * air_density * velocity * velocity.abs() * area * drag_coefficient
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_opposes_motion() {
        let up = drag_force(1.2, 10.0, 0.01, 0.5);
        assert!((up - 0.3).abs() < 1e-12);
        assert_eq!(drag_force(1.2, -10.0, 0.01, 0.5), -up);
        assert_eq!(drag_force(1.2, 0.0, 0.01, 0.5), 0.0);
    }
}
