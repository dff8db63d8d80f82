//! Parameter paths: every numeric input of a flight, addressed by a dotted path.
//!
//! | path | what |
//! |---|---|
//! | `stage.N.<field>` | a field of stage N, numbered from 1 at the bottom |
//! | `stage.*.<field>` | that field of every stage at once |
//! | `check_valve.pressure_difference` | the DP of every valve (the only one on a two-stage rocket) |
//! | `check_valve.N.pressure_difference` | the DP of valve N (valve N sits on top of stage N) |
//! | `check_valve.*.pressure_difference` | the same as `check_valve.pressure_difference` |
//! | `environment.<field>` | a field of [`Environment`](crate::Environment) |
//! | `simulation.<field>` | `dt`, `t_max`, `rtol`, `atol`, `quasi_steady_time`, `polytropic_exponent` |
//! | `launcher.<field>` | `tube_length`, `tube_outer_area`, `gas_volume` of the launch tube |
//! | `launcher.<field>` | `elevation`, `azimuth` (rad), `rail_length`, `pad_height` (m) of the pad |
//! | `environment.wind.<field>` | `speed` (m/s), `direction` (rad, where it blows from), `reference_height` (m) |
//! | `environment.wind.<field>` | `exponent` (a `power` profile's only), `roughness_length` (m, a `log` profile's only) |
//! | `stage.N.parachute.<field>` | a field of stage N's parachute (`stage.*.parachute.<field>`: every stage's) |
//!
//! Stage fields are those of [`StageSpec`](crate::StageSpec): `dry_mass`, `bottle_volume`,
//! `water_volume`, `pressure`, `inner_area`, `outer_area`, `nozzle_area`,
//! `drag_coefficient`, `discharge_coefficient`, `neck_length`. Parachute fields are those
//! of [`ParachuteSpec`](crate::ParachuteSpec): `drag_coefficient`, `area`, `delay`,
//! `inflation_time`, `time` (a `time` deployment's only), `height` (a `height`
//! deployment's only) and `max_deploy_speed` (when one is given). Values are always SI (the
//! units of each field are given by [`ParamPath::unit`]; angles in radians); the front ends
//! convert.

use std::fmt;
use std::str::FromStr;

/// A numeric field of a [`StageSpec`](crate::StageSpec).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StageField {
    /// Dry mass W, kg.
    DryMass,
    /// Bottle volume Ψ_b, m³.
    BottleVolume,
    /// Water at launch Ψ_w, m³.
    WaterVolume,
    /// Absolute launch pressure P_i, Pa.
    Pressure,
    /// Inner cross-section A_i, m².
    InnerArea,
    /// Outer (drag) cross-section A_cs, m².
    OuterArea,
    /// Nozzle outlet area A_e, m².
    NozzleArea,
    /// Drag coefficient C_D.
    DragCoefficient,
    /// Nozzle discharge coefficient C_d.
    DischargeCoefficient,
    /// Neck and nozzle length L_n, m.
    NeckLength,
}

impl StageField {
    /// Every field, in the order of [`StageSpec`](crate::StageSpec).
    pub const ALL: [Self; 10] = [
        Self::DryMass,
        Self::BottleVolume,
        Self::WaterVolume,
        Self::Pressure,
        Self::InnerArea,
        Self::OuterArea,
        Self::NozzleArea,
        Self::DragCoefficient,
        Self::DischargeCoefficient,
        Self::NeckLength,
    ];

