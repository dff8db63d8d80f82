//! Coasts in closed form: `S' = V`, `V' = −g − k V|V|` at constant mass, with
//! `k = ½ ρ_air A C_D / M` (1/m).
//!
//! Both models fly their coast by exactly this ODE (no thrust, no mass flow: Eq. (21)), so
//! an adaptive run need not step it: the forms below give the state at any time, the apogee
//! and the landing at their exact instants (`flight::coast` flies them as an integrator
//! would).
//!
//! # The solution
//!
//! With the terminal velocity `v_t = √(g/k)`, `δ = g τ / v_t` for the time `τ` since the
//! start of a leg, and `u = |V_0| / v_t`:
//!
//! - **Upward** (`V_0 > 0`): `V = v_t tan(φ_0 − δ)` with `φ_0 = atan u`, so the apogee comes
//!   after `τ_a = v_t φ_0 / g`, `ln_1p(u²) / (2k)` higher. Written with the addition
//!   theorems, `V = (V_0 − v_t tan δ) / (1 + u tan δ)` and
//!   `S − S_0 = ln(cos(φ_0 − δ)/cos φ_0) / k = ln_1p(u sin δ − (1 − cos δ)) / k`.
//! - **Downward** (`V_0 ≤ 0`, speed `w = −V`): `w = v_t tanh(ψ_0 + δ)` with
//!   `ψ_0 = atanh u` below the terminal velocity, `w = v_t coth(ψ_0 + δ)` with
//!   `ψ_0 = acoth u` above it, `w = v_t` at it. All three are the one expression
//!   `w = (w_0 + v_t tanh δ) / (1 + u tanh δ)` (tanh and coth have the same addition
//!   theorem), and the distance fallen in all three is `ln(cosh δ + u sinh δ) / k`.
//!   The landing from height `H` solves `cosh δ + u sinh δ = e^{kH}` in closed form:
//!   `e^δ = (e^{kH} + √(e^{2kH} − 1 + u²)) / (1 + u)`.
//! - **No drag**: the parabola, used when drag changes the leg by less than 1e-12
//!   (`k L < 1e-12` for the leg's length scale `L`, e.g. `V_0²/g` upward).
//!
//! These forms keep their relative precision as `k → 0` (every term tends to its
//! drag-free counterpart, nothing cancels) and never overflow: `ln cosh` and `e^{kH}` switch
//! to their asymptotic forms for large arguments.

/// Below this drag number `k L` a leg is flown as the drag-free parabola: drag would change
/// it by less than this fraction.
const DRAG_FREE: f64 = 1e-12;

/// A coast that is exactly `S' = V`, `V' = −g − k V|V|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ballistic {
    /// Gravity g, m/s² (> 0).
    pub gravity: f64,
    /// Drag over mass, `k = ½ ρ_air A C_D / M`, 1/m (≥ 0).
    pub k: f64,
}

impl Ballistic {
    /// The coast of a body of mass `mass` kg whose drag is `drag_factor · V|V|` N
    /// (`drag_factor = ½ ρ_air A C_D`, kg/m) under gravity `gravity` m/s².
    pub fn new(gravity: f64, drag_factor: f64, mass: f64) -> Self {
        Self {
            gravity,
            k: drag_factor / mass,
        }
    }

    /// Whether the closed form applies: finite, positive gravity and finite, non-negative k.
    pub fn is_valid(&self) -> bool {
        self.gravity.is_finite() && self.gravity > 0.0 && self.k.is_finite() && self.k >= 0.0
    }

    /// Terminal velocity and `u = speed / v_t` for a leg of length scale `scale` m starting
    /// at `speed` m/s, or `None` where the drag is negligible (the parabola).
    fn drag(&self, speed: f64, scale: f64) -> Option<(f64, f64)> {
        if self.k * scale < DRAG_FREE {
            return None;
        }
        let v_t = (self.gravity / self.k).sqrt();
        Some((v_t, speed / v_t))
    }

