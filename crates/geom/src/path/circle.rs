//! Circular arcs: through three points (MOVE CIRCULAR's start, via and end), by centre, axis and
//! angle, and full circles.

use super::{scale_of, Path, PathPoint, COLLINEAR_TOLERANCE, LENGTH_TOLERANCE};
use crate::error::{finite3, Error, Result};
use nalgebra::Vector3;
use serde::Serialize;
use std::f64::consts::TAU;

/// Relative tolerance on the start point's offset along the axis in [`Arc::from_centre`]: the
/// start must lie in the circle's plane to this fraction of the radius.
pub const PLANE_TOLERANCE: f64 = 1e-9;

/// A circular arc of radius `rho` swept counter-clockwise about `axis` from `start`.
///
/// # Formula
/// In the circle's frame (`u` from the centre to the start, `v = axis x u`):
/// ```text
/// p(s) = c + rho (cos(s/rho) u + sin(s/rho) v)
/// t = -sin(s/rho) u + cos(s/rho) v,   n = -(cos(s/rho) u + sin(s/rho) v),   b = axis
/// kappa = 1/rho,   d3p/ds3 = -t / rho^2
/// ```
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use soave_geom::{Arc, Path};
/// // A quarter circle of radius 2 through (2,0,0), (√2,√2,0), (0,2,0).
/// let r2 = 2f64.sqrt();
/// let arc = Arc::through(Vector3::new(2.0, 0.0, 0.0), Vector3::new(r2, r2, 0.0), Vector3::new(0.0, 2.0, 0.0))?;
/// assert!((arc.radius() - 2.0).abs() < 1e-12);
/// assert!((arc.length() - std::f64::consts::PI).abs() < 1e-12);
/// assert!((arc.point(0.0).curvature - 0.5).abs() < 1e-12);
/// # Ok::<(), soave_geom::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Arc {
    centre: Vector3<f64>,
    radius: f64,
    u: Vector3<f64>,
    v: Vector3<f64>,
    axis: Vector3<f64>,
    angle: f64,
    length: f64,
    start: Vector3<f64>,
    end: Vector3<f64>,
}

impl Arc {
    /// The arc that starts at `start`, passes through `via` and ends at `end` \[m\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite coordinate; [`Error::Degenerate`] when two
    /// points coincide or the three are collinear (no circle passes through them).
    pub fn through(start: Vector3<f64>, via: Vector3<f64>, end: Vector3<f64>) -> Result<Self> {
        let (c, radius, axis) = circumcircle(start, via, end)?;
        let u = (start - c) / radius;
        let v = axis.cross(&u);
        let e = end - c;
        let mut angle = e.dot(&v).atan2(e.dot(&u));
        if angle <= 0.0 {
            angle += TAU;
        }
        Ok(Self::from_frame(c, radius, u, v, axis, angle, start, end))
    }

    /// The full circle that starts and ends at `start` and passes through `via` and `other` \[m\].
    ///
    /// # Errors
    /// As [`Arc::through`].
    pub fn full_through(
        start: Vector3<f64>,
        via: Vector3<f64>,
        other: Vector3<f64>,
    ) -> Result<Self> {
        let (c, radius, axis) = circumcircle(start, via, other)?;
        let u = (start - c) / radius;
        let v = axis.cross(&u);
        Ok(Self::from_frame(c, radius, u, v, axis, TAU, start, start))
    }

    /// The arc about `axis` through `centre`, from `start`, sweeping `angle` \[rad\] (positive:
    /// counter-clockwise about `axis`; negative: clockwise; beyond 2π it goes round again).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite coordinate, a zero axis or a zero or
    /// non-finite angle; [`Error::Degenerate`] when `start` coincides with `centre` or does not
    /// lie in the plane through `centre` perpendicular to `axis`.
    pub fn from_centre(
        centre: Vector3<f64>,
        start: Vector3<f64>,
        axis: Vector3<f64>,
        angle: f64,
    ) -> Result<Self> {
        finite3("centre", &centre)?;
        finite3("start", &start)?;
        finite3("axis", &axis)?;
        if !angle.is_finite() || angle == 0.0 {
            return Err(Error::invalid(
                "angle",
                angle,
                "must be finite and non-zero [rad]",
            ));
        }
        let an = axis.norm();
        if an <= LENGTH_TOLERANCE {
            return Err(Error::invalid(
                "axis",
                an,
                "must be a non-zero vector (its norm is given)",
            ));
        }
        let mut axis = axis / an;
        let r = start - centre;
        let radius = r.norm();
        if radius <= LENGTH_TOLERANCE * scale_of(&centre, &start) {
            return Err(Error::degenerate(
                "start",
                format!(
                    "coincides with the centre {:?}; the radius must be > 0",
                    centre.as_slice()
                ),
            ));
        }
        let off = r.dot(&axis);
        if off.abs() > PLANE_TOLERANCE * radius {
            return Err(Error::degenerate(
                "start",
                format!("lies {off:e} m off the plane through the centre perpendicular to the axis; it must lie in that plane"),
            ));
        }
        let mut angle = angle;
        if angle < 0.0 {
            axis = -axis;
            angle = -angle;
        }
        if !(radius * angle).is_finite() {
            return Err(Error::invalid(
                "angle",
                angle,
                format!(
                    "sweeps an arc of infinite length at radius {radius} m; radius * |angle| must stay finite"
                ),
            ));
        }
        let u = r / radius;
        let v = axis.cross(&u);
        let (s, c) = angle.sin_cos();
        let end = if angle == TAU {
            start
        } else {
            centre + radius * (c * u + s * v)
        };
        Ok(Self::from_frame(
            centre, radius, u, v, axis, angle, start, end,
        ))
    }

