//! # soave-motion: the controller's motion subsystem
//!
//! Joint, linear and circular moves of a robot arm become [`Segment`]s: anything with a
//! duration that evaluates, exactly and at any time, into a joint state. The sequencer joins
//! segments (stopping at each target or blending into the next move) without knowing which
//! kind each one is, so that a new move type, or a time-optimal parameterization, plugs in
//! without touching it.
//!
//! This crate knows no robot language: PDL2 (and any other language) is a front end above it.
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | `q`, `qd`, `qdd` | joint positions, velocities, accelerations | rad (m), rad/s, rad/s² |
//! | `t` | time on the segment's own clock, from 0 to its duration | s |
#![deny(missing_docs)]
// The kernels index several parallel per-joint arrays with one index, as the formulas do.
#![allow(clippy::needless_range_loop)]
// Units are written in square brackets ([m], [rad/s]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod cartesian;
pub mod chain;
pub mod error;
pub mod frames;
pub mod joint;
pub mod motion;
pub mod profile;
pub mod program;
pub mod segment;
pub mod time_optimal;
pub mod torque;
mod window;

pub use chain::{ChainCorner, ChainMove, ChainReport, CornerShape, ToppChain};
pub use error::{Error, Result};
pub use frames::{Frames, RelativeTo};
pub use joint::{Dwell, JointLimitsView, JointMove};
pub use motion::{BlendTiming, Certificate, Motion, MotionSamples, MoveTiming, Slowdown};
pub use profile::{Profile, ProfileKind};
pub use program::{End, MoveOptions, Path, Program};
pub use segment::{JointState, Segment, Workspace};
pub use time_optimal::{CartesianTopp, PathFit, TimeOptimal};
