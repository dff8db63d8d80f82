//! The flight driver: phases, the pad, staging and branches, for any model and integrator.

use std::collections::VecDeque;

use super::branch::{speed, spent_branch_name, Branch, Launch, Tally, MAIN_BRANCH};
use super::canopy::{self, Canopy};
use super::coast::{self, Watches};
use super::deploy;
use super::frame::{with_tank, Frame};
use super::motion::Motion;
use super::record::{BranchRecord, FlightRecord, StageSample};
use super::recorder::{Recorder, Records};
use super::summary::{
    BranchSummary, FlightSummary, Point, Separation, WarningKind, MAX_RAIL_EXIT_ANGLE,
    MIN_PHASE_STEPS, MIN_RAIL_EXIT_SPEED,
};
use super::system::{PhaseSystem, Watch};
use super::tube::TubeGas;
use super::window::{WindowMax, ACCELEROMETER_WINDOW};
use super::{EventKind, IntegratorKind, Phase, SimulationSettings};
use crate::error::SimulationError;
use crate::models::state::{compose, tank_of, HEIGHT, VELOCITY, VX, VY, X, Y};
use crate::models::{End, Model, PhaseEnd, Segment};
use crate::ode::{Dynamics, Integrator, Span, Stop, MAX_EVENTS};
use crate::physics::ballistic::Ballistic;
use crate::physics::wind::bearing_deg;
use crate::vehicle::{envelope, Deploy, Environment, Rocket};

/// Everything one run needs.
struct Driver<'a, M: Model, I> {
    model: &'a M,
    integrator: I,
    rocket: &'a Rocket,
    env: &'a Environment,
    t_max: f64,
    max_steps: u64,
    /// The fixed step, s, of a fixed-step run (`None`: adaptive).
    fixed_step: Option<f64>,
    /// Whether coasts are flown in closed form where the model allows it.
    analytic_coast: bool,
    /// `(rtol / the model's default)^(1/5)`, the factor of the model's first steps, in
    /// adaptive runs (the fixed-step Euler takes no first step).
    first_step_scale: Option<f64>,
    /// What the record needs, among it each stage's tank at launch.
    records: Records<'a, M>,
    /// What the model prepares for each stage when it fires ([`Model::prepare`]), worked
    /// out once per flight.
    prepared: Vec<M::Prepared>,
}