    /// The full circle about `axis` through `centre`, starting and ending at `start`.
    ///
    /// # Errors
    /// As [`Arc::from_centre`].
    pub fn full(centre: Vector3<f64>, start: Vector3<f64>, axis: Vector3<f64>) -> Result<Self> {
        Self::from_centre(centre, start, axis, TAU)
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn from_frame(
        centre: Vector3<f64>,
        radius: f64,
        u: Vector3<f64>,
        v: Vector3<f64>,
        axis: Vector3<f64>,
        angle: f64,
        start: Vector3<f64>,
        end: Vector3<f64>,
    ) -> Self {
        Self {
            centre,
            radius,
            u,
            v,
            axis,
            angle,
            length: radius * angle,
            start,
            end,
        }
    }

    /// Centre \[m\].
    #[must_use]
    pub fn centre(&self) -> Vector3<f64> {
        self.centre
    }
    /// Radius `rho` \[m\].
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Unit axis (the binormal): the arc turns counter-clockwise about it.
    #[must_use]
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }
    /// Swept angle \[rad\], > 0.
    #[must_use]
    pub fn angle(&self) -> f64 {
        self.angle
    }
    /// First point \[m\].
    #[must_use]
    pub fn start_point(&self) -> Vector3<f64> {
        self.start
    }
    /// Last point \[m\].
    #[must_use]
    pub fn end_point(&self) -> Vector3<f64> {
        self.end
    }
}

impl Path for Arc {
    fn length(&self) -> f64 {
        self.length
    }
    #[inline]
    fn point(&self, s: f64) -> PathPoint {
        let s = s.max(0.0).min(self.length);
        let phi = s / self.radius;
        let (sn, cs) = phi.sin_cos();
        let radial = cs * self.u + sn * self.v;
        let tangent = cs * self.v - sn * self.u;
        let k = 1.0 / self.radius;
        let position = if s <= 0.0 {
            self.start
        } else if s >= self.length {
            self.end
        } else {
            self.centre + self.radius * radial
        };
        PathPoint {
            s,
            position,
            tangent,
            curvature: k,
            normal: Some(-radial),
            third: -(k * k) * tangent,
        }
    }
    fn max_curvature(&self) -> f64 {
        1.0 / self.radius
    }
}

/// Centre, radius and unit normal (right-handed with the order of the points) of the circle
/// through three points.
fn circumcircle(
    p1: Vector3<f64>,
    p2: Vector3<f64>,
    p3: Vector3<f64>,
) -> Result<(Vector3<f64>, f64, Vector3<f64>)> {
    finite3("start", &p1)?;
    finite3("via", &p2)?;
    finite3("end", &p3)?;
    let scale = scale_of(&p1, &p2).max(p3.norm());
    for (na, a, nb, b) in [
        ("start", p1, "via", p2),
        ("via", p2, "end", p3),
        ("start", p1, "end", p3),
    ] {
        let d = (b - a).norm();
        if d <= LENGTH_TOLERANCE * scale {
            return Err(Error::degenerate(
                "circle points",
                format!("{na} {:?} and {nb} {:?} coincide ({d:e} m apart); a circle needs three distinct points", a.as_slice(), b.as_slice()),
            ));
        }
    }
    // The centre is found in coordinates scaled by a power of two (exact) to at most 1 in
    // magnitude, where the cross products cannot overflow: unscaled, points of 1e130 m would
    // square to beyond f64 and give a NaN centre.
    let top = p1.amax().max(p2.amax()).max(p3.amax());
    let k = 2f64.powi((top.log2().ceil() as i32).min(1023));
    let (q1, q2, q3) = (p1 / k, p2 / k, p3 / k);
    let a = q2 - q1;
    let b = q3 - q1;
    let w = a.cross(&b);
    let wn = w.norm();
    // The sine of the angle at p1; with all three pairwise distances > 0 it is small only when
    // the points are (nearly) collinear.
    let sine = wn / (a.norm() * b.norm());
    let sine2 = (q3 - q2).cross(&(q1 - q2)).norm() / ((q3 - q2).norm() * (q1 - q2).norm());
    if sine < COLLINEAR_TOLERANCE || sine2 < COLLINEAR_TOLERANCE {
        return Err(Error::degenerate(
            "circle points",
            format!(
                "start {:?}, via {:?} and end {:?} are collinear (sine of their angle {:e} < {COLLINEAR_TOLERANCE:e}); no circle passes through them",
                p1.as_slice(),
                p2.as_slice(),
                p3.as_slice(),
                sine.min(sine2)
            ),
        ));
    }
    let c =
        q1 + (a.norm_squared() * b.cross(&w) + b.norm_squared() * w.cross(&a)) / (2.0 * wn * wn);
    Ok((c * k, (q1 - c).norm() * k, w / wn))
}
