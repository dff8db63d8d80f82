//! `_core.Rocket`: a resolved rocket file (rocket, environment, settings), immutable.

use std::path::PathBuf;

use hydrostage::studies::{ParamPath, Scenario};
use hydrostage::{IntegratorKind, ModelKind};
use hydrostage_config::LoadedRocket;
use pyo3::prelude::*;

use crate::errors;

/// How deeply dicts and lists may nest in a rocket given as data (the rocket file's schema
/// needs 4 levels: rocket, stage list, stage table, its parachute table). [`to_json`]
/// recurses once per level and stops past this one, so deep or cyclic data is refused with
/// a `RocketError` instead of overflowing the stack.
pub const MAX_DEPTH: usize = 64;

/// A rocket with the air it flies in and how it is flown, validated, in SI units. Build it
/// with `hydrostage.Rocket` (the Python class wraps this one).
#[pyclass(frozen, module = "hydrostage._core", name = "Rocket")]
#[derive(Debug, Clone)]
pub struct PyRocket {
    pub loaded: LoadedRocket,
}

impl PyRocket {
    /// The rocket as the base of a study.
    pub fn scenario(&self) -> Scenario {
        Scenario::new(
            self.loaded.rocket.clone(),
            self.loaded.environment,
            self.loaded.settings,
        )
    }
}

#[pymethods]
impl PyRocket {
    /// Parses rocket-file text; `source` names it in error messages.
    #[staticmethod]
    fn parse(text: &str, source: &str) -> PyResult<Self> {
        hydrostage_config::parse(text, source)
            .map(|loaded| Self { loaded })
            .map_err(errors::from_file)
    }

    /// Reads and parses the rocket file at `path`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        hydrostage_config::load(&path)
            .map(|loaded| Self { loaded })
            .map_err(errors::from_file)
    }

    /// Reads a rocket given as Python data in the rocket file's schema (dicts, lists, str,
    /// bool, int, float, None; the Python half normalises NumPy scalars and tuples first).
    /// The data becomes JSON in Rust, float for float (a trip through JSON text would cost
    /// the last bit of some values), and goes through `parse_json`.
    #[staticmethod]
    fn from_data(data: &Bound<'_, PyAny>, source: &str) -> PyResult<Self> {
        let value = to_json(data, source, "", 1)?;
        hydrostage_config::parse_json(&value, source)
            .map(|loaded| Self { loaded })
            .map_err(errors::from_file)
    }

    /// The resolved rocket file, plain SI (what `hydrostage check` prints).
    fn to_toml(&self) -> String {
        hydrostage_config::resolved_toml(&self.loaded)
    }

    /// The resolved rocket file as JSON text (same keys, SI numbers).
    fn to_json(&self) -> PyResult<String> {
        let text = hydrostage_config::resolved_toml(&self.loaded);
        let table: toml::Table = toml::from_str(&text).map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("resolved TOML: {e}"))
        })?;
        serde_json::to_string(&table)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("to JSON: {e}")))
    }

    /// The rocket's name.
    #[getter]
    fn name(&self) -> String {
        self.loaded.rocket.name().to_owned()
    }

    /// Number of stages.
    #[getter]
    fn stage_count(&self) -> usize {
        self.loaded.rocket.stages().len()
    }

    /// Stage names, bottom first.
    #[getter]
    fn stage_names(&self) -> Vec<String> {
        self.loaded
            .rocket
            .stages()
            .iter()
            .map(|s| s.spec().name.clone())
            .collect()
    }

    /// `chang-weng` or `refined`.
    #[getter]
    fn model(&self) -> &'static str {
        self.loaded.settings.model.as_str()
    }

    /// `euler` or `dopri5`.
    #[getter]
    fn integrator(&self) -> &'static str {
        self.loaded.settings.integrator.as_str()
    }

    /// Whether this is the paper's Table 1 rocket in the paper's air (names aside).
    #[getter]
    fn is_table1(&self) -> bool {
        hydrostage_config::paper::is_table1(&self.loaded.rocket, &self.loaded.environment)
    }

    /// The value at a parameter path (`stage.1.water_volume`), SI.
    fn get(&self, path: &str) -> PyResult<f64> {
        let p = ParamPath::parse(path).map_err(errors::from_param)?;
        self.scenario().get(&p).map_err(errors::from_param)
    }

    /// A copy with `(path, value)` pairs set (SI), validated together.
    fn with_values(&self, values: Vec<(String, f64)>) -> PyResult<Self> {
        let mut assignments = Vec::with_capacity(values.len());
        for (path, v) in &values {
            assignments.push((ParamPath::parse(path).map_err(errors::from_param)?, *v));
        }
        let s = self
            .scenario()
            .with_all(&assignments)
            .map_err(errors::from_validation)?;
        Ok(Self {
            loaded: LoadedRocket {
                rocket: s.rocket,
                environment: s.environment,
                settings: s.settings,
                uncertainty: self.loaded.uncertainty.clone(),
            },
        })
    }

    /// A copy with the settings overridden as the CLI's options do (`--model`, `--dt`, ...);
    /// `None` keeps the rocket's own. The settings are checked here, together, with the
    /// messages the CLI gives when it flies them.
    #[pyo3(signature = (model=None, integrator=None, dt=None, t_max=None, rtol=None, atol=None, output_interval=None, max_steps=None))]
    #[allow(clippy::too_many_arguments)]
    fn with_settings(
        &self,
        model: Option<&str>,
        integrator: Option<&str>,
        dt: Option<f64>,
        t_max: Option<f64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        output_interval: Option<f64>,
        max_steps: Option<u64>,
    ) -> PyResult<Self> {
        let mut loaded = self.loaded.clone();
        let s = &mut loaded.settings;
        if let Some(m) = model {
            s.model = ModelKind::from_name(m).ok_or_else(|| {
                let names: Vec<_> = ModelKind::ALL.iter().map(|k| k.as_str()).collect();
                errors::argument(
                    "model",
                    format!("`{m}` is not a model; expected one of {}", names.join(", ")),
                )
            })?;
        }
        if let Some(i) = integrator {
            s.integrator = IntegratorKind::from_name(i).ok_or_else(|| {
                let names: Vec<_> = IntegratorKind::ALL.iter().map(|k| k.as_str()).collect();
                errors::argument(
                    "integrator",
                    format!(
                        "`{i}` is not an integrator; expected one of {}",
                        names.join(", ")
                    ),
                )
            })?;
        }
        if let Some(v) = dt {
            s.dt = v;
        }
        if let Some(v) = t_max {
            s.t_max = v;
        }
        if let Some(v) = rtol {
            s.rtol = Some(v);
        }
        if let Some(v) = atol {
            s.atol = Some(v);
        }
        if let Some(v) = output_interval {
            s.output_interval = Some(v);
        }
        if let Some(v) = max_steps {
            s.max_steps = v;
        }
        loaded.settings = loaded
            .settings
            .validated()
            .map_err(errors::from_validation)?;
        Ok(Self { loaded })
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.loaded == other.loaded
    }
}

