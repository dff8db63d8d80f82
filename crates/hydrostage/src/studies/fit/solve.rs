//! Bounded nonlinear least squares: Levenberg–Marquardt on a box, with a finite-difference
//! Jacobian, and the small dense linear algebra it needs.
//!
//! Our own code rather than argmin's Gauss–Newton: that needs a linear-algebra backend
//! (ndarray or nalgebra) and has neither damping nor bounds, and a fit here has a handful
//! of parameters, so a dense solve of a few rows is all the algebra there is.
//!
//! The problem is posed in normalised coordinates `u` in [0, 1]^p (each parameter's range
//! mapped onto [0, 1]), so that one damping and one difference step suit every parameter.
//! A step is `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr`, cut back to the box; it is taken when it
//! lowers the cost `½ Σ r²` (λ ÷ 3) and refused otherwise (λ × 4). It stops when the cost
//! falls by less than `tolerance` (relatively) over a taken step, when the step is shorter
//! than `tolerance` in `u`, or after `max_iterations` steps.

/// Residuals at several points: one vector per point, in order, or the first error.
pub(crate) type Residuals<'a, E> = dyn Fn(&[Vec<f64>]) -> Result<Vec<Vec<f64>>, E> + 'a;

/// What the solver ends with.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Solution {
    /// The point, normalised.
    pub u: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// The Jacobian there (rows: residuals; columns: the free parameters, normalised).
    pub jacobian: Vec<Vec<f64>>,
    /// Steps taken.
    pub iterations: u64,
    /// Whether it met its tolerance rather than its iteration limit.
    pub converged: bool,
}

/// The solver's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Settings {
    pub max_iterations: u64,
    pub tolerance: f64,
    /// The central-difference step, normalised.
    pub step: f64,
}

/// Minimises `½ Σ r(u)²` over the free coordinates `free` of `u` (the others held), from
/// `u0`, inside [0, 1]^p. `residuals(us)` evaluates several points at once (the Jacobian's
/// 2 × free points, which the caller may run in parallel) and returns their residual
/// vectors in order, or the first error.
pub(crate) fn levenberg_marquardt<E>(
    u0: &[f64],
    free: &[usize],
    residuals: &Residuals<'_, E>,
    s: Settings,
) -> Result<Solution, E> {
    let mut u = u0.to_vec();
    let mut r = one(residuals, &u)?;
    let mut cost = half_square(&r);
    let mut j = jacobian(&u, free, &r, residuals, s.step)?;
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut converged = free.is_empty();
    while !converged && iterations < s.max_iterations {
        let (jtj, jtr) = normal_equations(&j, &r);
        let mut a = jtj.clone();
        for (k, row) in a.iter_mut().enumerate() {
            row[k] += lambda * jtj[k][k].max(1e-12);
        }
        let minus_g: Vec<f64> = jtr.iter().map(|g| -g).collect();
        let Some(delta) = solve(a, minus_g) else {
            lambda *= 4.0;
            iterations += 1;
            continue;
        };
        let mut trial = u.clone();
        for (k, &i) in free.iter().enumerate() {
            trial[i] = (u[i] + delta[k]).clamp(0.0, 1.0);
        }
        let moved = free
            .iter()
            .map(|&i| (trial[i] - u[i]).abs())
            .fold(0.0, f64::max);
        iterations += 1;
        if moved < s.tolerance {
            converged = true;
            break;
        }
        let r_trial = one(residuals, &trial)?;
        let c_trial = half_square(&r_trial);
        if c_trial < cost {
            let fall = (cost - c_trial) / cost.max(f64::MIN_POSITIVE);
            u = trial;
            r = r_trial;
            cost = c_trial;
            j = jacobian(&u, free, &r, residuals, s.step)?;
            lambda = (lambda / 3.0).max(1e-12);
            if fall < s.tolerance || cost == 0.0 {
                converged = true;
            }
        } else {
            lambda *= 4.0;
            if lambda > 1e12 {
                // No step in any direction lowers the cost: a minimum to the accuracy the
                // residuals are computed with.
                converged = true;
            }
        }
    }
    Ok(Solution {
        u,
        residuals: r,
        jacobian: j,
        iterations,
        converged,
    })
}

fn one<E>(residuals: &Residuals<'_, E>, u: &[f64]) -> Result<Vec<f64>, E> {
    Ok(residuals(&[u.to_vec()])?.remove(0))
}

