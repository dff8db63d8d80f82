//! Test helpers shared by the library's integration tests (`tests/flight/support.rs`) and
//! its unit tests (`src/models/chang_weng/tests.rs`), which include this file by path.

/// Table 1 and `docs/models/chang-weng.md`, as printed (SI). Written out here, not read from the
/// library, so that the hand computations are independent of it.
// Each includer uses some of the constants.
#[allow(dead_code)]
pub mod table1 {
    pub const RHO: f64 = 997.0;
    pub const RHO_AIR: f64 = 1.1839;
    pub const G: f64 = 9.81;
    pub const PE: f64 = 101_325.0;
    pub const K: f64 = 1.4;
    pub const DT: f64 = 0.0005;
    pub const CD: f64 = 0.55;
    pub const P0: f64 = 810_400.0;
    pub const DP: f64 = 3.75 * 101_325.0;

    pub const W1: f64 = 0.195;
    pub const PSI_B1: f64 = 0.0025;
    pub const PSI_W1: f64 = 0.0006;
    pub const AI1: f64 = 0.00567;
    pub const ACS1: f64 = 0.00571;
    pub const AE1: f64 = 0.00028;

    pub const W2: f64 = 0.174;
    pub const PSI_B2: f64 = 0.0006;
    pub const PSI_W2: f64 = 0.00012;
    pub const AI2: f64 = 0.00363;
    pub const ACS2: f64 = 0.00369;
    pub const AE2: f64 = 0.000012;
}

/// `a` equals `e` to within `rel` relative; an expected exact zero must be exactly zero.
#[track_caller]
pub fn close(what: &str, a: f64, e: f64, rel: f64) {
    if e == 0.0 {
        assert!(a == 0.0, "{what}: got {a:e}, expected exactly 0");
    } else {
        let err = ((a - e) / e).abs();
        assert!(
            err <= rel,
            "{what}: got {a:.15e}, expected {e:.15e} (relative error {err:.2e} > {rel:.0e})"
        );
    }
}