    /// The field's name in paths and rocket files.
    pub fn name(self) -> &'static str {
        match self {
            Self::DryMass => "dry_mass",
            Self::BottleVolume => "bottle_volume",
            Self::WaterVolume => "water_volume",
            Self::Pressure => "pressure",
            Self::InnerArea => "inner_area",
            Self::OuterArea => "outer_area",
            Self::NozzleArea => "nozzle_area",
            Self::DragCoefficient => "drag_coefficient",
            Self::DischargeCoefficient => "discharge_coefficient",
            Self::NeckLength => "neck_length",
        }
    }

    /// The SI unit of the field (`""` for a pure number).
    pub fn unit(self) -> &'static str {
        match self {
            Self::DryMass => "kg",
            Self::BottleVolume | Self::WaterVolume => "m³",
            Self::Pressure => "Pa",
            Self::InnerArea | Self::OuterArea | Self::NozzleArea => "m²",
            Self::DragCoefficient | Self::DischargeCoefficient => "",
            Self::NeckLength => "m",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    pub(crate) fn get(self, s: &crate::StageSpec) -> f64 {
        match self {
            Self::DryMass => s.dry_mass,
            Self::BottleVolume => s.bottle_volume,
            Self::WaterVolume => s.water_volume,
            Self::Pressure => s.pressure,
            Self::InnerArea => s.inner_area,
            Self::OuterArea => s.outer_area,
            Self::NozzleArea => s.nozzle_area,
            Self::DragCoefficient => s.drag_coefficient,
            Self::DischargeCoefficient => s.discharge_coefficient,
            Self::NeckLength => s.neck_length,
        }
    }

    pub(crate) fn set(self, s: &mut crate::StageSpec, v: f64) {
        *match self {
            Self::DryMass => &mut s.dry_mass,
            Self::BottleVolume => &mut s.bottle_volume,
            Self::WaterVolume => &mut s.water_volume,
            Self::Pressure => &mut s.pressure,
            Self::InnerArea => &mut s.inner_area,
            Self::OuterArea => &mut s.outer_area,
            Self::NozzleArea => &mut s.nozzle_area,
            Self::DragCoefficient => &mut s.drag_coefficient,
            Self::DischargeCoefficient => &mut s.discharge_coefficient,
            Self::NeckLength => &mut s.neck_length,
        } = v;
    }
}

/// A field of [`Environment`](crate::Environment).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EnvironmentField {
    /// Ambient pressure P_e, Pa.
    AmbientPressure,
    /// Ambient air density ρ_air, kg/m³.
    AirDensity,
    /// Water density ρ, kg/m³.
    WaterDensity,
    /// Gravity g, m/s².
    Gravity,
    /// Launch temperature, K.
    Temperature,
    /// Ratio of specific heats k.
    HeatCapacityRatio,
    /// Specific gas constant R, J/(kg K).
    GasConstant,
}

impl EnvironmentField {
    /// Every field, in the order of [`Environment`](crate::Environment).
    pub const ALL: [Self; 7] = [
        Self::AmbientPressure,
        Self::AirDensity,
        Self::WaterDensity,
        Self::Gravity,
        Self::Temperature,
        Self::HeatCapacityRatio,
        Self::GasConstant,
    ];

    /// The field's name in paths.
    pub fn name(self) -> &'static str {
        match self {
            Self::AmbientPressure => "ambient_pressure",
            Self::AirDensity => "air_density",
            Self::WaterDensity => "water_density",
            Self::Gravity => "gravity",
            Self::Temperature => "temperature",
            Self::HeatCapacityRatio => "heat_capacity_ratio",
            Self::GasConstant => "gas_constant",
        }
    }

    /// The SI unit of the field (`""` for a pure number).
    pub fn unit(self) -> &'static str {
        match self {
            Self::AmbientPressure => "Pa",
            Self::AirDensity | Self::WaterDensity => "kg/m³",
            Self::Gravity => "m/s²",
            Self::Temperature => "K",
            Self::HeatCapacityRatio => "",
            Self::GasConstant => "J/(kg K)",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    pub(crate) fn slot(self, e: &mut crate::Environment) -> &mut f64 {
        match self {
            Self::AmbientPressure => &mut e.ambient_pressure,
            Self::AirDensity => &mut e.air_density,
            Self::WaterDensity => &mut e.water_density,
            Self::Gravity => &mut e.gravity,
            Self::Temperature => &mut e.temperature,
            Self::HeatCapacityRatio => &mut e.heat_capacity_ratio,
            Self::GasConstant => &mut e.gas_constant,
        }
    }
}

/// A numeric field of [`SimulationSettings`](crate::SimulationSettings).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimulationField {
    /// Euler's fixed step, s.
    Dt,
    /// Time limit of every branch, s.
    TMax,
    /// Relative tolerance of dopri5.
    Rtol,
    /// Absolute (scaled) tolerance of dopri5.
    Atol,
    /// The refined model's quasi-steady threshold, s.
    QuasiSteadyTime,
    /// The refined model's polytropic exponent n; reading it when unset gives the
    /// environment's k, which is what unset means.
    PolytropicExponent,
}

