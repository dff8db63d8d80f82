//! The flight record: time series, one branch per body.

use serde::Serialize;

use super::Phase;

/// The body as a whole at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub time_s: f64,
    /// Height above the landing plane, m (the pad is at the launcher's `pad_height`).
    pub height_m: f64,
    /// Upward velocity, m/s.
    pub velocity_m_s: f64,
    /// Upward acceleration, m/s².
    pub acceleration_m_s2: f64,
    /// Mass of the body, kg.
    pub mass_kg: f64,
    /// Thrust along the body's axis, N (forward is +).
    pub thrust_n: f64,
    /// Drag, N (along the axis, positive against the motion through the air).
    pub drag_n: f64,
    /// Outlet velocity of the jet relative to the rocket, m/s.
    pub jet_velocity_m_s: f64,
    /// Mass flow out of the nozzle, kg/s.
    pub mass_flow_kg_s: f64,
    /// The firing (lowest) stage of the body, numbered from 1.
    pub firing_stage: usize,
    /// Position east of the pad, m.
    pub x_m: f64,
    /// Position north of the pad, m.
    pub y_m: f64,
    /// Velocity east, m/s.
    pub vx_m_s: f64,
    /// Velocity north, m/s.
    pub vy_m_s: f64,
}

impl Sample {
    /// The names of the body's time series, unit in the name, in the order of
    /// [`Sample::values`]: the one list every front end's columns come from (CSV, the web
    /// page's arrays, Python's). [`Sample::firing_stage`], an integer, follows them.
    ///
    /// `height_m` and `velocity_m_s` are the vertical ones (as in a vertical flight);
    /// `z_m` and `vz_m_s` repeat them beside the horizontal components.
    pub const COLUMNS: [&'static str; 15] = [
        "time_s",
        "height_m",
        "velocity_m_s",
        "acceleration_m_s2",
        "mass_kg",
        "thrust_n",
        "drag_n",
        "jet_velocity_m_s",
        "mass_flow_kg_s",
        "x_m",
        "y_m",
        "z_m",
        "vx_m_s",
        "vy_m_s",
        "vz_m_s",
    ];

    /// The values of [`Sample::COLUMNS`], SI.
    pub fn values(&self) -> [f64; 15] {
        [
            self.time_s,
            self.height_m,
            self.velocity_m_s,
            self.acceleration_m_s2,
            self.mass_kg,
            self.thrust_n,
            self.drag_n,
            self.jet_velocity_m_s,
            self.mass_flow_kg_s,
            self.x_m,
            self.y_m,
            self.height_m,
            self.vx_m_s,
            self.vy_m_s,
            self.velocity_m_s,
        ]
    }

    /// The speed over the ground, m/s.
    pub fn speed_m_s(&self) -> f64 {
        (self.vx_m_s * self.vx_m_s
            + self.vy_m_s * self.vy_m_s
            + self.velocity_m_s * self.velocity_m_s)
            .sqrt()
    }
}

/// One stage at one instant. It serializes as `{phase, pressure_pa, water_volume_m3,
/// air_volume_m3}`, with `phase` its [`label`](StageSample::label) in upper camel case
/// (`Water`, `WaterQuasiSteady`, ...).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageSample {
    /// What the stage is doing.
    pub phase: Phase,
    /// Its [`label`](StageSample::label) as an index in [`StageSample::LABELS`]: a byte, so
    /// that a record's stage slots stay as small as the phase alone makes them.
    pub(crate) label: u8,
    /// Absolute air pressure, Pa.
    pub pressure_pa: f64,
    /// Water left, m³.
    pub water_volume_m3: f64,
    /// Air volume as the model tracks it, m³.
    pub air_volume_m3: f64,
}

impl StageSample {
    /// The names of a stage's time series after its phase ([`StageSample::label`]), unit
    /// in the name: the one list every front end's stage columns come from.
    pub const COLUMNS: [&'static str; 3] = ["pressure_pa", "water_volume_m3", "air_volume_m3"];

    /// Every label [`StageSample::label`] can give with the built-in models, in a fixed
    /// order (the Python package's phase codes index it).
    pub const LABELS: [&'static str; 7] = [
        "waiting",
        "water",
        "water-quasi-steady",
        "air",
        "air-subsonic",
        "coast",
        "launch-tube",
    ];

    /// What the stage is doing, by name: the model's name for the form it gives the phase
    /// where the phase has more than one (the refined model's `water-quasi-steady` and
    /// `air-subsonic`), or else the phase's.
    pub fn label(&self) -> &'static str {
        Self::LABELS
            .get(usize::from(self.label))
            .copied()
            .unwrap_or(self.phase.as_str())
    }

