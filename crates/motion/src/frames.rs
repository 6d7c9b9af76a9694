//! Frames of Cartesian moves and the targets of relative moves.
//!
//! - `$BASE`: the robot's root in the world; `$TOOL`: the tool frame in the flange (the TCP is
//!   its origin, its z axis the approach direction); `$UFRAME`: a user frame in the world in
//!   which taught positions are written. All three may change between moves ([`Frames`]).
//! - Relative moves turn a request and the current (or a given) world pose of the TCP into a
//!   target world pose that [`crate::cartesian::CartesianMove`] then reaches:
//!
//! ```text
//! translated:  p' = p + R_F d                       (F = base, tool or user frame; R unchanged)
//! rotated:     R' = Rot(R_F a, angle) R             (about an axis through the TCP; p unchanged)
//! near:        p' = p - d z                         (z: the target's approach axis)
//! away:        p' = p - d z                         (z: the current approach axis)
//! ```
//! where for the tool frame `R_F = R`, the pose's own rotation.

use crate::error::{Error, Result};
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use soave_robot::{Model, Transform};

/// The frames a Cartesian move is written in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frames {
    /// `$BASE`: the robot's root in the world.
    pub base: Transform,
    /// `$TOOL`: the tool frame in the flange.
    pub tool: Transform,
    /// `$UFRAME`: the user frame in the world.
    pub uframe: Transform,
}

impl Default for Frames {
    fn default() -> Self {
        Self {
            base: Transform::identity(),
            tool: Transform::identity(),
            uframe: Transform::identity(),
        }
    }
}

/// The frame whose axes a relative translation or rotation is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelativeTo {
    /// The robot's base frame (`$BASE` axes).
    Base,
    /// The tool frame at the pose being moved (`$TOOL` axes, moving with the tool).
    Tool,
    /// The user frame (`$UFRAME` axes).
    User,
}

impl Frames {
    /// The base and tool of `model`, with the user frame at the world origin.
    #[must_use]
    pub fn of(model: &Model) -> Self {
        Self {
            base: *model.base(),
            tool: *model.tool(),
            uframe: Transform::identity(),
        }
    }

    /// Sets `model`'s `$BASE` and `$TOOL` to these frames (between moves: plan the next move
    /// with the changed model).
    pub fn apply(&self, model: &mut Model) {
        model.set_base(self.base);
        model.set_tool(self.tool);
    }

    /// The world pose of a pose written in the user frame.
    #[must_use]
    pub fn to_world(&self, in_user: &Transform) -> Transform {
        self.uframe * in_user
    }

    /// The user-frame pose of a world pose.
    #[must_use]
    pub fn to_user(&self, world: &Transform) -> Transform {
        self.uframe.inverse() * world
    }

    fn axes(&self, frame: RelativeTo, pose: &Transform) -> Rotation3<f64> {
        match frame {
            RelativeTo::Base => self.base.rotation,
            RelativeTo::Tool => pose.rotation,
            RelativeTo::User => self.uframe.rotation,
        }
    }

    /// `pose` (world) translated by `by` [m] along the axes of `frame`; its rotation kept.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a non-finite component.
    pub fn translated(
        &self,
        pose: &Transform,
        by: &Vector3<f64>,
        frame: RelativeTo,
    ) -> Result<Transform> {
        finite3("by", by, "[m]")?;
        let d = self.axes(frame, pose) * by;
        Ok(Transform::from_parts(
            Translation3::from(pose.translation.vector + d),
            pose.rotation,
        ))
    }

    /// `pose` (world) rotated by `angle` [rad] about `axis` (in the axes of `frame`) through
    /// its origin, the TCP; its position kept.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a non-finite component or angle, or a zero axis.
    pub fn rotated(
        &self,
        pose: &Transform,
        axis: &Vector3<f64>,
        angle: f64,
        frame: RelativeTo,
    ) -> Result<Transform> {
        finite3("axis", axis, "")?;
        if !angle.is_finite() {
            return Err(Error::invalid("angle", angle, "must be finite [rad]"));
        }
        let n = axis.norm();
        if n == 0.0 {
            return Err(Error::invalid(
                "axis",
                format!("({}, {}, {})", axis.x, axis.y, axis.z),
                "must not be zero",
            ));
        }
        let world = Unit::new_unchecked(self.axes(frame, pose) * (axis / n));
        Ok(Transform::from_parts(
            pose.translation,
            Rotation3::from_axis_angle(&world, angle) * pose.rotation,
        ))
    }
}

/// The target `target` (world) backed off by `distance` [m] along its approach axis (the tool
/// frame's z): PDL2's `NEAR target BY distance`. Positive distances stop short of the target.
///
/// # Errors
/// [`Error::InvalidInput`] for a non-finite distance.
pub fn near(target: &Transform, distance: f64) -> Result<Transform> {
    back_off("distance", target, distance)
}

/// Backed off by `distance` [m] from `current` (world) along the current approach axis:
/// PDL2's `AWAY distance`.
///
/// # Errors
/// [`Error::InvalidInput`] for a non-finite distance.
pub fn away(current: &Transform, distance: f64) -> Result<Transform> {
    back_off("distance", current, distance)
}