impl SimulationField {
    /// Every field.
    pub const ALL: [Self; 6] = [
        Self::Dt,
        Self::TMax,
        Self::Rtol,
        Self::Atol,
        Self::QuasiSteadyTime,
        Self::PolytropicExponent,
    ];

    /// The field's name in paths.
    pub fn name(self) -> &'static str {
        match self {
            Self::Dt => "dt",
            Self::TMax => "t_max",
            Self::Rtol => "rtol",
            Self::Atol => "atol",
            Self::QuasiSteadyTime => "quasi_steady_time",
            Self::PolytropicExponent => "polytropic_exponent",
        }
    }

    /// The SI unit of the field (`""` for a pure number).
    pub fn unit(self) -> &'static str {
        match self {
            Self::Dt | Self::TMax | Self::QuasiSteadyTime => "s",
            Self::Rtol | Self::Atol | Self::PolytropicExponent => "",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// A numeric field of the launcher ([`Launcher`](crate::Launcher)): of its tube
/// ([`LaunchTubeSpec`](crate::LaunchTubeSpec)), which only a rocket on a tube has, or of its
/// pad, which every rocket has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LauncherField {
    /// The tube's length inside the rocket L_t, m.
    TubeLength,
    /// The tube's outer cross-section A_o, m².
    TubeOuterArea,
    /// The launcher's gas behind the tube V_L, m³.
    GasVolume,
    /// The rail's elevation above the horizon, rad.
    Elevation,
    /// The direction the rail points in, rad clockwise from north.
    Azimuth,
    /// The rail's length, m.
    RailLength,
    /// The pad's height above the landing plane, m.
    PadHeight,
}

impl LauncherField {
    /// Every field: the tube's, then the pad's.
    pub const ALL: [Self; 7] = [
        Self::TubeLength,
        Self::TubeOuterArea,
        Self::GasVolume,
        Self::Elevation,
        Self::Azimuth,
        Self::RailLength,
        Self::PadHeight,
    ];

    /// The field's name in paths and rocket files (`[launcher]`).
    pub fn name(self) -> &'static str {
        match self {
            Self::TubeLength => "tube_length",
            Self::TubeOuterArea => "tube_outer_area",
            Self::GasVolume => "gas_volume",
            Self::Elevation => "elevation",
            Self::Azimuth => "azimuth",
            Self::RailLength => "rail_length",
            Self::PadHeight => "pad_height",
        }
    }

    /// The SI unit of the field.
    pub fn unit(self) -> &'static str {
        match self {
            Self::TubeLength | Self::RailLength | Self::PadHeight => "m",
            Self::TubeOuterArea => "m²",
            Self::GasVolume => "m³",
            Self::Elevation | Self::Azimuth => "rad",
        }
    }

    /// Whether the field is the tube's (a rocket without a tube has none).
    pub fn is_tube(self) -> bool {
        matches!(
            self,
            Self::TubeLength | Self::TubeOuterArea | Self::GasVolume
        )
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The field's value, or `None` for a tube's field on a launcher without a tube.
    pub(crate) fn get(self, l: &crate::Launcher) -> Option<f64> {
        let tube = |f: fn(&crate::LaunchTubeSpec) -> f64| l.tube.as_ref().map(|t| f(t.spec()));
        match self {
            Self::TubeLength => tube(|t| t.length),
            Self::TubeOuterArea => tube(|t| t.outer_area),
            Self::GasVolume => tube(|t| t.gas_volume),
            Self::Elevation => Some(l.elevation),
            Self::Azimuth => Some(l.azimuth),
            Self::RailLength => Some(l.rail_length),
            Self::PadHeight => Some(l.pad_height),
        }
    }

    /// Sets a tube's field (the caller knows the rocket has a tube).
    pub(crate) fn set_tube(self, t: &mut crate::LaunchTubeSpec, v: f64) {
        match self {
            Self::TubeLength => t.length = v,
            Self::TubeOuterArea => t.outer_area = v,
            Self::GasVolume => t.gas_volume = v,
            Self::Elevation | Self::Azimuth | Self::RailLength | Self::PadHeight => {}
        }
    }

    /// Sets a pad's field; a tube's is left alone (see [`set_tube`](Self::set_tube)).
    pub(crate) fn set_pad(self, l: &mut crate::Launcher, v: f64) {
        match self {
            Self::Elevation => l.elevation = v,
            Self::Azimuth => l.azimuth = v,
            Self::RailLength => l.rail_length = v,
            Self::PadHeight => l.pad_height = v,
            Self::TubeLength | Self::TubeOuterArea | Self::GasVolume => {}
        }
    }
}

