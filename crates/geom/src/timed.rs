//! A path driven by a timing law on its arc length: the moving point's position, velocity,
//! acceleration and jerk.
//!
//! # Formula
//! With `p' = t`, `p'' = kappa n`, `p'''` the path's derivatives by arc length at `s(t)`:
//! ```text
//! pdot   = sdot t
//! pddot  = sddot t + sdot^2 kappa n
//! pdddot = sdddot t + 3 sdot sddot kappa n + sdot^3 p'''
//! ```
//!
//! # References
//! Lecture Part III, "legge di moto" on the path; Siciliano et al., *Robotics*, §4.4.

use crate::error::{positive, Result};
use crate::law::ParameterLaw;
use crate::path::{AnyPath, Path, PathPoint};
use nalgebra::Vector3;
use serde::Serialize;
use soave_traj::laws::LawSpec;
use soave_traj::{Plan, State};
use std::f64::consts::SQRT_2;

/// The state of a timed point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointState {
    /// The path parameter: `s` \[m\], `sdot` [m/s], `sddot` [m/s²], `sdddot` [m/s³].
    pub s: State,
    /// The path's geometry at `s`.
    pub point: PathPoint,
    /// Position \[m\].
    pub position: Vector3<f64>,
    /// Velocity [m/s].
    pub velocity: Vector3<f64>,
    /// Acceleration [m/s²].
    pub acceleration: Vector3<f64>,
    /// Jerk [m/s³].
    pub jerk: Vector3<f64>,
}

/// Certified bounds of a timed point over its whole duration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointPeaks {
    /// max |pdot| [m/s]: exactly the law's peak `|sdot|`.
    pub speed: f64,
    /// An upper bound of |pddot| [m/s²]: `sqrt(max sddot^2 + (max sdot^2 kappa_max)^2)`, exact on
    /// a segment (the law's peak `|sddot|`).
    pub acceleration: f64,
    /// The law's peak `|sddot|` [m/s²] (tangential acceleration).
    pub tangential_acceleration: f64,
}

/// A path with a timing law on its arc length.
///
/// # Examples
/// ```
/// use nalgebra::Vector3;
/// use soave_geom::{laws::CycloidalLaw, Path, Segment, TimedPath};
/// let seg = Segment::new(Vector3::zeros(), Vector3::new(0.3, 0.4, 0.0))?;
/// let tp = TimedPath::min_time(seg, &CycloidalLaw, 1.0, 2.0)?;
/// // Cycloidal: T = max(2 L / vmax, sqrt(2 pi L / amax)) = max(1.0, 1.2533)
/// assert!((tp.duration() - (std::f64::consts::PI * 0.5).sqrt()).abs() < 1e-12);
/// assert_eq!(tp.eval(tp.duration()).position, Vector3::new(0.3, 0.4, 0.0));
/// # Ok::<(), soave_geom::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimedPath<P: Path = AnyPath> {
    path: P,
    law: ParameterLaw,
}

impl<P: Path> TimedPath<P> {
    /// Joins a path and a law whose parameter goes from 0 to the path's length.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) when the law's length differs from the path's,
    /// or when its speed or the certified acceleration bound ([`TimedPath::peaks`]) on this
    /// path is beyond the range of f64.
    pub fn new(path: P, law: ParameterLaw) -> Result<Self> {
        law.expect_length(path.length(), "path length", "m")?;
        Self { path, law }.bounded("law", None)
    }

    /// `self` when its peaks are finite, else an error naming `name` with `value` (the input
    /// that set them; `None`: the peak itself).
    fn bounded(self, name: &str, value: Option<f64>) -> Result<Self> {
        let pk = self.peaks();
        if pk.speed.is_finite() && pk.acceleration.is_finite() {
            return Ok(self);
        }
        let peak = if pk.speed.is_finite() {
            pk.acceleration
        } else {
            pk.speed
        };
        Err(crate::Error::invalid(
            name,
            value.unwrap_or(peak),
            format!(
                "gives this path a speed of {} m/s and a certified acceleration (sqrt(sddot^2 + (sdot^2 kappa)^2)) of {} m/s², beyond the range of f64; lower it",
                pk.speed, pk.acceleration
            ),
        ))
    }