/// Runs a flight with `model` and `integrator`. The caller has validated the inputs.
pub(crate) fn fly<M: Model, I: Integrator>(
    model: &M,
    integrator: I,
    rocket: &Rocket,
    env: &Environment,
    settings: &SimulationSettings,
    record: bool,
    stand: bool,
) -> Result<(FlightSummary, Option<FlightRecord>), SimulationError> {
    // With a launch tube, the first stage fires at the pressure the tube leaves it.
    let tube = rocket
        .launcher()
        .active_tube()
        .map(|t| TubeGas::new(t, &rocket.stages()[0], env, model.gas_exponent(env)));
    let first_fired = tube.map(|g| g.fired(&rocket.stages()[0], env));
    let fired = |i: usize| match (&first_fired, i) {
        (Some((s, e)), 0) => (s, e),
        _ => (&rocket.stages()[i], env),
    };
    let launch = (0..rocket.stages().len())
        .map(|i| {
            let (s, env) = fired(i);
            let tank = model.initial_tank(s, env);
            let waiting = model.regime(Phase::Waiting);
            let v = model.tank_view(waiting, s, env, &tank);
            Launch {
                tank,
                waiting: StageSample {
                    phase: Phase::Waiting,
                    label: label_code(model, Phase::Waiting, waiting),
                    pressure_pa: v.pressure,
                    water_volume_m3: v.water_volume,
                    air_volume_m3: v.air_volume,
                },
            }
        })
        .collect();
    let driver = Driver {
        model,
        integrator,
        rocket,
        env,
        t_max: settings.t_max,
        max_steps: settings.max_steps,
        fixed_step: (settings.integrator == IntegratorKind::Euler).then_some(settings.dt),
        // Adaptive runs only: the paper's Euler procedure steps its coast.
        analytic_coast: settings.analytic_coast && settings.integrator == IntegratorKind::Dopri5,
        first_step_scale: (settings.integrator == IntegratorKind::Dopri5).then(|| {
            (settings.tolerances().0 / SimulationSettings::default_tolerance(settings.model))
                .powf(0.2)
        }),
        records: Records {
            model,
            rocket,
            env,
            launch,
            output_interval: settings.output_interval,
            fixed_step: (settings.integrator == IntegratorKind::Euler).then_some(settings.dt),
            tube,
            first: first_fired.clone(),
            frame: if stand {
                Frame::stand(env)
            } else {
                Frame::new(rocket.launcher(), env)
            },
        },
        prepared: (0..rocket.stages().len())
            .map(|i| {
                let (s, env) = fired(i);
                model.prepare(s, env)
            })
            .collect(),
    };
    let mut tally = Tally::default();
    let n = rocket.stages().len();
    let tank = driver.records.launch[0].tank;
    let name = MAIN_BRANCH.to_string();
    let phase = model.firing_phase(driver.records.stage(0), driver.records.env(0), &tank);
    let main = Branch {
        record: record.then(|| BranchRecord::new(name.clone(), n)),
        name,
        first: 0,
        active: 0,
        end: n,
        t: 0.0,
        y: driver.records.frame.at_rest(&compose(0.0, 0.0, &tank)),
        phase,
        regime: model.regime(phase),
        label: label_code(model, phase, model.regime(phase)),
        phase_steps: 0,
        motion: if stand { Motion::Stand } else { Motion::Pad },
        canopies: rocket
            .stages()
            .iter()
            .enumerate()
            .filter_map(|(i, s)| Some(Canopy::new(i, *s.parachute()?)))
            .collect(),
        // Lift-off, each stage's water, air and separation, apogee, landing.
        events: Vec::with_capacity(3 + 3 * n),
        apogee: (0.0, 0.0),
        max_velocity: 0.0,
        max_speed: 0.0,
        max_acceleration: f64::NEG_INFINITY,
        window: WindowMax::new(
            ACCELEROMETER_WINDOW,
            settings.integrator == IntegratorKind::Dopri5,
        ),
        unstable: None,
        warned_no_separation: false,
        step_hint: None,
    };
    let mut queue = VecDeque::from([main]);
    let mut summaries = Vec::new();
    let mut records = Vec::new();
    let mut is_main = true;
    while let Some(branch) = queue.pop_front() {
        let (summary, rec) = driver.fly_branch(branch, is_main, &mut queue, &mut tally, record)?;
        summaries.push(summary);
        records.extend(rec);
        is_main = false;
    }
    let main = &summaries[0];
    let burnout = main
        .events
        .iter()
        .rev()
        .find(|e| e.kind == EventKind::AirDepleted)
        .map(|e| Point {
            time_s: e.time_s,
            height_m: e.height_m,
            velocity_m_s: e.velocity_m_s,
        });
    let summary = FlightSummary {
        rocket: rocket.name().to_string(),
        apogee_m: main.apogee_m,
        apogee_time_s: main.apogee_time_s,
        max_velocity_m_s: main.max_velocity_m_s,
        max_acceleration_m_s2: main.max_acceleration_m_s2,
        max_acceleration_1ms_m_s2: main.max_acceleration_1ms_m_s2,
        burnout,
        rail_exit_speed_m_s: main
            .events
            .iter()
            .find(|e| e.kind == EventKind::RailExit)
            .map(|e| e.speed_m_s),
        separations: tally.separations,
        flight_time_s: main.end_time_s,
        warnings: tally.warnings,
        branches: summaries,
        stats: tally.stats,
    };
    Ok((
        summary,
        record.then_some(FlightRecord { branches: records }),
    ))
}