/// A numeric field of the wind ([`Wind`](crate::Wind), under `environment.wind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WindField {
    /// The speed at the reference height, m/s.
    Speed,
    /// Where the wind blows from, rad clockwise from north.
    Direction,
    /// The height at which the speed holds, m.
    ReferenceHeight,
    /// The power law's exponent: only under a `power` profile.
    Exponent,
    /// The log law's roughness length, m: only under a `log` profile.
    RoughnessLength,
}

impl WindField {
    /// Every field.
    pub const ALL: [Self; 5] = [
        Self::Speed,
        Self::Direction,
        Self::ReferenceHeight,
        Self::Exponent,
        Self::RoughnessLength,
    ];

    /// The field's name in paths and rocket files (`[environment.wind]`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Direction => "direction",
            Self::ReferenceHeight => "reference_height",
            Self::Exponent => "exponent",
            Self::RoughnessLength => "roughness_length",
        }
    }

    /// The SI unit of the field (`""` for a pure number).
    pub fn unit(self) -> &'static str {
        match self {
            Self::Speed => "m/s",
            Self::Direction => "rad",
            Self::ReferenceHeight | Self::RoughnessLength => "m",
            Self::Exponent => "",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The field's value, or `None` for a profile's parameter under another profile.
    pub(crate) fn get(self, w: &crate::Wind) -> Option<f64> {
        use crate::physics::wind::WindProfile;
        match (self, w.profile) {
            (Self::Speed, _) => Some(w.speed),
            (Self::Direction, _) => Some(w.direction),
            (Self::ReferenceHeight, _) => Some(w.reference_height),
            (Self::Exponent, WindProfile::Power { exponent }) => Some(exponent),
            (Self::RoughnessLength, WindProfile::Log { roughness_length_m }) => {
                Some(roughness_length_m)
            }
            (Self::Exponent | Self::RoughnessLength, _) => None,
        }
    }

    /// Sets the field; one this wind lacks ([`get`](Self::get) gives `None`) is left alone
    /// (callers check first).
    pub(crate) fn set(self, w: &mut crate::Wind, v: f64) {
        use crate::physics::wind::WindProfile;
        let slot = match (self, &mut w.profile) {
            (Self::Speed, _) => &mut w.speed,
            (Self::Direction, _) => &mut w.direction,
            (Self::ReferenceHeight, _) => &mut w.reference_height,
            (Self::Exponent, WindProfile::Power { exponent }) => exponent,
            (Self::RoughnessLength, WindProfile::Log { roughness_length_m }) => roughness_length_m,
            (Self::Exponent | Self::RoughnessLength, _) => return,
        };
        *slot = v;
    }

    /// Why `w` has no value for this field (when [`get`](Self::get) gives `None`), for
    /// messages.
    pub(crate) fn lacking(self, w: &crate::Wind) -> String {
        let profile = w.profile.as_str();
        let (owner, key) = match self {
            Self::RoughnessLength => ("log", "roughness_length"),
            _ => ("power", "exponent"),
        };
        format!(
            "the wind's profile is {profile}, so it has no {key}: set profile = \"{owner}\" \
             (and {key} = ...) in the rocket's [environment.wind] table"
        )
    }
}

/// A numeric field of a stage's parachute ([`ParachuteSpec`](crate::ParachuteSpec)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParachuteField {
    /// The canopy's drag coefficient C_D,p.
    DragCoefficient,
    /// The canopy's reference area A_p, m².
    Area,
    /// Time from the trigger to the deployment, s.
    Delay,
    /// The canopy's inflation time, s.
    InflationTime,
    /// The deployment time after lift-off, s: only for `deploy = "time"`.
    Time,
    /// The deployment height on the way down, m: only for `deploy = "height"`.
    Height,
    /// The fastest safe deployment, m/s: only when one is given.
    MaxDeploySpeed,
}