    /// The index in [`StageSample::LABELS`] of `label`, or past its end (then
    /// [`StageSample::label`] gives the phase's name).
    pub(crate) fn label_code(label: &str) -> u8 {
        Self::LABELS
            .iter()
            .position(|&l| l == label)
            .and_then(|i| u8::try_from(i).ok())
            .unwrap_or(u8::MAX)
    }

    /// The values of [`StageSample::COLUMNS`], SI.
    pub fn values(&self) -> [f64; 3] {
        [self.pressure_pa, self.water_volume_m3, self.air_volume_m3]
    }
}

impl Serialize for StageSample {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        /// [`StageSample::LABELS`] in upper camel case.
        const NAMES: [&str; 6] = [
            "Waiting",
            "Water",
            "WaterQuasiSteady",
            "Air",
            "AirSubsonic",
            "Coast",
        ];
        let phase = NAMES
            .get(usize::from(self.label))
            .copied()
            .unwrap_or(match self.phase {
                Phase::Waiting => "Waiting",
                Phase::Water => "Water",
                Phase::Air => "Air",
                Phase::Coast => "Coast",
            });
        let mut s = serializer.serialize_struct("StageSample", 4)?;
        s.serialize_field("phase", phase)?;
        s.serialize_field("pressure_pa", &self.pressure_pa)?;
        s.serialize_field("water_volume_m3", &self.water_volume_m3)?;
        s.serialize_field("air_volume_m3", &self.air_volume_m3)?;
        s.end()
    }
}

/// The time series of one body.
///
/// Every sample has one slot per stage of the rocket: `None` where that stage is not part
/// of this body at that instant (it has been dropped, or it belongs to another branch).
/// It serializes as `{name, stage_count, samples: [{time_s, ..., stages: [..]}]}`.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchRecord {
    /// The branch's name: `"main"` for the body that carries the top stage,
    /// `"spent-stage-N"` for stage N after it was dropped.
    pub name: String,
    /// Number of stages of the rocket (slots per sample).
    pub stage_count: usize,
    samples: Vec<Sample>,
    stages: Vec<Option<StageSample>>,
}

impl BranchRecord {
    pub(crate) fn new(name: String, stage_count: usize) -> Self {
        Self {
            name,
            stage_count,
            samples: Vec::new(),
            stages: Vec::new(),
        }
    }

    pub(crate) fn push(
        &mut self,
        sample: Sample,
        stages: impl Iterator<Item = Option<StageSample>>,
    ) {
        self.samples.push(sample);
        let before = self.stages.len();
        self.stages.extend(stages.take(self.stage_count));
        self.stages.resize(before + self.stage_count, None);
    }

    /// The samples, in time order.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Stage `stage` (0-based) at sample `index`, if it is part of the body then.
    pub fn stage(&self, index: usize, stage: usize) -> Option<&StageSample> {
        if stage >= self.stage_count {
            return None;
        }
        self.stages
            .get(index * self.stage_count + stage)
            .and_then(Option::as_ref)
    }

    /// Every stage slot (one per stage of the rocket) at sample `index`.
    pub fn stages_at(&self, index: usize) -> &[Option<StageSample>] {
        let start = (index * self.stage_count).min(self.stages.len());
        let end = (start + self.stage_count).min(self.stages.len());
        &self.stages[start..end]
    }
}

impl Serialize for BranchRecord {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;

        #[derive(Serialize)]
        struct Row<'a> {
            #[serde(flatten)]
            sample: &'a Sample,
            stages: &'a [Option<StageSample>],
        }
        struct Rows<'a>(&'a BranchRecord);
        impl Serialize for Rows<'_> {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.collect_seq(self.0.samples.iter().enumerate().map(|(i, sample)| Row {
                    sample,
                    stages: self.0.stages_at(i),
                }))
            }
        }
        let mut s = serializer.serialize_struct("BranchRecord", 3)?;
        s.serialize_field("name", &self.name)?;
        s.serialize_field("stage_count", &self.stage_count)?;
        s.serialize_field("samples", &Rows(self))?;
        s.end()
    }
}

/// Every branch's time series: the main body (the upper stage after separation) first,
/// then each spent stage in the order it was dropped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightRecord {
    /// The branches.
    pub branches: Vec<BranchRecord>,
}