    /// Drives the path with any Part I plan whose position goes from 0 to the path length \[m\].
    ///
    /// # Errors
    /// As [`ParameterLaw::from_plan`].
    pub fn with_plan(path: P, plan: Plan) -> Result<Self> {
        let l = path.length();
        Self::new(path, ParameterLaw::from_plan(plan, l)?)
    }

    /// The law `kind` at minimum time under a linear speed limit `max_velocity` [m/s] and an
    /// acceleration limit `max_acceleration` [m/s²] on the whole acceleration vector.
    ///
    /// On a straight path the law gets the limits as they are. Where the path curves, the
    /// acceleration has a normal part `sdot^2 kappa` too; the law is then planned with
    /// `amax/√2` on `sddot` and a speed at most `sqrt(amax/(√2 kappa_max))`, so that
    /// `|pddot|^2 = sddot^2 + sdot^4 kappa^2 <= amax^2` is certified (conservatively).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a non-positive or non-finite limit.
    pub fn min_time(
        path: P,
        law: impl Into<LawSpec>,
        max_velocity: f64,
        max_acceleration: f64,
    ) -> Result<Self> {
        positive("max_velocity", max_velocity)?;
        positive("max_acceleration", max_acceleration)?;
        let kappa = path.max_curvature();
        let (v, a) = if kappa > 0.0 {
            let a = max_acceleration / SQRT_2;
            (max_velocity.min((a / kappa).sqrt()), a)
        } else {
            (max_velocity, max_acceleration)
        };
        let l = path.length();
        let law = ParameterLaw::min_time(law, l, v, a)?;
        law.expect_length(l, "path length", "m")?;
        Self { path, law }.bounded("max_acceleration", Some(max_acceleration))
    }

    /// The same motion slowed down uniformly to `duration` \[s\].
    ///
    /// # Errors
    /// As [`ParameterLaw::stretched`].
    pub fn stretched(&self, duration: f64) -> Result<Self>
    where
        P: Clone,
    {
        Ok(Self {
            path: self.path.clone(),
            law: self.law.stretched(duration)?,
        })
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &P {
        &self.path
    }
    /// The timing law on the arc length.
    #[must_use]
    pub fn law(&self) -> &ParameterLaw {
        &self.law
    }
    /// Duration \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }

    /// The point's state at `t` \[s\], clamped to `[0, duration]`. Allocates nothing.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: f64) -> PointState {
        let s = self.law.eval(t);
        let point = self.path.point(s.position);
        let (sd, sdd, sddd) = (s.velocity, s.acceleration, s.jerk);
        let second = point.second();
        PointState {
            s,
            point,
            position: point.position,
            velocity: point.tangent * sd,
            // sdot multiplied in one factor at a time: zero where the path is straight (second
            // and third derivatives zero) even where a power of sdot overflows.
            acceleration: point.tangent * sdd + second * sd * sd,
            jerk: point.tangent * sddd + second * sd * (3.0 * sdd) + point.third * sd * sd * sd,
        }
    }

    /// Certified bounds of speed and acceleration.
    #[must_use]
    pub fn peaks(&self) -> PointPeaks {
        let p = self.law.peaks();
        // sdot (sdot kappa): zero on a straight path even where sdot^2 overflows, and finite
        // wherever the law kept sdot^2 kappa within the limit.
        let normal = p.velocity * (p.velocity * self.path.max_curvature());
        PointPeaks {
            speed: p.velocity,
            acceleration: p.acceleration.hypot(normal),
            tangential_acceleration: p.acceleration,
        }
    }
}
