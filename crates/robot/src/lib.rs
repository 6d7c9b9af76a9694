//! # soave-robot: serial robot models, kinematics, inverse kinematics and dynamics
//!
//! A [`Model`] (constant) and its [`Data`] (workspace), as in pinocchio; one algorithm per file.
//! Models come from DH tables ([`Model::from_dh`], standard and modified), from URDF
//! ([`Model::from_urdf_str`], [`Model::from_urdf_file`]) or built in ([`builtin`]: the PUMA 560,
//! the default, and the UR5e).
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | `q`, `qd`, `qdd` | joint positions, velocities, accelerations | rad (m), rad/s, rad/s² |
//! | `T` | a pose (rigid transform), world frame unless named | m |
//! | `$BASE`, `$TOOL` | root pose in the world, tool pose in the flange | m |
//! | `J` | geometric Jacobian at the tool point, world axes, rows (v, w) | m/rad, 1 |
//! | `Jdot qd` | its time derivative times `qd`: tool-point acceleration at `qdd = 0` | m/s², rad/s² |
//! | `twist` | tool-point velocity `(v, w)` = `J qd`, world axes | m/s, rad/s |
//! | `tau` | joint torques (forces for prismatic joints) | N·m (N) |
//! | `M(q)` | joint-space mass matrix | kg·m² |
//! | `g` | gravity in the world frame (default `(0, 0, -9.81)`) | m/s² |
//! | `r` | dynamic scaling factor (new duration / old) | — |
//!
//! ```
//! use soave_robot::{builtin, forward_kinematics, ik_all, rnea};
//! let robot = builtin("puma560")?;
//! let mut data = robot.data();
//! let q = [0.1, 0.4, -0.3, 0.2, 0.5, -0.1];
//! let pose = forward_kinematics(&robot, &mut data, &q)?;
//! let sols = ik_all(&robot, &pose)?;
//! assert!(sols.as_slice().iter().any(|s| s.q.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)));
//! let tau = rnea(&robot, &mut data, &q, &[0.0; 6], &[0.0; 6])?;
//! assert!(tau[1].abs() > 1.0); // the shoulder holds the arm against gravity
//! # Ok::<(), soave_robot::Error>(())
//! ```
#![deny(missing_docs)]
// The kernels index several parallel per-joint arrays with one index, as the formulas do.
#![allow(clippy::needless_range_loop)]
// Units are written in square brackets ([m], [rad/s]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod builtin;
pub mod crba;
pub mod dh;
pub mod error;
pub mod fk;
pub mod ik;
pub mod interval;
pub mod jacobian;
pub mod manipulability;
pub mod model;
pub mod pose;
pub mod rates;
pub mod rnea;
pub mod scaling;
pub mod urdf;

/// The linear-algebra crate of the public types (poses, Jacobians, mass matrices).
pub use nalgebra;

pub use builtin::{builtin, puma560, ur5e, BUILTIN_NAMES, DEFAULT_ROBOT};
pub use crba::{mass_matrix, mass_matrix_into};
pub use dh::{DhConvention, DhRow};
pub use error::{Error, Result};
pub use fk::{forward_kinematics, tool_pose};
pub use ik::{
    configuration_of, ik_all, ik_config, ik_nearest, ik_numeric, Configuration, IkSolution,
    IkSolutions, NumericOptions, NumericSolution,
};
pub use jacobian::{jacobian, jacobian_into};
pub use manipulability::{manipulability, Manipulability};
pub use model::{
    Data, Friction, Inertial, Joint, JointKind, JointLimits, Model, DEFAULT_ACCELERATION_TIME,
};
pub use pose::{
    pose_error, pose_from_xyz_rpy, pose_to_xyz_rpy, rotation_log, wrap_angle, Rotation, Transform,
};
pub use rates::{jacobian_dot_times_qd, joint_rates, joint_rates_into, SINGULARITY_THRESHOLD};
pub use rnea::{gravity_torques, rnea, rnea_with, torques_along, Terms};
pub use scaling::{dynamic_scaling, stretch, DynamicScaling, ScalingOptions};
