//! The flight in three dimensions as the models see it: along the body's axis.
//!
//! A body is a point mass that weathercocks (as the lab courses' models have it): its axis
//! is the launcher's rail while the pad, the launch tube or the rail guides it, and then
//! the direction of its velocity relative to the air. The models know one dimension, the
//! axis: [`Frame::view`] gives them the state along it (the height above the pad, the
//! velocity along the axis relative to the air) and the share of gravity against the axis,
//! `g (axis · ẑ)`, which both the body and the water in its bottle feel along it.
//! [`Frame::rates`] turns the model's acceleration along the axis back into three
//! dimensions:
//!
//! - guided (pad, tube, rail): `a = a_axis · axis`; the guide takes every force across it;
//! - free: `a = a_axis · axis + g_⊥`, with `g_⊥ = (g (axis · ẑ)) axis − g ẑ` the part of
//!   gravity across the axis: thrust and drag (the parachutes' too) act along the axis,
//!   which is the air-relative velocity's direction.
//!
//! The drag along the axis is that of the air speed along it (the cross-flow principle: on
//! a guide, the flow across the body loads the guide, not the axis); in free flight the
//! air-relative velocity is along the axis, so it is the drag of the whole air speed.
//!
//! A vertical launch in calm air never leaves the vertical: [`Frame::vertical`] then hands
//! the models the state as it is (signed velocity, full gravity), the one-dimensional
//! flight exactly; the general path gives the same numbers to rounding, and the tests
//! hold the two together.

use super::motion::Motion;
use crate::models::state::{HEIGHT, TANK, VELOCITY, VX, VY, X, Y};
use crate::models::Segment;
use crate::ode::StateVec;
use crate::physics::wind::{velocity_from_rad, WindProfile};
use crate::vehicle::{Environment, Launcher};

/// What turns one-dimensional models into a three-dimensional flight: gravity, the pad,
/// the rail and the wind. Built once per flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// g, m/s².
    pub(crate) gravity: f64,
    /// The pad's height above the landing plane, m.
    pub(crate) pad_height: f64,
    /// The rail's unit vector `[east, north, up]`.
    pub(crate) rail: [f64; 3],
    /// The rail's length, m (0: free at lift-off).
    pub(crate) rail_length: f64,
    /// The air's motion.
    air: Air,
    /// Whether the flight stays on the vertical through the pad: a vertical rail in calm
    /// air. Nothing then moves the body off it, and the models see the state as it is.
    pub(crate) vertical: bool,
    /// Whether the air is still.
    pub(crate) calm: bool,
    /// Whether the state is the models' view as it is: a vertical flight from a pad on the
    /// landing plane (the height above the pad is the height).
    pub(crate) plain: bool,
}

/// The air's motion, as [`Frame::air_at`] reads it at every evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Air {
    /// No wind.
    Still,
    /// The same velocity `[east, north]`, m/s, at every height.
    Uniform([f64; 2]),
    /// A speed that varies with height by `profile`: `speed`, m/s, at `reference_height`,
    /// m, along the unit vector `along` `[east, north]`.
    Profile {
        speed: f64,
        reference_height: f64,
        profile: WindProfile,
        along: [f64; 2],
    },
}

