//! The parachutes' sequence on a branch: what lift-off, the apogee, a height and a
//! separation trigger ([`trigger`], [`lift_off`]), the deployments and openings whose
//! instants have come ([`tick`]) with their events and warnings, and the canopies that
//! never deployed ([`warn_undeployed`]). The canopies themselves are in `flight::canopy`.

use super::branch::{Branch, Tally};
use super::canopy::{self, Canopy};
use super::motion::Motion;
use super::summary::WarningKind;
use super::{EventKind, Phase};
use crate::models::state::HEIGHT;
use crate::vehicle::Deploy;

/// Lift-off of `b` at its time: the event, and the canopies that deploy at a time after
/// it triggered.
pub(super) fn lift_off<R>(b: &mut Branch<R>, tally: &mut Tally) {
    b.event(EventKind::LiftOff, None);
    let t = b.t;
    for c in &mut b.canopies {
        if let Deploy::Time { time_s } = c.chute.deploy() {
            c.trigger(t + time_s);
        }
    }
    tick(b, tally);
}

/// Deploys and opens the canopies of `b` whose instants have come, with their events
/// and warnings.
pub(super) fn tick<R>(b: &mut Branch<R>, tally: &mut Tally) {
    for i in 0..b.canopies.len() {
        let c = b.canopies[i];
        if let (false, Some(at)) = (c.deployed, c.deploy_at) {
            if canopy::reached(at, b.t) {
                b.canopies[i].deployed = true;
                b.event(EventKind::ParachuteDeployed, Some(c.stage));
                let speed = super::branch::speed(&b.y);
                if let Some(max) = c.chute.max_deploy_speed().filter(|&m| speed > m) {
                    tally.warn(
                        WarningKind::FastDeployment,
                        format!(
                            "{}: stage {}'s parachute deployed at {speed:.1} m/s, faster \
                            than its max_deploy_speed of {max} m/s (t = {:.3} s, height \
                            {:.2} m): a later delay or another rule deploys it slower",
                            b.name,
                            c.stage + 1,
                            b.t,
                            b.y[HEIGHT]
                        ),
                    );
                }
                if matches!(b.phase, Phase::Water | Phase::Air) || b.motion == Motion::LaunchTube {
                    tally.warn(
                        WarningKind::DeploymentWhileFiring,
                        format!(
                            "{}: stage {}'s parachute deployed at t = {:.3} s while stage {} \
                            was still firing ({}): a canopy out in the jet's flight path \
                            drags against the thrust; deploy it later (a delay, or at \
                            apogee)",
                            b.name,
                            c.stage + 1,
                            b.t,
                            b.active + 1,
                            b.phase.as_str()
                        ),
                    );
                }
            }
        }
        let c = b.canopies[i];
        if let (true, false, Some(at)) = (c.deployed, c.open, c.open_at()) {
            if canopy::reached(at, b.t) {
                b.canopies[i].open = true;
                b.event(EventKind::ParachuteOpen, Some(c.stage));
            }
        }
    }
}

/// Warns of every canopy of `b` that never deployed before the branch ended, with why.
pub(super) fn warn_undeployed<R>(b: &Branch<R>, tally: &mut Tally) {
    for c in b.canopies.iter().filter(|c| !c.deployed) {
        let why = match (c.deploy_at, c.chute.deploy()) {
            (Some(at), _) => format!("it was to deploy at t = {at:.3} s"),
            (None, Deploy::Height { height_m }) => format!(
                "its deployment height of {height_m} m is above the highest point, {:.2} m",
                b.apogee.0
            ),
            (None, Deploy::Separation) => "the stage never separated".to_string(),
            (None, rule) => format!("its rule `{}` never came", rule.as_str()),
        };
        tally.warn(
            WarningKind::ParachuteNotDeployed,
            format!(
                "{}: stage {}'s parachute never deployed before the branch ended at t = \
                {:.3} s: {why}",
                b.name,
                c.stage + 1,
                b.t
            ),
        );
    }
}

/// Triggers at the time of `b` the canopies of `b` for which `rule` holds.
pub(super) fn trigger<R>(b: &mut Branch<R>, rule: impl Fn(&Canopy) -> bool) {
    let t = b.t;
    for c in b.canopies.iter_mut().filter(|c| rule(c)) {
        c.trigger(t);
    }
}
