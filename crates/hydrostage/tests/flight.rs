//! Integration tests of the hydrostage library: one test binary, one module per concern.
//!
//! Every test states its tolerance and where the tolerance comes from.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

#[path = "flight/support.rs"]
mod support;

#[path = "flight/acceptance.rs"]
mod acceptance;
#[path = "flight/ballistic.rs"]
mod ballistic;
#[path = "flight/coast.rs"]
mod coast;
#[path = "flight/convergence.rs"]
mod convergence;
#[path = "flight/dispersion.rs"]
mod dispersion;
#[path = "flight/envelope.rs"]
mod envelope;
#[path = "flight/events.rs"]
mod events;
#[path = "flight/invariants.rs"]
mod invariants;
#[path = "flight/launch.rs"]
mod launch;
#[path = "flight/outcomes.rs"]
mod outcomes;
#[path = "flight/recovery.rs"]
mod recovery;
#[path = "flight/refined.rs"]
mod refined;
#[path = "flight/shards.rs"]
mod shards;
#[path = "flight/stand.rs"]
mod stand;
#[path = "flight/three_d.rs"]
mod three_d;
#[path = "flight/validation.rs"]
mod validation;
