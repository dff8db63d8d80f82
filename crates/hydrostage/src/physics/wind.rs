//! The wind: its speed with height (the profiles a weather report's one figure is spread
//! over) and its velocity from the direction it blows from.
//!
//! Pure formulas for the three-dimensional flight (issue 16); what a rocket file may set,
//! and its ranges, belong to the vehicle layer.

/// How the wind's speed grows with height above the ground.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "profile", rename_all = "lowercase")]
pub enum WindProfile {
    /// The same speed at every height.
    Uniform,
    /// `u(z) = u_ref (z / z_ref)^α`: the engineering power law (α ≈ 1/7 over open, level
    /// ground); 0 at the ground.
    Power {
        /// The exponent α, > 0.
        exponent: f64,
    },
    /// `u(z) = u_ref ln(z / z0) / ln(z_ref / z0)` above the roughness length `z0`, 0 at
    /// and below it: the neutral atmospheric surface layer (z0 ≈ 0.03 m over short grass).
    Log {
        /// The roughness length z0, m, > 0 and below the reference height.
        roughness_length_m: f64,
    },
}

impl WindProfile {
    /// The profile's name, as rocket files and the JSON output write it (`profile =
    /// "power"`, serde's tag).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::Power { .. } => "power",
            Self::Log { .. } => "log",
        }
    }

    /// The wind's speed at `height_m` above the ground, m/s, for `reference_speed_m_s` at
    /// `reference_height_m` (both > 0). Below the ground (a negative height) it is the
    /// ground's: 0 for the power and log laws.
    pub fn speed_at(self, reference_speed_m_s: f64, reference_height_m: f64, height_m: f64) -> f64 {
        match self {
            Self::Uniform => reference_speed_m_s,
            Self::Power { exponent } => {
                if height_m <= 0.0 {
                    0.0
                } else {
                    reference_speed_m_s * (height_m / reference_height_m).powf(exponent)
                }
            }
            Self::Log { roughness_length_m } => {
                if height_m <= roughness_length_m {
                    0.0
                } else {
                    reference_speed_m_s * (height_m / roughness_length_m).ln()
                        / (reference_height_m / roughness_length_m).ln()
                }
            }
        }
    }
}

/// The air's horizontal velocity `[east, north]`, m/s, of a wind of `speed_m_s` blowing
/// from `from_deg` degrees clockwise from north, as weather reports give it: a wind from
/// the north (0°) moves the air south.
pub fn velocity_from(from_deg: f64, speed_m_s: f64) -> [f64; 2] {
    velocity_from_rad(from_deg.to_radians(), speed_m_s)
}

/// The bearing of the horizontal vector `east`, `north` (a point from the pad, a mean
/// landing point), degrees clockwise from north in [0, 360); 0 for the zero vector (NaN for
/// a NaN one): the inverse of [`velocity_from`]'s direction.
pub fn bearing_deg(east: f64, north: f64) -> f64 {
    if east == 0.0 && north == 0.0 {
        return 0.0;
    }
    // rem_euclid of a tiny negative angle rounds to 360 itself: that is 0.
    let b = east.atan2(north).to_degrees().rem_euclid(360.0);
    if b >= 360.0 {
        0.0
    } else {
        b
    }
}

/// [`velocity_from`] with the direction in radians.
pub fn velocity_from_rad(from_rad: f64, speed_m_s: f64) -> [f64; 2] {
    let (s, c) = from_rad.sin_cos();
    [-speed_m_s * s, -speed_m_s * c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_meet_the_reference_and_grow_as_their_laws() {
        // At the reference height every profile gives the reference speed (to rounding);
        // the power law with α = 1/2 doubles at four times the height; the log law with
        // z0 = 0.1 m and z_ref = 10 m gives ln(100)/ln(100) = 1 at 10 m and
        // ln(1000)/ln(100) = 1.5 at 100 m; both are 0 at the ground.
        for p in [
            WindProfile::Uniform,
            WindProfile::Power { exponent: 0.5 },
            WindProfile::Log {
                roughness_length_m: 0.1,
            },
        ] {
            assert!((p.speed_at(5.0, 10.0, 10.0) - 5.0).abs() < 1e-12, "{p:?}");
        }
        assert_eq!(WindProfile::Uniform.speed_at(5.0, 10.0, 0.0), 5.0);
        let power = WindProfile::Power { exponent: 0.5 };
        assert!((power.speed_at(5.0, 10.0, 40.0) - 10.0).abs() < 1e-12);
        assert_eq!(power.speed_at(5.0, 10.0, 0.0), 0.0);
        assert_eq!(power.speed_at(5.0, 10.0, -1.0), 0.0);
        let log = WindProfile::Log {
            roughness_length_m: 0.1,
        };
        assert!((log.speed_at(5.0, 10.0, 100.0) - 7.5).abs() < 1e-12);
        assert_eq!(log.speed_at(5.0, 10.0, 0.1), 0.0);
        assert_eq!(log.speed_at(5.0, 10.0, 0.05), 0.0);
    }

    #[test]
    fn each_profile_has_its_own_name() {
        let names = [
            WindProfile::Uniform,
            WindProfile::Power { exponent: 0.2 },
            WindProfile::Log {
                roughness_length_m: 0.03,
            },
        ]
        .map(WindProfile::as_str);
        assert_eq!(names, ["uniform", "power", "log"]);
    }

    #[test]
    fn a_wind_blows_away_from_where_it_comes_from() {
        // From the north the air moves south; from the west (270°) it moves east; the
        // speed is the vector's length whatever the direction (to rounding).
        let close =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        assert!(close(velocity_from(0.0, 4.0), [0.0, -4.0]));
        assert!(close(velocity_from(270.0, 4.0), [4.0, 0.0]));
        assert!(close(velocity_from(90.0, 4.0), [-4.0, 0.0]));
        for d in [0.0, 33.0, 145.0, 300.0] {
            let [e, n] = velocity_from(d, 3.0);
            assert!(((e * e + n * n).sqrt() - 3.0).abs() < 1e-12);
        }
    }
}