fn half_square(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// The Jacobian at `u` over the `free` coordinates by central differences of `step`
/// (one-sided at a bound), `r` the residuals at `u`.
pub(crate) fn jacobian<E>(
    u: &[f64],
    free: &[usize],
    r: &[f64],
    residuals: &Residuals<'_, E>,
    step: f64,
) -> Result<Vec<Vec<f64>>, E> {
    let mut points = Vec::with_capacity(2 * free.len());
    let mut spans = Vec::with_capacity(free.len());
    for &i in free {
        let up = (u[i] + step).min(1.0);
        let down = (u[i] - step).max(0.0);
        let mut a = u.to_vec();
        a[i] = up;
        let mut b = u.to_vec();
        b[i] = down;
        points.push(a);
        points.push(b);
        spans.push(up - down);
    }
    let values = residuals(&points)?;
    let mut j = vec![vec![0.0; free.len()]; r.len()];
    for (k, span) in spans.iter().enumerate() {
        let (a, b) = (&values[2 * k], &values[2 * k + 1]);
        for (row, (ra, rb)) in j.iter_mut().zip(a.iter().zip(b)) {
            row[k] = (ra - rb) / span;
        }
    }
    Ok(j)
}

/// `JᵀJ` and `Jᵀr`.
pub(crate) fn normal_equations(j: &[Vec<f64>], r: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let p = j.first().map_or(0, Vec::len);
    let mut jtj = vec![vec![0.0; p]; p];
    let mut jtr = vec![0.0; p];
    for (row, &ri) in j.iter().zip(r) {
        for a in 0..p {
            jtr[a] += row[a] * ri;
            for b in 0..p {
                jtj[a][b] += row[a] * row[b];
            }
        }
    }
    (jtj, jtr)
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting; `None` if `a` is
/// singular to working precision.
pub(crate) fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a
        .iter()
        .flatten()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() <= 1e-14 * scale {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            let pivot_row = a[col].clone();
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}

/// The eigenvalues and unit eigenvectors (`vectors[k]` belongs to `values[k]`) of a
/// symmetric matrix, by cyclic Jacobi rotations: exact to rounding for the few rows a fit
/// has.
pub(crate) fn symmetric_eigen(mut a: Vec<Vec<f64>>) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    let mut v: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|k| f64::from(u8::from(i == k))).collect())
        .collect();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&k| k != i).map(move |k| (i, k)))
            .map(|(i, k)| a[i][k] * a[i][k])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (rp, rq) = (a[p].clone(), a[q].clone());
                for (k, (apk, aqk)) in rp.iter().zip(&rq).enumerate() {
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in &mut v {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let values = (0..n).map(|i| a[i][i]).collect();
    let vectors = (0..n).map(|k| (0..n).map(|i| v[i][k]).collect()).collect();
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn each(f: impl Fn(&[f64]) -> Vec<f64>) -> impl Fn(&[Vec<f64>]) -> Result<Vec<Vec<f64>>, ()> {
        move |us| Ok(us.iter().map(|u| f(u)).collect())
    }

    #[test]
    fn fits_an_exponential_decay_to_its_exact_parameters() {
        // y = a exp(−b t) sampled exactly, a = 2 at u = 0.4 of [0, 5], b = 3 at u = 0.3 of
        // [0, 10]: the residuals vanish at the solution, which LM reaches to 1e-7 in u
        // (the difference step 1e-6 limits the Jacobian, not the answer).
        let ts: Vec<f64> = (0..40).map(|i| f64::from(i) * 0.05).collect();
        let model = move |u: &[f64]| {
            let (a, b) = (5.0 * u[0], 10.0 * u[1]);
            ts.iter()
                .map(|&t| a * (-b * t).exp() - 2.0 * (-3.0 * t).exp())
                .collect()
        };
        let s = Settings {
            max_iterations: 100,
            tolerance: 1e-14,
            step: 1e-6,
        };
        let out = levenberg_marquardt(&[0.8, 0.8], &[0, 1], &each(model), s).unwrap();
        assert!(out.converged);
        assert!(
            (out.u[0] - 0.4).abs() < 1e-7 && (out.u[1] - 0.3).abs() < 1e-7,
            "{out:?}"
        );
    }

    #[test]
    fn holds_the_bound_and_the_fixed_coordinates() {
        // r = (u0 − 1.5, u1 − 0.2): u0 is wanted outside the box and stops at 1; u1 is held
        // at its start.
        let f = |u: &[f64]| vec![u[0] - 1.5, u[1] - 0.2];
        let s = Settings {
            max_iterations: 50,
            tolerance: 1e-12,
            step: 1e-4,
        };
        let out = levenberg_marquardt(&[0.5, 0.7], &[0], &each(f), s).unwrap();
        assert_eq!(out.u[0], 1.0);
        assert_eq!(out.u[1], 0.7);
        assert_eq!(out.jacobian[0].len(), 1);
    }

    #[test]
    fn linear_algebra_on_known_matrices() {
        let x = solve(vec![vec![4.0, 1.0], vec![1.0, 3.0]], vec![1.0, 2.0]).unwrap();
        // The exact solution (1/11, 7/11).
        assert!((x[0] - 1.0 / 11.0).abs() < 1e-15 && (x[1] - 7.0 / 11.0).abs() < 1e-15);
        assert!(solve(vec![vec![1.0, 2.0], vec![2.0, 4.0]], vec![1.0, 1.0]).is_none());
        // [[2, 1], [1, 2]]: eigenvalues 1 and 3, vectors (1, −1)/√2 and (1, 1)/√2.
        let (values, vectors) = symmetric_eigen(vec![vec![2.0, 1.0], vec![1.0, 2.0]]);
        let mut pairs: Vec<_> = values.iter().zip(&vectors).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(b.0));
        assert!((pairs[0].0 - 1.0).abs() < 1e-14 && (pairs[1].0 - 3.0).abs() < 1e-14);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((pairs[1].1[0].abs() - h).abs() < 1e-14);
        assert!((pairs[0].1[0] + pairs[0].1[1]).abs() < 1e-14);
    }
}
