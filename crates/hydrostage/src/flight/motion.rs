/// How a body moves, as the driver constrains it; the stages' own phases
/// ([`Phase`](crate::Phase)) run within it.
///
/// A new kind of motion (a launch tube, a rail, a descent under a canopy) is a variant here
/// and its rules in the driver and the phase's system (`flight::system`): the models never
/// see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Motion {
    /// Resting on the pad: while the net force points down, the pad holds the body at rest.
    Pad,
    /// Sliding up the launch tube (the first stage, before its water flows): pushed by
    /// the tube's gas, constrained along the tube.
    LaunchTube,
    /// Sliding along the launch rail after lift-off (or after the launch tube), until its
    /// end: constrained along the rail.
    Rail,
    /// Flying freely under thrust, drag and gravity.
    Free,
    /// Held on a test stand ([`crate::flight::static_test`]): it never moves, and what it
    /// carries feels g alone.
    Stand,
}
