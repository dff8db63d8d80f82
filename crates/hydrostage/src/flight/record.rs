//! The flight record: time series, one branch per body.

use serde::Serialize;

use super::Phase;

/// The body as a whole at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub time_s: f64,
    /// Height above the pad, m.
    pub height_m: f64,
    /// Velocity, m/s (up is +).
    pub velocity_m_s: f64,
    /// Acceleration, m/s² (up is +).
    pub acceleration_m_s2: f64,
    /// Mass of the body, kg.
    pub mass_kg: f64,
    /// Thrust, N (up is +).
    pub thrust_n: f64,
    /// Drag, N (positive when it acts downward).
    pub drag_n: f64,
    /// Outlet velocity of the jet relative to the rocket, m/s.
    pub jet_velocity_m_s: f64,
    /// Mass flow out of the nozzle, kg/s.
    pub mass_flow_kg_s: f64,
    /// The firing (lowest) stage of the body, numbered from 1.
    pub firing_stage: usize,
}

/// One stage at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StageSample {
    /// What the stage is doing.
    pub phase: Phase,
    /// Absolute air pressure, Pa.
    pub pressure_pa: f64,
    /// Water left, m³.
    pub water_volume_m3: f64,
    /// Air volume as the model tracks it, m³.
    pub air_volume_m3: f64,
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