    /// The upward leg from `v0` > 0 m/s.
    pub fn rise(&self, v0: f64) -> Rise {
        let g = self.gravity;
        match self.drag(v0, v0 * v0 / g) {
            None => Rise {
                v0,
                g,
                k: self.k,
                drag: None,
                duration: v0 / g,
                gain: v0 * v0 / (2.0 * g),
            },
            Some((v_t, u)) => Rise {
                v0,
                g,
                k: self.k,
                drag: Some((v_t, u)),
                duration: v_t * u.atan() / g,
                gain: 0.5 * (u * u).ln_1p() / self.k,
            },
        }
    }

    /// The downward leg from downward speed `w0` ≥ 0 m/s, for at most `reach` m.
    pub fn fall(&self, w0: f64, reach: f64) -> Fall {
        Fall {
            w0,
            g: self.gravity,
            k: self.k,
            drag: self.drag(w0, reach.max(w0 * w0 / self.gravity)),
        }
    }
}

/// An upward leg: from `V_0 > 0` to the apogee.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rise {
    v0: f64,
    g: f64,
    k: f64,
    /// `(v_t, u)`; `None`: the parabola.
    drag: Option<(f64, f64)>,
    /// Time to the apogee, s.
    pub duration: f64,
    /// Height gained at the apogee, m.
    pub gain: f64,
}

impl Rise {
    /// Height gained (m) and velocity (m/s) `tau` s after the start; from `duration` on,
    /// the apogee (`gain`, 0). Never above `gain` nor below 0, whatever the rounding.
    pub fn at(&self, tau: f64) -> (f64, f64) {
        if tau >= self.duration {
            return (self.gain, 0.0);
        }
        let tau = tau.max(0.0);
        let (gain, v) = match self.drag {
            None => (tau * (self.v0 - 0.5 * self.g * tau), self.v0 - self.g * tau),
            Some((v_t, u)) => {
                let (sin, cos) = (self.g * tau / v_t).sin_cos();
                let tan = sin / cos;
                // 1 − cos δ without cancellation (δ < π/2, cos δ > 0).
                let versine = sin * sin / (1.0 + cos);
                (
                    (u * sin - versine).ln_1p() / self.k,
                    (self.v0 - v_t * tan) / (1.0 + u * tan),
                )
            }
        };
        (gain.clamp(0.0, self.gain), v.max(0.0))
    }
}

/// A downward leg: from downward speed `w_0 ≥ 0` (below, at or above the terminal velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fall {
    w0: f64,
    g: f64,
    k: f64,
    /// `(v_t, u)`; `None`: the parabola.
    drag: Option<(f64, f64)>,
}

impl Fall {
    /// Distance fallen (m, ≥ 0) and downward speed (m/s, ≥ 0) `tau` s after the start.
    pub fn at(&self, tau: f64) -> (f64, f64) {
        let tau = tau.max(0.0);
        match self.drag {
            None => (tau * (self.w0 + 0.5 * self.g * tau), self.w0 + self.g * tau),
            Some((v_t, u)) => {
                let d = self.g * tau / v_t;
                let (ln_cosh, tanh) = if d <= 1.0 {
                    // From e = expm1(δ): cosh δ − 1 = e²/(2(e+1)), sinh δ = e(e+2)/(2(e+1)).
                    let e = d.exp_m1();
                    let sinh = e * (e + 2.0) / (2.0 * (e + 1.0));
                    let cosh_m1 = e * e / (2.0 * (e + 1.0));
                    (
                        (cosh_m1 + u * sinh).ln_1p(),
                        e * (e + 2.0) / (e * e + 2.0 * e + 2.0),
                    )
                } else {
                    // cosh δ + u sinh δ = e^δ ((1 + u) + (1 − u) e^{−2δ}) / 2, no overflow.
                    let q = (-2.0 * d).exp();
                    (
                        d + (0.5 * (1.0 + u)).ln() + ((1.0 - u) / (1.0 + u) * q).ln_1p(),
                        (1.0 - q) / (1.0 + q),
                    )
                };
                (
                    (ln_cosh / self.k).max(0.0),
                    (self.w0 + v_t * tanh) / (1.0 + u * tanh),
                )
            }
        }
    }