impl ParachuteField {
    /// Every field, in the order of [`ParachuteSpec`](crate::ParachuteSpec).
    pub const ALL: [Self; 7] = [
        Self::DragCoefficient,
        Self::Area,
        Self::Delay,
        Self::InflationTime,
        Self::Time,
        Self::Height,
        Self::MaxDeploySpeed,
    ];

    /// The field's name in paths and rocket files (`[stage.parachute]`).
    pub fn name(self) -> &'static str {
        match self {
            Self::DragCoefficient => "drag_coefficient",
            Self::Area => "area",
            Self::Delay => "delay",
            Self::InflationTime => "inflation_time",
            Self::Time => "time",
            Self::Height => "height",
            Self::MaxDeploySpeed => "max_deploy_speed",
        }
    }

    /// The SI unit of the field (`""` for a pure number).
    pub fn unit(self) -> &'static str {
        match self {
            Self::DragCoefficient => "",
            Self::Area => "m²",
            Self::Delay | Self::InflationTime | Self::Time => "s",
            Self::Height => "m",
            Self::MaxDeploySpeed => "m/s",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The field's value, or `None` when this parachute has no such field (a `time` of a
    /// parachute that does not deploy at a time, an unset `max_deploy_speed`).
    pub(crate) fn get(self, p: &crate::ParachuteSpec) -> Option<f64> {
        use crate::Deploy;
        match (self, p.deploy) {
            (Self::DragCoefficient, _) => Some(p.drag_coefficient),
            (Self::Area, _) => Some(p.area),
            (Self::Delay, _) => Some(p.delay),
            (Self::InflationTime, _) => Some(p.inflation_time),
            (Self::Time, Deploy::Time { time_s }) => Some(time_s),
            (Self::Height, Deploy::Height { height_m }) => Some(height_m),
            (Self::MaxDeploySpeed, _) => p.max_deploy_speed,
            (Self::Time | Self::Height, _) => None,
        }
    }

    /// Sets the field; one this parachute lacks ([`get`](Self::get) gives `None`) is left
    /// alone (callers check first).
    pub(crate) fn set(self, p: &mut crate::ParachuteSpec, v: f64) {
        use crate::Deploy;
        let slot = match (self, &mut p.deploy) {
            (Self::DragCoefficient, _) => &mut p.drag_coefficient,
            (Self::Area, _) => &mut p.area,
            (Self::Delay, _) => &mut p.delay,
            (Self::InflationTime, _) => &mut p.inflation_time,
            (Self::Time, Deploy::Time { time_s }) => time_s,
            (Self::Height, Deploy::Height { height_m }) => height_m,
            (Self::MaxDeploySpeed, _) => match &mut p.max_deploy_speed {
                Some(s) => s,
                None => return,
            },
            (Self::Time | Self::Height, _) => return,
        };
        *slot = v;
    }

    /// Why a parachute `p` has no value for this field (when [`get`](Self::get) gives
    /// `None`), for messages.
    pub(crate) fn lacking(self, p: &crate::ParachuteSpec) -> String {
        match self {
            Self::MaxDeploySpeed => "no max_deploy_speed is given for it: add \
                                     max_deploy_speed to its [stage.parachute] table"
                .to_owned(),
            _ => format!(
                "it deploys at {}, so it has no {}: set deploy = \"{}\" with {} = ... in \
                 its [stage.parachute] table",
                p.deploy.as_str(),
                self.name(),
                self.name(),
                self.name()
            ),
        }
    }
}

/// Which stage or valve a path addresses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Selector {
    /// Number `n`, counted from 1 at the bottom.
    One(usize),
    /// Every one at once (`*`).
    All,
}

/// A numeric input of a flight. Parse one with [`ParamPath::parse`]; it prints back in
/// the same syntax (`stage.*.pressure`; a valve path with [`Selector::All`] prints as
/// `check_valve.pressure_difference`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamPath {
    /// A field of one stage or of every stage.
    Stage {
        /// Which stage.
        stage: Selector,
        /// Which field.
        field: StageField,
    },
    /// The DP of one valve or of every valve, Pa.
    PressureDifference {
        /// Which valve.
        valve: Selector,
    },
    /// A field of the environment.
    Environment(EnvironmentField),
    /// A field of the simulation settings.
    Simulation(SimulationField),
    /// A field of the launcher: its tube's or its pad's.
    Launcher(LauncherField),
    /// A field of the environment's wind.
    Wind(WindField),
    /// A field of the parachute of one stage or of every stage.
    Parachute {
        /// Which stage.
        stage: Selector,
        /// Which field.
        field: ParachuteField,
    },
}