fn back_off(name: &str, pose: &Transform, distance: f64) -> Result<Transform> {
    if !distance.is_finite() {
        return Err(Error::invalid(name, distance, "must be finite [m]"));
    }
    let z = pose.rotation * Vector3::z();
    Ok(Transform::from_parts(
        Translation3::from(pose.translation.vector - z * distance),
        pose.rotation,
    ))
}

/// Checks that `t` is a finite rigid transform with a proper rotation (`|R^T R - I| <= 1e-9`,
/// `det R > 0`); the error names `name`.
///
/// # Errors
/// [`Error::InvalidInput`] naming `name`.
pub fn check_transform(name: &str, t: &Transform) -> Result<()> {
    let m = t.to_homogeneous();
    if let Some(x) = m.iter().find(|x| !x.is_finite()) {
        return Err(Error::invalid(name, x, "every element must be finite"));
    }
    let r = t.rotation.matrix();
    let err = (r.transpose() * r - nalgebra::Matrix3::identity())
        .abs()
        .max();
    if err > 1e-9 || r.determinant() < 0.0 {
        return Err(Error::invalid(
            name,
            format!(
                "a rotation with |R^T R - I| = {err:.3e}, det = {:.6}",
                r.determinant()
            ),
            "must be a proper rotation (|R^T R - I| <= 1e-9, det > 0)",
        ));
    }
    Ok(())
}

fn finite3(name: &str, v: &Vector3<f64>, unit: &str) -> Result<()> {
    for (i, c) in v.iter().enumerate() {
        if !c.is_finite() {
            return Err(Error::invalid(
                format!("{name}[{i}]"),
                c,
                format!("must be finite {unit}").trim_end().to_string(),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn pose() -> Transform {
        Transform::from_parts(
            Translation3::new(0.5, 0.1, 0.3),
            Rotation3::from_euler_angles(0.0, FRAC_PI_2, 0.0),
        )
    }

    #[test]
    fn tool_translation_follows_the_tool_axes() {
        let f = Frames::default();
        let p = pose();
        // the tool's z is the world's x after a pitch of pi/2
        let t = f
            .translated(&p, &Vector3::new(0.0, 0.0, 0.1), RelativeTo::Tool)
            .unwrap();
        assert!((t.translation.vector - Vector3::new(0.6, 0.1, 0.3)).norm() < 1e-15);
        let b = f
            .translated(&p, &Vector3::new(0.0, 0.0, 0.1), RelativeTo::Base)
            .unwrap();
        assert!((b.translation.vector - Vector3::new(0.5, 0.1, 0.4)).norm() < 1e-15);
        assert_eq!(b.rotation, p.rotation);
    }

    #[test]
    fn user_frame_and_near_away() {
        let f = Frames {
            uframe: Transform::from_parts(
                Translation3::new(1.0, 0.0, 0.0),
                Rotation3::from_euler_angles(0.0, 0.0, FRAC_PI_2),
            ),
            ..Frames::default()
        };
        let u = f
            .translated(&pose(), &Vector3::new(0.1, 0.0, 0.0), RelativeTo::User)
            .unwrap();
        // the user frame's x is the world's y
        assert!((u.translation.vector - Vector3::new(0.5, 0.2, 0.3)).norm() < 1e-15);
        let w = f.to_world(&pose());
        assert!((f.to_user(&w).translation.vector - pose().translation.vector).norm() < 1e-15);
        let n = near(&pose(), 0.05).unwrap();
        assert!((n.translation.vector - Vector3::new(0.45, 0.1, 0.3)).norm() < 1e-15);
        let a = away(&pose(), -0.05).unwrap();
        assert!((a.translation.vector - Vector3::new(0.55, 0.1, 0.3)).norm() < 1e-15);
    }

    #[test]
    fn rotation_about_the_tcp_keeps_the_position() {
        let f = Frames::default();
        let p = pose();
        let r = f.rotated(&p, &Vector3::z(), 0.3, RelativeTo::Tool).unwrap();
        assert_eq!(r.translation, p.translation);
        // about the tool's own z: the approach axis is kept
        let z0 = p.rotation * Vector3::z();
        let z1 = r.rotation * Vector3::z();
        assert!((z0 - z1).norm() < 1e-15);
        assert!(((p.rotation.inverse() * r.rotation).angle() - 0.3).abs() < 1e-15);
    }

    #[test]
    fn bad_requests_name_the_parameter() {
        let f = Frames::default();
        let e = f
            .rotated(&pose(), &Vector3::zeros(), 0.1, RelativeTo::Base)
            .unwrap_err();
        assert!(e.to_string().contains("axis"), "{e}");
        let e = f
            .translated(&pose(), &Vector3::new(0.0, f64::NAN, 0.0), RelativeTo::Base)
            .unwrap_err();
        assert!(e.to_string().contains("by[1]"), "{e}");
        let e = near(&pose(), f64::INFINITY).unwrap_err();
        assert!(e.to_string().contains("distance"), "{e}");
    }
}