impl<M: Model, I: Integrator> Driver<'_, M, I> {
    fn segment(&self, b: &Branch<M::Regime>) -> Segment<'_, M::Prepared> {
        let payload_mass = (b.active + 1..b.end)
            .map(|j| {
                self.model.carried_mass(
                    self.records.stage(j),
                    self.records.env(j),
                    &self.records.launch[j].tank,
                )
            })
            .sum();
        Segment {
            stage: self.records.stage(b.active),
            env: self.records.env(b.active),
            payload_mass,
            prepared: &self.prepared[b.active],
        }
    }

    /// The frozen stage above and the valve's DP, while the body carries one.
    fn above(&self, b: &Branch<M::Regime>) -> Option<(f64, f64)> {
        (b.active + 1 < b.end).then(|| {
            (
                self.records.launch[b.active + 1].waiting.pressure_pa,
                self.rocket.valves()[b.active].pressure_difference(),
            )
        })
    }

    fn pressure(&self, b: &Branch<M::Regime>) -> f64 {
        if let (Some(tube), true) = (&self.records.tube, self.records.before_tube_exit(b)) {
            return tube.pressure(self.records.frame.along(&b.y));
        }
        self.model
            .tank_view(
                b.regime,
                self.records.stage(b.active),
                self.records.env(b.active),
                &tank_of(&b.y),
            )
            .pressure
    }

    /// Drops the firing stage of `b`: it flies on as a new branch, and the body goes on
    /// with the next stage firing from its launch tank.
    fn separate(
        &self,
        b: &mut Branch<M::Regime>,
        queue: &mut VecDeque<Branch<M::Regime>>,
        tally: &mut Tally,
        record: bool,
    ) {
        let lower = b.active;
        let (p_up, _) = self.above(b).unwrap_or((f64::NAN, 0.0));
        let p_low = self.pressure(b);
        tally.separations.push(Separation {
            lower_stage: lower + 1,
            time_s: b.t,
            height_m: b.y[HEIGHT],
            velocity_m_s: b.y[VELOCITY],
            lower_pressure_pa: p_low,
            upper_pressure_pa: p_up,
        });
        b.event(EventKind::Separation, Some(lower));
        let name = spent_branch_name(lower + 1);
        let mut spent = Branch {
            record: record.then(|| BranchRecord::new(name.clone(), self.rocket.stages().len())),
            name,
            first: lower,
            active: lower,
            end: lower + 1,
            t: b.t,
            y: b.y,
            phase: b.phase,
            regime: b.regime,
            label: b.label,
            phase_steps: b.phase_steps,
            motion: b.motion,
            canopies: b
                .canopies
                .iter()
                .filter(|c| c.stage == lower)
                .copied()
                .collect(),
            // Separation, the air's end, apogee, landing.
            events: Vec::with_capacity(4),
            apogee: (b.y[HEIGHT], b.t),
            max_velocity: b.y[VELOCITY],
            max_speed: b.y[VELOCITY].abs(),
            max_acceleration: f64::NEG_INFINITY,
            window: WindowMax::new(ACCELEROMETER_WINDOW, self.fixed_step.is_none()),
            unstable: None,
            warned_no_separation: false,
            step_hint: b.step_hint,
        };
        spent.event(EventKind::Separation, Some(lower));
        b.canopies.retain(|c| c.stage != lower);
        // The spent stage's canopy deploys as it drops away; the top stage's as it leaves.
        let top = self.rocket.stages().len() - 1;
        deploy::trigger(&mut spent, |c| {
            c.stage == lower && c.chute.deploy() == Deploy::Separation
        });
        deploy::trigger(b, |c| {
            c.stage == lower + 1 && c.stage == top && c.chute.deploy() == Deploy::Separation
        });
        if b.motion == Motion::LaunchTube {
            // The first stage stays on the tube; the stack above flies off it.
            tally.warn(
                WarningKind::SeparationOnLaunchTube,
                format!(
                    "the check valve parted stages {} and {} at t = {:.4} s while stage {} was \
                    still on the launch tube ({:.3} m up it): the upper stage left the tube, \
                    stage {} slides on up it; a larger pressure_difference keeps the stack \
                    together",
                    lower + 1,
                    lower + 2,
                    b.t,
                    lower + 1,
                    b.y[HEIGHT],
                    lower + 1
                ),
            );
            b.motion = Motion::Free;
        }
        deploy::tick(&mut spent, tally);
        queue.push_back(spent);
        b.active += 1;
        b.step_hint = None;
        let tank = self.records.launch[b.active].tank;
        b.y = with_tank(&b.y, &tank);
        b.phase = self.model.firing_phase(
            self.records.stage(b.active),
            self.records.env(b.active),
            &tank,
        );
        b.regime = self.model.regime(b.phase);
        b.label = label_code(self.model, b.phase, b.regime);
        deploy::tick(b, tally);
    }

    /// Flies one branch to its end; separations queue new branches.
    fn fly_branch(
        &self,
        mut b: Branch<M::Regime>,
        is_main: bool,
        queue: &mut VecDeque<Branch<M::Regime>>,
        tally: &mut Tally,
        record: bool,
    ) -> Result<(BranchSummary, Option<BranchRecord>), SimulationError> {
        loop {
            // Conditions that already hold when a phase begins take effect at once (on
            // the launch tube no water flows: the phase's ends wait for the tube's exit).
            let seg = self.segment(&b);
            if let Some(&end) = self
                .model
                .ends(b.regime)
                .iter()
                .filter(|_| b.motion != Motion::LaunchTube)
                .find(|&&end| {
                    let v = self.records.frame.view(b.motion, &b.y);
                    Frame::along_axis(&seg, &v, |seg| {
                        self.model.end_value_at(end, b.regime, seg, &v.y)
                    }) >= 0.0
                })
            {
                self.end(&mut b, end);
                b.step_hint = None;
                continue;
            }
            if let Some((p_up, dp)) = self.above(&b) {
                let p = self.pressure(&b);
                if p_up - p >= dp {
                    self.separate(&mut b, queue, tally, record);
                    continue;
                }
                if b.phase == Phase::Coast && !b.warned_no_separation {
                    b.warned_no_separation = true;
                    if is_main {
                        tally.warn(
                            WarningKind::NoSeparation,
                            format!(
                                "stages {} and {} never separated: stage {} ended its thrust at \
                                 {:.0} Pa with stage {} at {:.0} Pa, a difference of {:.0} Pa, \
                                 short of the valve's DP of {:.0} Pa; the stack coasts with both \
                                 stages' water",
                                b.active + 1,
                                b.active + 2,
                                b.active + 1,
                                p,
                                b.active + 2,
                                p_up,
                                p_up - p,
                                dp
                            ),
                        );
                    }
                }
            }
            // On the stand the test is over once the stage is spent.
            if b.motion == Motion::Stand && b.phase == Phase::Coast {
                return self.finish(b, false, tally);
            }
            let seg = self.segment(&b);
            if let (Motion::Pad, Some(tube), 0) = (b.motion, &self.records.tube, b.active) {
                // On a launch tube the nozzle is sealed round it: the tube's gas alone lifts
                // the rocket, and nothing flows until it leaves the tube.
                let e = self
                    .model
                    .evaluate(&seg, self.model.regime(Phase::Coast), &b.y);
                if tube.force(0.0) > e.mass * self.env.gravity * self.records.frame.rail[2] {
                    b.motion = Motion::LaunchTube;
                    b.label = StageSample::label_code("launch-tube");
                    deploy::lift_off(&mut b, tally);
                } else {
                    if is_main {
                        tally.warn(
                            WarningKind::NoLiftOff,
                            format!(
                                "the rocket never lifted off its launch tube: the tube's force \
                                of {:.2} N ((P − P_a) × tube_outer_area) is less than the \
                                rocket's weight of {:.2} N",
                                tube.force(0.0),
                                e.mass * self.env.gravity * self.records.frame.rail[2]
                            ),
                        );
                    }
                    return self.finish(b, false, tally);
                }
            }
            if b.motion == Motion::Pad {
                let v = self.records.frame.view(b.motion, &b.y);
                let (e, net) = Frame::along_axis(&seg, &v, |seg| {
                    let e = self.model.evaluate(seg, b.regime, &v.y);
                    (
                        e,
                        e.dy[VELOCITY] - self.model.unfelt_on_pad(seg, b.regime, &v.y),
                    )
                });
                if net > 0.0 {
                    self.leave_pad(&mut b, is_main, tally);
                } else if b.phase == Phase::Coast {
                    if is_main {
                        tally.warn(
                            WarningKind::NoLiftOff,
                            format!(
                                "the rocket never lifted off: its thrust never exceeded its \
                                 weight of {:.2} N (mass {:.3} kg)",
                                e.mass * self.env.gravity,
                                e.mass
                            ),
                        );
                    }
                    return self.finish(b, false, tally);
                }
            }
            // On a guide the axis is the rail's for the whole phase: the models see gravity's
            // share along it from an environment made here once, which spares
            // `Frame::along_axis` a copy at every evaluation.
            let axial;
            let seg = match self.records.frame.guided_gravity(b.motion) {
                Some(g) if g != seg.env.gravity => {
                    axial = Environment {
                        gravity: g,
                        ..*seg.env
                    };
                    Segment { env: &axial, ..seg }
                }
                _ => seg,
            };
            let sys = self.system(&b, seg);
            let budget = self.max_steps.saturating_sub(tally.stats.steps);
            let span = Span {
                t0: b.t,
                y0: b.y,
                t_end: self.t_max,
                max_steps: budget,
                // The step the last phase ended with, where the dynamics carry over;
                // otherwise the model's, where it knows the new phase's time scale.
                step_hint: b.step_hint.or_else(|| {
                    let scale = self.first_step_scale?;
                    let h = self.model.first_step(&sys.seg, b.regime, &tank_of(&b.y))?;
                    Some(h * scale)
                }),
            };
            let coast = self.ballistic(&b, &sys);
            let spacing = b.record.is_some().then_some(coast::SAMPLE_SPACING);
            let mut recorder = Recorder {
                records: &self.records,
                branch: &mut b,
                first: true,
            };
            let steps_before = tally.stats.steps;
            let stop = match coast {
                Some((coast, watches)) => {
                    tally.stats.analytic_phases += 1;
                    coast::integrate(
                        &sys,
                        &coast,
                        watches,
                        span,
                        spacing,
                        &mut tally.stats,
                        &mut recorder,
                    )
                }
                None => self
                    .integrator
                    .integrate(&sys, span, &mut tally.stats, &mut recorder),
            };
            b.phase_steps += tally.stats.steps - steps_before;
            if let (Some((time_s, time_scale_s)), Some(dt)) = (b.unstable, self.fixed_step) {
                return Err(SimulationError::UnstableStep {
                    dt,
                    time_s,
                    time_scale_s,
                });
            }
            match stop {
                Stop::StepLimit { t } => {
                    return Err(SimulationError::StepLimit {
                        max_steps: self.max_steps,
                        time_s: t,
                    })
                }
                Stop::NonFinite { t } => {
                    // A fixed step that a firing phase barely resolves can empty a tank past
                    // zero in one step: that is the step's fault, and says so.
                    return Err(match self.fixed_step {
                        Some(dt)
                            if b.phase_steps < MIN_PHASE_STEPS
                                && matches!(b.phase, Phase::Water | Phase::Air) =>
                        {
                            SimulationError::CoarseStep {
                                dt,
                                time_s: t,
                                stage: b.active + 1,
                                phase: b.phase.as_str(),
                                steps: b.phase_steps,
                            }
                        }
                        _ => SimulationError::NonFinite { time_s: t },
                    });
                }
                Stop::StepSizeUnderflow { t } => {
                    return Err(SimulationError::StepSizeUnderflow { time_s: t })
                }
                Stop::End { t, y } => {
                    b.window.arrive(t, y[VELOCITY], sys.rate(t, &y)[VELOCITY]);
                    b.t = t;
                    b.y = y;
                    if b.motion == Motion::Stand {
                        tally.warn(
                            WarningKind::HitTimeLimit,
                            format!(
                                "the stage was still firing on the stand at t_max = {} s; raise \
                                 simulation.t_max",
                                self.t_max
                            ),
                        );
                    } else if b.motion == Motion::Pad {
                        if is_main {
                            tally.warn(
                                WarningKind::NoLiftOff,
                                format!(
                                    "the rocket had not lifted off by t_max = {} s: its thrust \
                                     never exceeded its weight",
                                    self.t_max
                                ),
                            );
                        }
                        tally.warn(
                            WarningKind::HitTimeLimit,
                            format!(
                                "{} was still on the pad, firing, at t_max = {} s; raise \
                                 simulation.t_max",
                                b.name, self.t_max
                            ),
                        );
                    } else {
                        tally.warn(
                            WarningKind::HitTimeLimit,
                            format!(
                                "{} was still in the air at t_max = {} s (height {:.2} m); \
                                 raise simulation.t_max",
                                b.name, self.t_max, y[HEIGHT]
                            ),
                        );
                    }
                    return self.finish(b, false, tally);
                }
                Stop::Event {
                    t,
                    y,
                    fired,
                    step_hint,
                } => {
                    // The slope the phase arrives with, before the next phase's forces.
                    b.window.arrive(t, y[VELOCITY], sys.rate(t, &y)[VELOCITY]);
                    b.t = t;
                    b.y = y;
                    if b.motion == Motion::Pad {
                        // The pad holds the rocket at rest (S = V = 0) until lift-off; an
                        // adaptive step's trial stages, some with the thrust just above the
                        // weight, may have moved it by a hair before another event (a
                        // separation on the pad) stopped the step.
                        b.y = self.records.frame.at_rest(&b.y);
                    }
                    // The proposed step carries over while the dynamics do (an apogee, a
                    // separation for the spent stage, the end of the rail); a new phase
                    // estimates its own.
                    b.step_hint = step_hint.is_finite().then_some(step_hint);
                    let mut phase_ended = false;
                    for i in 0..sys.n_watches {
                        if !fired.contains(i) {
                            continue;
                        }
                        match sys.watches[i] {
                            Watch::End(end) => {
                                if phase_ended {
                                    continue; // the next phase checks its own ends
                                }
                                phase_ended = true;
                                b.step_hint = None;
                                if matches!(end, End::Phase(_)) {
                                    self.check_resolved(&b, tally);
                                }
                                self.end(&mut b, end);
                            }
                            Watch::LiftOff => {
                                if phase_ended {
                                    // Its function used the forces of the phase that just
                                    // ended; the next phase checks lift-off with its own.
                                    continue;
                                }
                                // The pad held the rocket at rest until this instant; an
                                // adaptive step's trial stages past it may have moved it
                                // by a hair.
                                b.y = self.records.frame.at_rest(&b.y);
                                self.leave_pad(&mut b, is_main, tally);
                            }
                            // Checked at the start of the next phase, after any clamp.
                            Watch::Separation => {}
                            Watch::TubeExit => {
                                b.motion = Motion::Free;
                                b.step_hint = None;
                                b.label = label_code(self.model, b.phase, b.regime);
                                let p = self.records.tube.map(|t| t.pressure(t.length));
                                b.event(EventKind::LaunchTubeExit, None);
                                if let Some(e) = b.events.last_mut() {
                                    e.pressure_pa = p;
                                }
                                if self.records.frame.rail_length > 0.0 {
                                    if self.records.frame.along(&b.y)
                                        < self.records.frame.rail_length
                                    {
                                        b.motion = Motion::Rail;
                                    } else {
                                        self.leave_rail(&mut b, is_main, tally);
                                    }
                                }
                            }
                            Watch::RailExit => {
                                self.leave_rail(&mut b, is_main, tally);
                            }
                            Watch::Apogee if b.motion == Motion::LaunchTube => {
                                // The tube's gas ran out of push before the tube did: the
                                // rocket slides back onto the pad, sealed.
                                b.event(EventKind::Apogee, None);
                                if is_main {
                                    tally.warn(
                                        WarningKind::NoLiftOff,
                                        format!(
                                            "the rocket stopped {:.3} m up its launch tube of \
                                            {} m: the tube's gas cannot lift it off the tube",
                                            self.records.frame.along(&b.y),
                                            self.records.tube.map_or(0.0, |t| t.length)
                                        ),
                                    );
                                }
                                return self.finish(b, false, tally);
                            }
                            Watch::Apogee => {
                                b.event(EventKind::Apogee, None);
                                deploy::trigger(&mut b, |c| c.chute.deploy() == Deploy::Apogee);
                                deploy::tick(&mut b, tally);
                            }
                            Watch::Timer(_) => deploy::tick(&mut b, tally),
                            Watch::Height(_) => {
                                let h = b.y[HEIGHT];
                                deploy::trigger(&mut b, |c| {
                                    c.waiting_height().is_some_and(|w| canopy::reached(h, w))
                                });
                                deploy::tick(&mut b, tally);
                            }
                            Watch::Landing => {
                                b.y[HEIGHT] = 0.0;
                                b.event(EventKind::Landing, None);
                                return self.finish(b, true, tally);
                            }
                        }
                    }
                }
            }
        }
    }

    /// `b` lifts off the pad: onto the rail if there is one, else free. Without a rail a
    /// launch off the vertical or in wind is warned: the body leaves the pad at rest and
    /// its axis swings at once into the air's flow.
    fn leave_pad(&self, b: &mut Branch<M::Regime>, is_main: bool, tally: &mut Tally) {
        let frame = &self.records.frame;
        if frame.rail_length > 0.0 {
            b.motion = Motion::Rail;
        } else {
            b.motion = Motion::Free;
            if is_main && !(frame.rail == [0.0, 0.0, 1.0] && frame.calm) {
                tally.warn(
                    WarningKind::LowRailExitSpeed,
                    "the launcher has no rail (launcher.rail_length = 0) for a launch off the \
                     vertical or in wind: the rocket leaves the pad at rest and turns at once \
                     into the air's flow; give launcher.rail_length"
                        .to_string(),
                );
            }
        }
        deploy::lift_off(b, tally);
    }

    /// `b` leaves the rail's end: the event, and the warnings of a launch too slow for the
    /// fins (below [`MIN_RAIL_EXIT_SPEED`]) or with the air's flow too far off the rail
    /// (more than [`MAX_RAIL_EXIT_ANGLE`]).
    fn leave_rail(&self, b: &mut Branch<M::Regime>, is_main: bool, tally: &mut Tally) {
        b.motion = Motion::Free;
        b.event(EventKind::RailExit, None);
        if !is_main {
            return;
        }
        let frame = &self.records.frame;
        let speed = speed(&b.y);
        let [we, wn] = frame.air_at(b.y[HEIGHT]);
        let rel = [b.y[VX] - we, b.y[VY] - wn, b.y[VELOCITY]];
        let air_speed = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
        let r = frame.rail;
        let along = (rel[0] * r[0] + rel[1] * r[1] + rel[2] * r[2]) / air_speed;
        let angle = along.clamp(-1.0, 1.0).acos();
        if speed < MIN_RAIL_EXIT_SPEED {
            tally.warn(
                WarningKind::LowRailExitSpeed,
                format!(
                    "the rocket left its {} m rail at {speed:.1} m/s, below the {} m/s a \
                     fin-stabilised rocket needs to hold into the air's flow: a longer rail \
                     or more pressure",
                    frame.rail_length, MIN_RAIL_EXIT_SPEED
                ),
            );
        } else if angle > MAX_RAIL_EXIT_ANGLE {
            tally.warn(
                WarningKind::LowRailExitSpeed,
                format!(
                    "the rocket left its rail at {speed:.1} m/s with the air's flow {:.1}° \
                     off the rail (more than {:.1}°: the wind is over a fifth of its speed): \
                     it turns sharply into the wind; a longer rail or more pressure",
                    angle.to_degrees(),
                    MAX_RAIL_EXIT_ANGLE.to_degrees()
                ),
            );
        }
    }

    /// Warns (once a run) when a fixed-step run ends the firing phase of `b` after fewer
    /// than [`MIN_PHASE_STEPS`] steps: the step is too coarse for the flight.
    fn check_resolved(&self, b: &Branch<M::Regime>, tally: &mut Tally) {
        let Some(dt) = self.fixed_step else {
            return;
        };
        if b.phase_steps >= MIN_PHASE_STEPS
            || !matches!(b.phase, Phase::Water | Phase::Air)
            || tally
                .warnings
                .iter()
                .any(|w| w.kind == WarningKind::CoarseStep)
        {
            return;
        }
        tally.warn(
            WarningKind::CoarseStep,
            format!(
                "simulation.dt = {dt} s is too coarse for this flight: stage {}'s {} phase \
                 ended after {} step(s), fewer than {MIN_PHASE_STEPS}, so the result is not to \
                 be trusted; lower simulation.dt (the paper's 0.0005 s) or use the dopri5 \
                 integrator",
                b.active + 1,
                b.phase.as_str(),
                b.phase_steps
            ),
        );
    }

    /// Ends the firing stage's regime of `b` with `end`: the model leaves the tank as the
    /// end does; a phase's end is an event and moves the stage to its next phase, a change
    /// of form within the phase is neither.
    fn end(&self, b: &mut Branch<M::Regime>, end: End<M::Regime>) {
        let (stage, env) = (self.records.stage(b.active), self.records.env(b.active));
        let mut tank = tank_of(&b.y);
        match end {
            End::Phase(e) => {
                b.event(kind_of(e), Some(b.active));
                b.phase_steps = 0;
                b.phase = e.next();
                b.regime = self.model.regime(b.phase);
            }
            End::Regime(r) => b.regime = r,
        }
        b.label = label_code(self.model, b.phase, b.regime);
        self.model.end(end, stage, env, &mut tank);
        b.y = with_tank(&b.y, &tank);
    }

    fn system<'s>(
        &'s self,
        b: &Branch<M::Regime>,
        seg: Segment<'s, M::Prepared>,
    ) -> PhaseSystem<'s, M> {
        let mut watches = [Watch::Landing; MAX_EVENTS];
        let mut n = 0;
        let mut add = |w| {
            watches[n] = w;
            n += 1;
        };
        let on_tube = b.motion == Motion::LaunchTube;
        if !on_tube {
            for &end in self.model.ends(b.regime) {
                add(Watch::End(end));
            }
        }
        if b.motion == Motion::Pad {
            add(Watch::LiftOff);
        }
        if on_tube {
            add(Watch::TubeExit);
        }
        if b.motion == Motion::Rail {
            add(Watch::RailExit);
        }
        let above = self.above(b);
        if above.is_some() && b.phase != Phase::Coast {
            add(Watch::Separation);
        }
        if let Some(at) = canopy::next_time(&b.canopies) {
            add(Watch::Timer(at));
        }
        if let (Some(h), false) = (canopy::next_height(&b.canopies), b.motion == Motion::Pad) {
            add(Watch::Height(h));
        }
        if on_tube {
            // Armed for a rocket the tube cannot carry to its end.
            add(Watch::Apogee);
        } else if !matches!(b.motion, Motion::Pad | Motion::Stand) {
            // Armed only while rising (or at rest just after lift-off): a phase that begins
            // at a located apogee, where V is zero or just below, must not find it again.
            let v = b.y[VELOCITY];
            if v > 0.0 || (v == 0.0 && b.y[HEIGHT] == self.records.frame.pad_height) {
                add(Watch::Apogee);
            }
            add(Watch::Landing);
        }
        let mut sys = PhaseSystem {
            model: self.model,
            frame: &self.records.frame,
            seg,
            regime: b.regime,
            motion: b.motion,
            above,
            watches,
            n_watches: n,
            tube: self
                .records
                .tube
                .filter(|_| on_tube)
                .map(|t| (t, self.model.regime(Phase::Coast))),
            canopy: canopy::drag_area_line(&b.canopies, b.t),
            half_rho: 0.5 * self.env.air_density,
            coast: None,
        };
        sys.coast = self.coast_3d(b, &sys);
        sys
    }

    /// The ballistic coast of `sys` in three dimensions ([`PhaseSystem::coast`]): where
    /// `b` coasts free off the vertical or in wind, the model says its coast is ballistic,
    /// and every canopy is fully open or not deployed.
    fn coast_3d(&self, b: &Branch<M::Regime>, sys: &PhaseSystem<'_, M>) -> Option<(f64, f64)> {
        if b.phase != Phase::Coast || b.motion != Motion::Free || self.records.frame.vertical {
            return None;
        }
        let coast = self.model.ballistic_coast(&sys.seg, &b.y)?;
        let (area, growth) = sys.canopy;
        if growth != 0.0 || coast.gravity != self.records.frame.gravity {
            return None;
        }
        let mass = self.model.evaluate(&sys.seg, b.regime, &b.y).mass;
        let k = coast.k + sys.half_rho * area.max(0.0) / mass;
        (k.is_finite() && k >= 0.0 && mass > 0.0).then_some((k, mass))
    }

    /// The closed-form coast of `sys` and its watches, if this run flies coasts in closed
    /// form, `b` coasts, the model says its coast is ballistic and the phase watches only
    /// the apogee and the landing.
    fn ballistic(
        &self,
        b: &Branch<M::Regime>,
        sys: &PhaseSystem<'_, M>,
    ) -> Option<(Ballistic, Watches)> {
        // The closed form is the vertical flight's: a coast with any horizontal motion, or
        // in wind, is integrated.
        if !self.analytic_coast
            || b.phase != Phase::Coast
            || b.motion == Motion::Pad
            || !self.records.frame.calm
            || b.y[VX] != 0.0
            || b.y[VY] != 0.0
        {
            return None;
        }
        let mut coast = self.model.ballistic_coast(&sys.seg, &b.y)?;
        // A fully open canopy adds to the drag factor; an inflating one is integrated.
        let (area, growth) = sys.canopy;
        if growth != 0.0 {
            return None;
        }
        if area != 0.0 {
            coast.k += sys.half_rho * area / sys.eval(b.t, &b.y).1.mass;
        }
        if !coast.is_valid() {
            return None;
        }
        let mut watches = Watches::default();
        for (i, w) in sys.watches[..sys.n_watches].iter().enumerate() {
            match w {
                Watch::Apogee => watches.apogee = Some(i),
                Watch::Landing => watches.landing = Some(i),
                _ => return None,
            }
        }
        Some((coast, watches))
    }

    /// The summary and record of `b`, ended at its state: warns when it flew beyond the
    /// envelope's speed.
    ///
    /// # Errors
    /// [`SimulationError::NonFinite`] when a figure of the summary is not a number: the
    /// inputs are within the envelope, so that is a bug.
    fn finish(
        &self,
        mut b: Branch<M::Regime>,
        landed: bool,
        tally: &mut Tally,
    ) -> Result<(BranchSummary, Option<BranchRecord>), SimulationError> {
        // The last state is a sample too.
        let seg = self.segment(&b);
        let sys = self.system(&b, seg);
        let (dy, e) = sys.eval(b.t, &b.y);
        let (t, y) = (b.t, b.y);
        self.records.sample(&mut b, t, &y, &dy, &e);
        let max_1ms = b.window.max().unwrap_or(b.max_acceleration);
        // The instantaneous peak is at least any window's mean: an adaptive run sees it
        // only at its steps, the window between them too.
        b.max_acceleration = b.max_acceleration.max(max_1ms);
        let figures = [
            b.apogee.0,
            b.apogee.1,
            b.max_velocity,
            b.max_acceleration,
            max_1ms,
            b.t,
        ];
        if !figures.iter().all(|x| x.is_finite()) {
            return Err(SimulationError::NonFinite { time_s: b.t });
        }
        deploy::warn_undeployed(&b, tally);
        let sound = self.env.speed_of_sound();
        if b.max_speed > envelope::MAX_MACH * sound {
            tally.warn(
                WarningKind::BeyondEnvelope,
                format!(
                    "{} flew at up to {:.0} m/s, Mach {:.2} in this air (sound at {:.0} m/s): \
                     past Mach {} a body's drag rises steeply and the constant \
                     drag_coefficient no longer holds, so the figures are the model's, not a \
                     rocket's",
                    b.name,
                    b.max_speed,
                    b.max_speed / sound,
                    sound,
                    envelope::MAX_MACH
                ),
            );
        }
        let summary = BranchSummary {
            name: b.name,
            first_stage: b.first + 1,
            apogee_m: b.apogee.0,
            apogee_time_s: b.apogee.1,
            max_velocity_m_s: b.max_velocity,
            max_acceleration_m_s2: b.max_acceleration,
            max_acceleration_1ms_m_s2: max_1ms,
            landing_speed_m_s: landed.then(|| speed(&b.y)),
            landing_x_m: landed.then_some(b.y[X]),
            landing_y_m: landed.then_some(b.y[Y]),
            range_m: landed.then(|| b.y[X].hypot(b.y[Y])),
            bearing_deg: landed.then(|| bearing_deg(b.y[X], b.y[Y])),
            end_time_s: b.t,
            landed,
            events: b.events,
        };
        Ok((summary, b.record))
    }
}

/// The record's code of what a stage in `phase` and `regime` is doing.
fn label_code<M: Model>(model: &M, phase: Phase, regime: M::Regime) -> u8 {
    StageSample::label_code(model.label(regime).unwrap_or(phase.as_str()))
}

/// The event users see when a phase ends this way.
fn kind_of(end: PhaseEnd) -> EventKind {
    match end {
        PhaseEnd::WaterDepleted => EventKind::WaterDepleted,
        PhaseEnd::AirDepleted => EventKind::AirDepleted,
    }
}