impl ParamPath {
    /// Shorthand for `stage.N.<field>`, N from 1.
    pub fn stage(n: usize, field: StageField) -> Self {
        Self::Stage {
            stage: Selector::One(n),
            field,
        }
    }

    /// Shorthand for `stage.N.parachute.<field>`, N from 1.
    pub fn parachute(n: usize, field: ParachuteField) -> Self {
        Self::Parachute {
            stage: Selector::One(n),
            field,
        }
    }

    /// Reads `text`, e.g. `stage.1.water_volume`, `stage.*.pressure`,
    /// `check_valve.pressure_difference`, `environment.gravity`, `simulation.dt`,
    /// `launcher.tube_length`, `launcher.elevation`, `environment.wind.speed`,
    /// `stage.2.parachute.area`.
    ///
    /// # Errors
    /// [`ParamError::Unknown`] with the reason and the list of accepted paths.
    pub fn parse(text: &str) -> Result<Self, ParamError> {
        let unknown = |reason: String| ParamError::Unknown {
            input: text.to_owned(),
            reason,
        };
        let parts: Vec<&str> = text.trim().split('.').collect();
        let selector = |s: &str, what: &str| -> Result<Selector, ParamError> {
            if s == "*" {
                return Ok(Selector::All);
            }
            match s.parse::<usize>() {
                Ok(n) if n >= 1 => Ok(Selector::One(n)),
                _ => Err(unknown(format!(
                    "`{s}` is not a {what} number (1, 2, ... from the bottom) or `*`"
                ))),
            }
        };
        match parts.as_slice() {
            ["stage", n, field] => {
                let stage = selector(n, "stage")?;
                let field = StageField::from_name(field)
                    .ok_or_else(|| unknown(format!("`{field}` is not a stage field")))?;
                Ok(Self::Stage { stage, field })
            }
            ["stage", n, "parachute", field] => {
                let stage = selector(n, "stage")?;
                let field = ParachuteField::from_name(field)
                    .ok_or_else(|| unknown(format!("`{field}` is not a parachute field")))?;
                Ok(Self::Parachute { stage, field })
            }
            ["launcher", field] => LauncherField::from_name(field)
                .map(Self::Launcher)
                .ok_or_else(|| unknown(format!("`{field}` is not a launcher field"))),
            ["check_valve", "pressure_difference"] => Ok(Self::PressureDifference {
                valve: Selector::All,
            }),
            ["check_valve", n, "pressure_difference"] => Ok(Self::PressureDifference {
                valve: selector(n, "valve")?,
            }),
            ["environment", "wind", field] => WindField::from_name(field)
                .map(Self::Wind)
                .ok_or_else(|| unknown(format!("`{field}` is not a wind field"))),
            ["environment", field] => EnvironmentField::from_name(field)
                .map(Self::Environment)
                .ok_or_else(|| unknown(format!("`{field}` is not an environment field"))),
            ["simulation", field] => SimulationField::from_name(field)
                .map(Self::Simulation)
                .ok_or_else(|| unknown(format!("`{field}` is not a numeric simulation setting"))),
            _ => Err(unknown("not a parameter path".into())),
        }
    }