thread_local! {
    /// For tests: fly every flight of this thread by the general path, as if it could
    /// leave the vertical (to hold the general path to the vertical one). Set by
    /// [`crate::flight::force_general_path`].
    pub(crate) static GENERAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The state of a body along its axis, for the models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct View {
    /// The model's state: height above the pad in [`HEIGHT`], velocity along the axis
    /// relative to the air in [`VELOCITY`], the tank as it is.
    pub(crate) y: StateVec,
    /// The axis, a unit vector `[east, north, up]`.
    pub(crate) axis: [f64; 3],
    /// `g (axis · ẑ)`: gravity's share against the axis, m/s² (negative when the axis
    /// points down).
    pub(crate) gravity: f64,
}

impl Frame {
    /// The frame of a rocket on `launcher` in `env`.
    pub(crate) fn new(launcher: &Launcher, env: &Environment) -> Self {
        let w = env.wind;
        let [east, north] = velocity_from_rad(w.direction, 1.0);
        let vertical = launcher.is_vertical() && w.is_calm() && !GENERAL.with(std::cell::Cell::get);
        Self {
            gravity: env.gravity,
            pad_height: launcher.pad_height,
            rail: launcher.axis(),
            rail_length: launcher.rail_length,
            air: match w.profile {
                _ if w.speed == 0.0 => Air::Still,
                WindProfile::Uniform => Air::Uniform([w.speed * east, w.speed * north]),
                profile => Air::Profile {
                    speed: w.speed,
                    reference_height: w.reference_height,
                    profile,
                    along: [east, north],
                },
            },
            vertical,
            calm: w.is_calm(),
            plain: vertical && launcher.pad_height == 0.0,
        }
    }

    /// The frame of a test stand: vertical, in calm air, on the ground.
    pub(crate) fn stand(env: &Environment) -> Self {
        Self::new(
            &Launcher::default(),
            &Environment {
                wind: crate::vehicle::Wind::default(),
                ..*env
            },
        )
    }

    /// A body at rest on the pad with the tank of `y`.
    pub(crate) fn at_rest(&self, y: &StateVec) -> StateVec {
        let mut r = *y;
        r[X] = 0.0;
        r[Y] = 0.0;
        r[HEIGHT] = self.pad_height;
        r[VX] = 0.0;
        r[VY] = 0.0;
        r[VELOCITY] = 0.0;
        r
    }

    /// The distance of the body at `y` from the pad along the rail, m: how far up the
    /// launch tube or the rail it has slid.
    #[inline]
    pub(crate) fn along(&self, y: &StateVec) -> f64 {
        if self.vertical {
            return y[HEIGHT] - self.pad_height;
        }
        let r = self.rail;
        y[X] * r[0] + y[Y] * r[1] + (y[HEIGHT] - self.pad_height) * r[2]
    }

    /// The air's velocity `[east, north]` at height `z` above the landing plane, m/s.
    #[inline]
    pub(crate) fn air_at(&self, z: f64) -> [f64; 2] {
        match self.air {
            Air::Still => [0.0, 0.0],
            Air::Uniform(w) => w,
            Air::Profile {
                speed,
                reference_height,
                profile,
                along: [e, n],
            } => {
                let u = profile.speed_at(speed, reference_height, z);
                [u * e, u * n]
            }
        }
    }

    /// The speed of the body at `y` relative to the air, m/s.
    #[inline]
    pub(crate) fn air_speed(&self, y: &StateVec) -> f64 {
        let [we, wn] = self.air_at(y[HEIGHT]);
        let (a, b, c) = (y[VX] - we, y[VY] - wn, y[VELOCITY]);
        (a * a + b * b + c * c).sqrt()
    }

    /// Gravity's share along the axis of a body moving as `motion`, m/s², where it is the
    /// same all along the phase: on a guide (pad, launch tube, rail, stand), whose axis is
    /// the rail's. `None` in free flight, whose axis turns.
    #[inline]
    pub(crate) fn guided_gravity(&self, motion: Motion) -> Option<f64> {
        if matches!(motion, Motion::Free) {
            return None;
        }
        // As `view` has it: g (axis · ẑ), g itself on the vertical.
        Some(if self.vertical {
            self.gravity
        } else {
            self.gravity * self.rail[2]
        })
    }

    /// The body at `y`, moving as `motion`, along its axis.
    #[inline(always)]
    pub(crate) fn view(&self, motion: Motion, y: &StateVec) -> View {
        let mut v = *y;
        v[HEIGHT] = y[HEIGHT] - self.pad_height;
        if self.vertical {
            return View {
                y: v,
                axis: [0.0, 0.0, 1.0],
                gravity: self.gravity,
            };
        }
        let [we, wn] = self.air_at(y[HEIGHT]);
        let rel = [y[VX] - we, y[VY] - wn, y[VELOCITY]];
        let guided = !matches!(motion, Motion::Free);
        let (axis, speed) = if guided {
            let r = self.rail;
            (r, rel[0] * r[0] + rel[1] * r[1] + rel[2] * r[2])
        } else {
            let s2 = rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2];
            if s2 > 0.0 {
                let s = s2.sqrt();
                let per = 1.0 / s;
                ([rel[0] * per, rel[1] * per, rel[2] * per], s)
            } else {
                // At rest in the air (an apogee in calm air, a lift-off with no rail):
                // the rail's direction.
                (self.rail, 0.0)
            }
        };
        v[VELOCITY] = speed;
        View {
            y: v,
            axis,
            gravity: self.gravity * axis[2],
        }
    }

    /// Calls `f` with `seg` as the model must see it for `view`: its environment's gravity
    /// `view.gravity`. The environment is copied only where its gravity differs: not on an
    /// upward axis, nor in a guided phase, whose segment the driver gives the rail's share
    /// once ([`Frame::guided_gravity`]).
    #[inline(always)]
    pub(crate) fn along_axis<P: Copy, T>(
        seg: &Segment<'_, P>,
        view: &View,
        f: impl FnOnce(&Segment<'_, P>) -> T,
    ) -> T {
        if view.gravity == seg.env.gravity {
            f(seg)
        } else {
            let env = Environment {
                gravity: view.gravity,
                ..*seg.env
            };
            f(&Segment { env: &env, ..*seg })
        }
    }

    /// The rates of the state `y` moving as `motion`, from the model's rates `dv` of its
    /// view `view`: the tank's as the model gives them, the position's the velocity, the
    /// velocity's the model's acceleration along the axis put back in three dimensions.
    #[inline(always)]
    pub(crate) fn rates(
        &self,
        motion: Motion,
        y: &StateVec,
        view: &View,
        dv: &StateVec,
    ) -> StateVec {
        let mut dy = *dv;
        if self.vertical {
            // The model's rates are the vertical flight's: S' = V, V' = a.
            return dy;
        }
        let a = dv[VELOCITY];
        let ax = view.axis;
        dy[X] = y[VX];
        dy[Y] = y[VY];
        dy[HEIGHT] = y[VELOCITY];
        if matches!(motion, Motion::Free) {
            // a·axis + g_⊥, with g_⊥ = g_axis·axis − g ẑ: exactly 0 on a vertical axis.
            let g = view.gravity;
            dy[VX] = a * ax[0] + g * ax[0];
            dy[VY] = a * ax[1] + g * ax[1];
            dy[VELOCITY] = a * ax[2] + (g * ax[2] - self.gravity);
        } else {
            dy[VX] = a * ax[0];
            dy[VY] = a * ax[1];
            dy[VELOCITY] = a * ax[2];
        }
        dy
    }
}

/// `y` with its motion held: no rates of position or velocity.
#[inline]
pub(crate) fn hold(dy: &mut StateVec) {
    for i in [X, Y, HEIGHT, VX, VY, VELOCITY] {
        dy[i] = 0.0;
    }
}

/// `y` with the tank `tank` in place of its own.
#[inline]
pub(crate) fn with_tank(y: &StateVec, tank: &crate::models::state::Tank) -> StateVec {
    let mut r = *y;
    r[TANK..TANK + 3].copy_from_slice(tank);
    r
}
