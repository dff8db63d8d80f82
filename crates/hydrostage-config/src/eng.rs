//! A static test's thrust curve as a RASP `.eng` motor file, the motor format OpenRocket,
//! RockSim and thrustcurve.org read, so that a water motor can fly in them.
//!
//! The format (thrustcurve.org's "RASP File Format", and OpenRocket's `RASPMotorLoader`):
//! comment lines starting with `;`, then one header line of seven fields separated by spaces
//! (`name diameter_mm length_mm delays propellant_kg total_kg manufacturer`), then one
//! `time thrust` pair a line (s, N), in increasing time, the last of thrust 0. A first point
//! at (0, 0) is implied and not written. OpenRocket splits on whitespace (so the name has
//! none), strips a trailing `-5` or `-P` from the name as a delay, and refuses a propellant
//! weight above the total weight.

use hydrostage::error::ValidationError;
use hydrostage::studies::thrust::ThrustTest;
use hydrostage::vehicle::Stage;

/// The largest departure of the written curve from the predicted one, as a fraction of the
/// peak thrust, that thinning allows: 0.1 %. A water motor's curve is convex, so the
/// chords of a thinned one lie above it and add impulse: at 0.5 % some 0.7 %, at 0.1 %
/// a tenth of that, in a few dozen points.
pub const THINNING_TOLERANCE: f64 = 0.001;

/// The most points a motor file gets: OpenRocket reads any number, and a few hundred keep
/// its motor list quick. Past this the tolerance is doubled until the curve fits.
pub const MAX_POINTS: usize = 400;

/// The time of the first written point when the curve starts at full thrust at t = 0, s,
/// at most: the implied (0, 0) point then ramps to it in 10 µs, which takes
/// `F_0 × 5 µs` (some 0.003 N s of a 600 N start) off the impulse.
const FIRST_POINT_S: f64 = 1e-5;

/// Times are written to the microsecond.
const TIME_RESOLUTION_S: f64 = 1e-6;

/// What the header needs beyond the test and its stage.
#[derive(Debug, Clone, PartialEq)]
pub struct EngOptions<'a> {
    /// The rocket's name: the motor's name ([`motor_name`]).
    pub rocket_name: &'a str,
    /// The motor's length, m; `None` for the cylinder of the bottle's volume over its inner
    /// cross-section (a rocket file gives no length).
    pub length_m: Option<f64>,
    /// The lines of text written as comments (a `;` is put before each).
    pub comments: Vec<String>,
}

/// A motor file and the curve it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct EngMotor {
    /// The whole file.
    pub text: String,
    /// The motor's name in the header.
    pub name: String,
    /// The points written, (s, N).
    pub points: Vec<(f64, f64)>,
}

/// `name` as a RASP motor name: ASCII letters, digits, `_`, `.` and `-` kept, every run of
/// anything else one `_` (none at the ends); never empty, and never ending in what
/// OpenRocket reads as a delay (`-5`, `-P`).
pub fn motor_name(name: &str) -> String {
    let mut out = String::new();
    let mut gap = false;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-') {
            if gap && !out.is_empty() {
                out.push('_');
            }
            gap = false;
            out.push(c);
        } else {
            gap = true;
        }
    }
    if out.is_empty() {
        out.push_str("hydrostage");
    }
    if let Some(dash) = out.rfind('-') {
        let tail = &out[dash + 1..];
        let delay = tail.eq_ignore_ascii_case("p")
            || (!tail.is_empty() && tail.chars().all(|c| c.is_ascii_digit()));
        if delay {
            out.replace_range(dash..=dash, "_");
        }
    }
    out
}