    /// The SI unit of the value (`""` for a pure number).
    pub fn unit(&self) -> &'static str {
        match self {
            Self::Stage { field, .. } => field.unit(),
            Self::PressureDifference { .. } => "Pa",
            Self::Environment(f) => f.unit(),
            Self::Simulation(f) => f.unit(),
            Self::Launcher(f) => f.unit(),
            Self::Wind(f) => f.unit(),
            Self::Parachute { field, .. } => field.unit(),
        }
    }

    /// Every path syntax that [`ParamPath::parse`] accepts, for messages.
    pub fn accepted() -> String {
        let join = |names: Vec<&str>| names.join(", ");
        format!(
            "stage.N.<field> or stage.*.<field> (N = 1, 2, ... from the bottom; field: {}); \
             check_valve.pressure_difference, check_valve.N.pressure_difference or \
             check_valve.*.pressure_difference; environment.<field> ({}); \
             environment.wind.<field> ({}; angles in rad); \
             simulation.<field> ({}); launcher.<field> ({}); \
             stage.N.parachute.<field> or stage.*.parachute.<field> ({})",
            join(StageField::ALL.iter().map(|f| f.name()).collect()),
            join(EnvironmentField::ALL.iter().map(|f| f.name()).collect()),
            join(WindField::ALL.iter().map(|f| f.name()).collect()),
            join(SimulationField::ALL.iter().map(|f| f.name()).collect()),
            join(LauncherField::ALL.iter().map(|f| f.name()).collect()),
            join(ParachuteField::ALL.iter().map(|f| f.name()).collect()),
        )
    }
}

impl fmt::Display for ParamPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Stage {
                stage: Selector::One(n),
                field,
            } => write!(f, "stage.{n}.{}", field.name()),
            Self::Stage {
                stage: Selector::All,
                field,
            } => write!(f, "stage.*.{}", field.name()),
            Self::PressureDifference {
                valve: Selector::One(n),
            } => write!(f, "check_valve.{n}.pressure_difference"),
            Self::PressureDifference {
                valve: Selector::All,
            } => f.write_str("check_valve.pressure_difference"),
            Self::Environment(field) => write!(f, "environment.{}", field.name()),
            Self::Simulation(field) => write!(f, "simulation.{}", field.name()),
            Self::Launcher(field) => write!(f, "launcher.{}", field.name()),
            Self::Wind(field) => write!(f, "environment.wind.{}", field.name()),
            Self::Parachute {
                stage: Selector::One(n),
                field,
            } => write!(f, "stage.{n}.parachute.{}", field.name()),
            Self::Parachute {
                stage: Selector::All,
                field,
            } => write!(f, "stage.*.parachute.{}", field.name()),
        }
    }
}

impl FromStr for ParamPath {
    type Err = ParamError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

/// A path that cannot be read or does not fit the rocket.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamError {
    /// The text is not a parameter path.
    Unknown {
        /// What was given.
        input: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The path names a stage or valve the rocket does not have.
    OutOfRange {
        /// The path.
        path: String,
        /// How many stages (or valves) the rocket has.
        available: usize,
    },
    /// The path names a launch tube, a parachute, a parachute's field or a wind profile's
    /// parameter the scenario does not have.
    Missing {
        /// The path.
        path: String,
        /// What is missing and how to add it.
        reason: String,
    },
    /// A `*` path was read while the stages (or valves) hold different values.
    Differ {
        /// The path.
        path: String,
        /// The values, bottom first, SI.
        values: Vec<f64>,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown { input, reason } => write!(
                f,
                "`{input}`: {reason}; accepted: {}",
                ParamPath::accepted()
            ),
            Self::OutOfRange { path, available } => write!(
                f,
                "{path}: the rocket has {available} of these (numbered from 1 at the bottom)"
            ),
            Self::Missing { path, reason } => write!(f, "{path}: {reason}"),
            Self::Differ { path, values } => write!(
                f,
                "{path}: the stages or valves hold different values ({values:?}); \
                 read them one by one"
            ),
        }
    }
}

