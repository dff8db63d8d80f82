//! The parachutes a body carries (`docs/models/launch-and-recovery.md`): each stage's
//! canopy, its trigger, and the drag area it adds as it inflates.
//!
//! After its trigger and delay a canopy deploys (`ParachuteDeployed`) and its drag area
//! `C_D,p A_p` grows linearly from 0 over its inflation time, to its full value
//! (`ParachuteOpen`). Both instants end a phase of the flight, so within a phase every
//! canopy is stowed, inflating or open, and the body's canopy drag area is linear in time:
//! [`drag_area_line`] gives it as `a + b t`.

use crate::vehicle::{Deploy, Parachute};

/// One stage's parachute on its body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Canopy {
    /// The stage that carries it, from 0.
    pub(super) stage: usize,
    pub(super) chute: Parachute,
    /// When it deploys (its trigger plus its delay), s, once triggered.
    pub(super) deploy_at: Option<f64>,
    pub(super) deployed: bool,
    pub(super) open: bool,
}

impl Canopy {
    pub(super) fn new(stage: usize, chute: Parachute) -> Self {
        Self {
            stage,
            chute,
            deploy_at: None,
            deployed: false,
            open: false,
        }
    }

    /// When it is fully open, s, once triggered.
    pub(super) fn open_at(&self) -> Option<f64> {
        self.deploy_at.map(|t| t + self.chute.inflation_time())
    }

    /// Triggers it at `t` (its delay runs from there), unless it was triggered already.
    pub(super) fn trigger(&mut self, t: f64) {
        if self.deploy_at.is_none() {
            self.deploy_at = Some(t + self.chute.delay());
        }
    }

    /// Whether its deployment waits for a height on the way down.
    pub(super) fn waiting_height(&self) -> Option<f64> {
        match (self.deploy_at, self.chute.deploy()) {
            (None, Deploy::Height { height_m }) => Some(height_m),
            _ => None,
        }
    }
}

/// Whether `a` is at or before `t`, up to the rounding of a located event's time.
pub(super) fn reached(a: f64, t: f64) -> bool {
    a <= t + 1e-12 * t.abs().max(1.0)
}

/// The drag area of `canopies` as `(a, b)` with `C_D A (t) = a + b t`, m² (and m²/s), for
/// the phase that starts at `t`: open canopies add their full area, inflating ones their
/// linear growth.
pub(super) fn drag_area_line(canopies: &[Canopy], t: f64) -> (f64, f64) {
    let (mut a, mut b) = (0.0, 0.0);
    for c in canopies.iter().filter(|c| c.deployed) {
        let full = c.chute.drag_area();
        let t_i = c.chute.inflation_time();
        match (c.open, c.deploy_at) {
            (false, Some(t0)) if t_i > 0.0 && !reached(t0 + t_i, t) => {
                a -= full * t0 / t_i;
                b += full / t_i;
            }
            _ => a += full,
        }
    }
    (a, b)
}

/// The next instant at which a triggered canopy deploys or opens, s.
pub(super) fn next_time(canopies: &[Canopy]) -> Option<f64> {
    canopies
        .iter()
        .filter_map(|c| match (c.deployed, c.open) {
            (false, _) => c.deploy_at,
            (true, false) => c.open_at(),
            (true, true) => None,
        })
        .reduce(f64::min)
}

/// The highest height at which a canopy waits to be triggered on the way down, m.
pub(super) fn next_height(canopies: &[Canopy]) -> Option<f64> {
    canopies
        .iter()
        .filter_map(Canopy::waiting_height)
        .reduce(f64::max)
}