/// The indices of `(t, f)` that keep every sample within `tolerance` N of the polyline
/// through the kept ones (Ramer–Douglas–Peucker on the vertical distance, which for a
/// thrust curve is the error in thrust at that time). The first and last are always kept.
fn thin(t: &[f64], f: &[f64], tolerance: f64) -> Vec<usize> {
    let n = t.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0, n - 1)];
    while let Some((a, b)) = stack.pop() {
        let mut worst = (0.0, 0);
        for i in a + 1..b {
            let line = f[a] + (f[b] - f[a]) * (t[i] - t[a]) / (t[b] - t[a]);
            let d = (f[i] - line).abs();
            if d > worst.0 {
                worst = (d, i);
            }
        }
        if worst.0 > tolerance {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    (0..n).filter(|&i| keep[i]).collect()
}

/// The stage's static test `test` as a RASP motor file: named from the rocket, its
/// diameter the stage's outer diameter, its length `options.length_m` or the bottle's
/// cylinder, plugged (`P`: a water motor has no ejection charge, so OpenRocket deploys the
/// recovery at the event its user picks, as a water rocket's timer or nose-over does), its
/// propellant the water, its total weight the water and the stage's dry mass,
/// manufacturer `hydrostage`. The curve is thinned to within [`THINNING_TOLERANCE`] of the
/// peak thrust ([`MAX_POINTS`] at most), negative thrust written as 0, the first point at
/// t > 0 and the last of thrust 0.
///
/// # Errors
/// A curve with no positive thrust or a value that is not finite (`thrust_n`), or a length
/// that is not a positive finite number (`length_m`).
pub fn eng_motor(
    test: &ThrustTest,
    stage: &Stage,
    options: &EngOptions<'_>,
) -> Result<EngMotor, ValidationError> {
    let length_m = options
        .length_m
        .unwrap_or_else(|| stage.bottle_volume() / stage.inner_area());
    if !(length_m.is_finite() && length_m > 0.0) {
        return Err(ValidationError::new(
            "length_m",
            length_m,
            "a motor length > 0 m",
        ));
    }
    let (t, f) = (&test.time_s, &test.thrust_n);
    if let Some(bad) = t.iter().chain(f).find(|x| !x.is_finite()) {
        return Err(ValidationError::new(
            "thrust_n",
            *bad,
            "finite times and thrusts in the curve",
        ));
    }
    let f: Vec<f64> = f.iter().map(|&x| x.max(0.0)).collect();
    let peak = f.iter().copied().fold(0.0, f64::max);
    if t.len() < 2 || peak <= 0.0 {
        return Err(ValidationError::new(
            "thrust_n",
            peak,
            "a curve of two samples or more with some positive thrust",
        ));
    }
    let mut tolerance = THINNING_TOLERANCE * peak;
    let kept = loop {
        let kept = thin(t, &f, tolerance);
        if kept.len() <= MAX_POINTS - 2 {
            break kept;
        }
        tolerance *= 2.0;
    };
    let mut points: Vec<(f64, f64)> = Vec::with_capacity(kept.len() + 1);
    let round = |x: f64| (x / TIME_RESOLUTION_S).round() * TIME_RESOLUTION_S;
    for &i in &kept {
        let mut time = round(t[i]);
        if time <= 0.0 {
            if f[i] == 0.0 {
                // The implied (0, 0) point.
                continue;
            }
            let next = kept.get(1).map_or(FIRST_POINT_S, |&j| t[j]);
            time = round(FIRST_POINT_S.min(next / 10.0)).max(TIME_RESOLUTION_S);
        }
        if points.last().is_some_and(|&(last, _)| time <= last) {
            continue;
        }
        points.push((time, f[i]));
    }
    if points.last().is_some_and(|&(_, thrust)| thrust != 0.0) {
        let last = points.last().map_or(0.0, |p| p.0);
        points.push((
            last + (test.time_s[1] - test.time_s[0]).max(TIME_RESOLUTION_S),
            0.0,
        ));
    }

    let name = motor_name(options.rocket_name);
    let diameter_mm = (4.0 * stage.outer_area() / std::f64::consts::PI).sqrt() * 1000.0;
    let water = test.water_mass_kg;
    let total = water + stage.dry_mass();
    let mut text = String::new();
    for line in &options.comments {
        for l in line.lines() {
            text.push_str("; ");
            text.push_str(&ascii(l));
            text.push('\n');
        }
    }
    text.push_str(&format!(
        "{name} {diameter_mm:.1} {:.0} P {water:.4} {total:.4} hydrostage\n",
        length_m * 1000.0
    ));
    for &(time, thrust) in &points {
        text.push_str(&format!("   {time:.6} {thrust:.3}\n"));
    }
    text.push_str(";\n");
    Ok(EngMotor { text, name, points })
}

/// `s` with anything outside printable ASCII made `?` (OpenRocket reads `.eng` files as
/// ISO-8859-1).
fn ascii(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c == ' ' || c.is_ascii_graphic() {
                c
            } else {
                '?'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motor_names_have_no_spaces_and_no_delay() {
        assert_eq!(motor_name("Chang & Weng, Table 1"), "Chang_Weng_Table_1");
        assert_eq!(motor_name("Rocket-5"), "Rocket_5");
        assert_eq!(motor_name("Rocket-p"), "Rocket_p");
        assert_eq!(motor_name("X-15a"), "X-15a");
        assert_eq!(motor_name("  "), "hydrostage");
        assert_eq!(motor_name("Ø 2 L "), "2_L");
    }

    /// Thinning keeps every sample within the tolerance of the kept polyline, and a
    /// straight line down to its two ends.
    #[test]
    fn thinning_keeps_the_shape() {
        let t: Vec<f64> = (0..=1000).map(|i| f64::from(i) * 1e-3).collect();
        let f: Vec<f64> = t.iter().map(|&x| 100.0 * (-5.0 * x).exp()).collect();
        let kept = thin(&t, &f, 0.5);
        assert!(kept.len() < 60 && kept.len() > 3, "{}", kept.len());
        for w in kept.windows(2) {
            let (a, b) = (w[0], w[1]);
            for i in a..=b {
                let line = f[a] + (f[b] - f[a]) * (t[i] - t[a]) / (t[b] - t[a]);
                assert!((f[i] - line).abs() <= 0.5);
            }
        }
        let line: Vec<f64> = t.iter().map(|&x| 3.0 - x).collect();
        assert_eq!(thin(&t, &line, 1e-9), vec![0, 1000]);
    }
}