impl std::error::Error for ParamError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_path_prints_back_as_parsed() {
        let mut texts: Vec<String> = Vec::new();
        for f in StageField::ALL {
            texts.push(format!("stage.1.{}", f.name()));
            texts.push(format!("stage.*.{}", f.name()));
        }
        texts.push("check_valve.pressure_difference".into());
        texts.push("check_valve.2.pressure_difference".into());
        for f in EnvironmentField::ALL {
            texts.push(format!("environment.{}", f.name()));
        }
        for f in SimulationField::ALL {
            texts.push(format!("simulation.{}", f.name()));
        }
        for f in LauncherField::ALL {
            texts.push(format!("launcher.{}", f.name()));
        }
        for f in WindField::ALL {
            texts.push(format!("environment.wind.{}", f.name()));
        }
        for f in ParachuteField::ALL {
            texts.push(format!("stage.2.parachute.{}", f.name()));
            texts.push(format!("stage.*.parachute.{}", f.name()));
        }
        for t in &texts {
            let p = ParamPath::parse(t).unwrap();
            assert_eq!(&p.to_string(), t);
            assert_eq!(t.parse::<ParamPath>().unwrap(), p);
        }
        assert_eq!(
            ParamPath::parse("check_valve.*.pressure_difference").unwrap(),
            ParamPath::PressureDifference {
                valve: Selector::All
            }
        );
        assert_eq!(
            ParamPath::parse("stage.2.pressure").unwrap(),
            ParamPath::stage(2, StageField::Pressure)
        );
        assert_eq!(
            ParamPath::parse("stage.1.parachute.delay").unwrap(),
            ParamPath::parachute(1, ParachuteField::Delay)
        );
        assert_eq!(
            ParamPath::parse("launcher.gas_volume").unwrap(),
            ParamPath::Launcher(LauncherField::GasVolume)
        );
        assert_eq!(
            ParamPath::parse("launcher.elevation").unwrap(),
            ParamPath::Launcher(LauncherField::Elevation)
        );
        assert_eq!(
            ParamPath::parse("environment.wind.roughness_length").unwrap(),
            ParamPath::Wind(WindField::RoughnessLength)
        );
    }

    #[test]
    fn launcher_and_parachute_paths_have_their_units() {
        let unit = |t: &str| ParamPath::parse(t).unwrap().unit();
        assert_eq!(unit("launcher.tube_length"), "m");
        assert_eq!(unit("launcher.tube_outer_area"), "m²");
        assert_eq!(unit("launcher.gas_volume"), "m³");
        assert_eq!(unit("stage.1.parachute.drag_coefficient"), "");
        assert_eq!(unit("stage.1.parachute.area"), "m²");
        assert_eq!(unit("stage.*.parachute.delay"), "s");
        assert_eq!(unit("stage.1.parachute.inflation_time"), "s");
        assert_eq!(unit("stage.1.parachute.time"), "s");
        assert_eq!(unit("stage.1.parachute.height"), "m");
        assert_eq!(unit("stage.1.parachute.max_deploy_speed"), "m/s");
        assert_eq!(unit("launcher.elevation"), "rad");
        assert_eq!(unit("launcher.azimuth"), "rad");
        assert_eq!(unit("launcher.rail_length"), "m");
        assert_eq!(unit("launcher.pad_height"), "m");
        assert_eq!(unit("environment.wind.speed"), "m/s");
        assert_eq!(unit("environment.wind.direction"), "rad");
        assert_eq!(unit("environment.wind.reference_height"), "m");
        assert_eq!(unit("environment.wind.exponent"), "");
        assert_eq!(unit("environment.wind.roughness_length"), "m");
        let tube: Vec<bool> = LauncherField::ALL.iter().map(|f| f.is_tube()).collect();
        assert_eq!(tube, [true, true, true, false, false, false, false]);
    }

    #[test]
    fn bad_paths_say_why_and_list_what_is_accepted() {
        for bad in [
            "stage.0.pressure",
            "stage.x.pressure",
            "stage.1.colour",
            "stage.1",
            "check_valve.1.friction",
            "environment.wind",
            "simulation.model",
            "",
            "pressure",
            "launcher",
            "launcher.tube_diameter",
            "launcher.1.tube_length",
            "stage.1.parachute",
            "stage.1.parachute.diameter",
            "stage.0.parachute.area",
            "stage.1.parachute.area.x",
            "launcher.elevation.x",
            "environment.wind.gust",
            "environment.wind.speed.x",
            "wind.speed",
        ] {
            let err = ParamPath::parse(bad).unwrap_err();
            let text = err.to_string();
            assert!(text.contains("accepted: stage.N.<field>"), "{text}");
            assert!(text.contains("water_volume") && text.contains("simulation.<field>"));
            assert!(text.contains(
                "launcher.<field> (tube_length, tube_outer_area, gas_volume, elevation, \
                 azimuth, rail_length, pad_height)"
            ));
            assert!(text.contains(
                "environment.wind.<field> (speed, direction, reference_height, exponent, \
                 roughness_length; angles in rad)"
            ));
            assert!(text.contains("stage.N.parachute.<field>") && text.contains("inflation_time"));
            assert!(matches!(err, ParamError::Unknown { .. }));
        }
    }
}