/// `data` as JSON; `key` is its dotted key, for messages, and `depth` its nesting level
/// (1 for the whole rocket): a dict or list deeper than [`MAX_DEPTH`] is refused.
fn to_json(
    data: &Bound<'_, PyAny>,
    source: &str,
    key: &str,
    depth: usize,
) -> PyResult<serde_json::Value> {
    use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
    use serde_json::Value;
    let bad = |message: String| {
        errors::from_file(hydrostage_config::RocketFileError {
            file: source.to_owned(),
            key: (!key.is_empty()).then(|| key.to_owned()),
            position: None,
            message,
        })
    };
    let join = |k: &str| {
        if key.is_empty() {
            k.to_owned()
        } else {
            format!("{key}.{k}")
        }
    };
    let container = data.is_instance_of::<PyList>() || data.is_instance_of::<PyDict>();
    if container && depth > MAX_DEPTH {
        return Err(bad(format!(
            "dicts and lists nest more than {MAX_DEPTH} levels deep (a rocket file needs 4)"
        )));
    }
    if data.is_none() {
        Ok(Value::Null)
    } else if data.is_instance_of::<PyBool>() {
        Ok(Value::Bool(data.extract()?))
    } else if data.is_instance_of::<PyInt>() {
        match data.extract::<i64>() {
            Ok(i) => Ok(Value::from(i)),
            Err(_) => Err(bad(format!("{data} is too large an integer"))),
        }
    } else if data.is_instance_of::<PyFloat>() {
        let x: f64 = data.extract()?;
        serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| bad(format!("{x} is not allowed: expected a finite number")))
    } else if data.is_instance_of::<PyString>() {
        Ok(Value::String(data.extract()?))
    } else if let Ok(list) = data.cast::<PyList>() {
        list.iter()
            .enumerate()
            .map(|(i, item)| to_json(&item, source, &join(&(i + 1).to_string()), depth + 1))
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array)
    } else if let Ok(dict) = data.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in dict.iter() {
            let k: String = k
                .extract()
                .map_err(|_| bad(format!("keys must be strings, not {k}")))?;
            let value = to_json(&v, source, &join(&k), depth + 1)?;
            map.insert(k, value);
        }
        Ok(Value::Object(map))
    } else {
        let kind = data.get_type().name()?;
        Err(bad(format!(
            "a {kind} is not a rocket-file value (expected a number, a string with a unit, a \
             boolean, a list or a dict)"
        )))
    }
}

/// The paper's Table 1 rocket (the embedded example file).
#[pyfunction]
pub fn table1() -> PyRocket {
    PyRocket {
        loaded: hydrostage_config::builtin_table1(),
    }
}