    /// Downward speed `tau` s after the start, m/s (as [`Fall::at`], without the distance).
    pub fn speed(&self, tau: f64) -> f64 {
        let tau = tau.max(0.0);
        match self.drag {
            None => self.w0 + self.g * tau,
            Some((v_t, u)) => {
                let tanh = (self.g * tau / v_t).tanh();
                (self.w0 + v_t * tanh) / (1.0 + u * tanh)
            }
        }
    }

    /// Time to fall `height` m (0 for `height` ≤ 0), s.
    pub fn time_to(&self, height: f64) -> f64 {
        if height.is_nan() || height <= 0.0 {
            return 0.0;
        }
        match self.drag {
            // τ = (√(w0² + 2gH) − w0)/g, without cancellation.
            None => 2.0 * height / (self.w0 + (self.w0 * self.w0 + 2.0 * self.g * height).sqrt()),
            Some((v_t, u)) => {
                let x = self.k * height;
                let d = if x <= 1.0 {
                    // e^δ − 1 = (e₁ + a / (√(a + u²) + u)) / (1 + u), with e₁ = e^{kH} − 1 and
                    // a = e^{2kH} − 1 = e₁ (e₁ + 2): no cancellation as kH → 0.
                    let e1 = x.exp_m1();
                    let a = e1 * (e1 + 2.0);
                    ((e1 + a / ((a + u * u).sqrt() + u)) / (1.0 + u)).ln_1p()
                } else {
                    // e^δ = e^{kH} (1 + √(1 + (u² − 1) e^{−2kH})) / (1 + u), no overflow.
                    let q = (-2.0 * x).exp();
                    x + ((1.0 + (1.0 + (u * u - 1.0) * q).sqrt()) / (1.0 + u)).ln()
                };
                d * v_t / self.g
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    fn rel(a: f64, e: f64) -> f64 {
        ((a - e) / e.abs().max(1e-300)).abs()
    }

    /// `S' = V` and `V' = −g − k V|V|` along each closed form, by central differences:
    /// step 1e-5 s, so truncation (~1e-11 s² times the third derivative, at most ~1e5 m/s⁴
    /// here) and rounding (~1e-15 · 100 m / 1e-5 s) stay below 1e-6 of each side's scale.
    #[test]
    fn closed_forms_solve_the_ode() {
        let h = 1e-5;
        let check = |what: &str, diff: f64, exact: f64, scale: f64| {
            assert!(
                (diff - exact).abs() < 1e-6 * scale,
                "{what}: difference quotient {diff}, closed form {exact}"
            );
        };
        for k in [0.0, 1e-9, 0.006, 0.2] {
            let b = Ballistic { gravity: G, k };
            let rise = b.rise(40.0);
            for frac in [0.1, 0.5, 0.9] {
                let tau = frac * rise.duration;
                let ((s_m, v_m), (s_p, v_p)) = (rise.at(tau - h), rise.at(tau + h));
                let (_, v) = rise.at(tau);
                let what = format!("rise, k {k}, τ {tau}");
                check(&what, (s_p - s_m) / (2.0 * h), v, v.max(1.0));
                let a = -G - k * v * v;
                check(&what, (v_p - v_m) / (2.0 * h), a, a.abs());
            }
            // Below, at and above the terminal velocity (where there is one).
            let v_t = if k > 0.0 { (G / k).sqrt() } else { 30.0 };
            for w0 in [0.0, 0.5 * v_t, v_t, 2.0 * v_t] {
                let fall = b.fall(w0, 1e3);
                for tau in [0.01, 0.3, 2.0, 50.0] {
                    let ((d_m, w_m), (d_p, w_p)) = (fall.at(tau - h), fall.at(tau + h));
                    let (_, w) = fall.at(tau);
                    let what = format!("fall, k {k}, w0 {w0}, τ {tau}");
                    check(&what, (d_p - d_m) / (2.0 * h), w, w.max(1.0));
                    let a = G - k * w * w;
                    check(&what, (w_p - w_m) / (2.0 * h), a, a.abs().max(G));
                }
            }
        }
    }

    #[test]
    fn apogee_and_landing_are_the_known_closed_forms() {
        // Apogee after (v_t/g) atan(V0/v_t), (v_t²/(2g)) ln(1 + V0²/v_t²) higher.
        let (k, v0) = (0.004, 45.0);
        let v_t = (G / k).sqrt();
        let rise = Ballistic { gravity: G, k }.rise(v0);
        assert!(rel(rise.duration, v_t / G * (v0 / v_t).atan()) < 1e-15);
        let gain = v_t * v_t / (2.0 * G) * (1.0 + v0 * v0 / (v_t * v_t)).ln();
        assert!(rel(rise.gain, gain) < 1e-14);
        assert_eq!(rise.at(rise.duration), (rise.gain, 0.0));
        // From rest at H: lands after (v_t/g) acosh(exp(g H / v_t²)).
        let fall = Ballistic { gravity: G, k }.fall(0.0, 80.0);
        let t = fall.time_to(80.0);
        assert!(rel(t, v_t / G * (G * 80.0 / (v_t * v_t)).exp().acosh()) < 1e-14);
        assert!((fall.at(t).0 - 80.0).abs() < 1e-12);
        // Without drag: the parabola.
        let free = Ballistic { gravity: G, k: 0.0 };
        assert_eq!(free.rise(20.0).duration, 20.0 / G);
        let t = free.fall(5.0, 100.0).time_to(100.0);
        assert!(rel(t, ((25.0_f64 + 2.0 * G * 100.0).sqrt() - 5.0) / G) < 1e-15);
    }

    #[test]
    fn landing_time_inverts_the_fall_everywhere() {
        // Small and large k H (the two forms of each), below, at and above v_t.
        for k in [1e-11, 1e-6, 0.006, 0.5, 30.0] {
            let b = Ballistic { gravity: G, k };
            let v_t = (G / k).sqrt();
            for w0 in [0.0, 0.3 * v_t, v_t, 3.0 * v_t] {
                for h in [1e-3, 1.0, 80.0, 5000.0] {
                    let fall = b.fall(w0, h);
                    let t = fall.time_to(h);
                    assert!(t.is_finite() && t > 0.0, "k {k} w0 {w0} h {h}: {t}");
                    let (d, w) = fall.at(t);
                    assert!(rel(d, h) < 1e-12, "k {k} w0 {w0} h {h}: fell {d}");
                    assert!(w.is_finite() && w >= 0.0);
                }
            }
        }
    }

    #[test]
    fn small_drag_tends_to_the_parabola() {
        // k V0²/g from 1e-13 (the parabola) to 1e-11 (the drag forms): no jump at the switch.
        let v0 = 30.0;
        let free = Ballistic { gravity: G, k: 0.0 }.rise(v0);
        for k in [1e-15, 1e-14, 1.1e-14, 1e-12] {
            let r = Ballistic { gravity: G, k }.rise(v0);
            let x = k * v0 * v0 / G;
            assert!(rel(r.gain, free.gain) < 2.0 * x + 1e-15, "k {k}");
            assert!(rel(r.duration, free.duration) < 2.0 * x + 1e-15, "k {k}");
            let (s, v) = r.at(1.0);
            let (s0, v00) = free.at(1.0);
            assert!(rel(s, s0) < 2.0 * x + 1e-15 && rel(v, v00) < 2.0 * x + 1e-15);
        }
    }

    #[test]
    fn ln_cosh_switch_is_continuous_and_large_arguments_are_finite() {
        let k = 0.01;
        let b = Ballistic { gravity: G, k };
        let v_t = (G / k).sqrt();
        let fall = b.fall(0.2 * v_t, 1e9);
        let tau = v_t / G; // δ = 1
        let (below, wb) = fall.at(tau * (1.0 - 1e-12));
        let (above, wa) = fall.at(tau * (1.0 + 1e-12));
        assert!(rel(below, above) < 1e-11 && rel(wb, wa) < 1e-11);
        // δ = 10⁴: ln cosh would overflow; the speed is terminal, the distance ~ v_t τ.
        let (d, w) = fall.at(1e4 * tau);
        assert!(rel(w, v_t) < 1e-15, "{w}");
        assert!(d.is_finite() && rel(d, v_t * 1e4 * tau) < 1e-3, "{d}");
        // kH = 1000: e^{kH} would overflow.
        let t = fall.time_to(1e5);
        assert!(t.is_finite() && rel(fall.at(t).0, 1e5) < 1e-12);
    }
}
