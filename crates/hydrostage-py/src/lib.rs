//! `hydrostage._core`: the native half of the `hydrostage` Python package.
//!
//! Thin wrappers only: rockets are read by `hydrostage-config` (the rocket file's rules and
//! messages), flights and studies run in the `hydrostage` library, and what comes back is
//! plain data (numbers, strings, NumPy arrays, the CLI's JSON summary as text) that the
//! Python half (`python/hydrostage/`) turns into classes. Thrust records are read by
//! `hydrostage-config`'s record reader and processed by `hydrostage::measured`; fits run in `hydrostage::studies::fit`. Every long call releases the GIL and
//! can be interrupted with Ctrl-C (`run::interruptible`).

mod errors;
mod fit;
mod flight;
mod rocket;
mod run;
mod studies;
mod thrust;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RocketError", py.get_type::<errors::RocketError>())?;
    m.add("FlightError", py.get_type::<errors::FlightError>())?;
    m.add("TABLE1_TOML", hydrostage_config::TABLE1_TOML)?;
    m.add("PHASES", hydrostage::StageSample::LABELS.to_vec())?;
    m.add("COLUMNS", hydrostage::Sample::COLUMNS.to_vec())?;
    m.add("STAGE_COLUMNS", hydrostage::StageSample::COLUMNS.to_vec())?;
    m.add(
        "FIGURES",
        hydrostage::studies::Figure::ALL
            .iter()
            .map(|f| f.name())
            .collect::<Vec<_>>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<rocket::PyRocket>()?;
    m.add_class::<thrust::PyThrustRecord>()?;
    m.add_function(wrap_pyfunction!(rocket::table1, m)?)?;
    m.add_function(wrap_pyfunction!(flight::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(studies::monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(studies::merge_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::merge_monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(thrust::thrust, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit, m)?)?;
    Ok(())
}
