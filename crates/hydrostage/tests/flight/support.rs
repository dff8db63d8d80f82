//! Shared helpers: the Table 1 inputs as printed, and a relative-closeness check.

use hydrostage::{Environment, Rocket, SimulationSettings, Stage, StageSpec, ATM};

/// Table 1 and paper-model.md, as printed (SI). Written out here, not read from the
/// library, so that the hand computations are independent of it.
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

pub fn env() -> Environment {
    Environment::default()
}

pub fn settings() -> SimulationSettings {
    SimulationSettings::default()
}

pub fn rocket() -> Rocket {
    Rocket::chang_weng_table1()
}

/// Table 1's stage `i` (0-based) as a spec, to be modified.
pub fn spec(i: usize) -> StageSpec {
    rocket().stages()[i].spec().clone()
}

/// The Table 1 rocket with the valve's DP replaced, Pa.
pub fn table1_with_dp(dp: f64) -> Rocket {
    Rocket::from_specs("Table 1, other DP", vec![spec(0), spec(1)], &[dp]).unwrap()
}

/// A one-stage rocket from a spec.
pub fn single(spec: StageSpec) -> Rocket {
    Rocket::single("single", Stage::new(spec).unwrap())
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

#[test]
fn table1_constants_are_the_librarys_inputs() {
    // The hand computations below use the constants of `table1`; they are only meaningful
    // if the library's Table 1 rocket and default environment hold the same numbers.
    use table1::*;
    let r = rocket();
    let (s1, s2) = (&r.stages()[0], &r.stages()[1]);
    assert_eq!(
        (
            s1.dry_mass(),
            s1.bottle_volume(),
            s1.water_volume(),
            s1.pressure()
        ),
        (W1, PSI_B1, PSI_W1, P0)
    );
    assert_eq!(
        (
            s1.inner_area(),
            s1.outer_area(),
            s1.nozzle_area(),
            s1.drag_coefficient()
        ),
        (AI1, ACS1, AE1, CD)
    );
    assert_eq!(
        (
            s2.dry_mass(),
            s2.bottle_volume(),
            s2.water_volume(),
            s2.pressure()
        ),
        (W2, PSI_B2, PSI_W2, P0)
    );
    assert_eq!(
        (
            s2.inner_area(),
            s2.outer_area(),
            s2.nozzle_area(),
            s2.drag_coefficient()
        ),
        (AI2, ACS2, AE2, CD)
    );
    assert_eq!(r.valves()[0].pressure_difference(), DP);
    assert_eq!(DP, 3.75 * ATM);
    let e = env();
    assert_eq!(
        (
            e.ambient_pressure,
            e.air_density,
            e.water_density,
            e.gravity,
            e.heat_capacity_ratio
        ),
        (PE, RHO_AIR, RHO, G, K)
    );
    assert_eq!(settings().dt, DT);
}
