//! The error type of the robot layer.
//!
//! Every variant names what was wrong, the value given and what is allowed, so that a message
//! can be shown to a user as it is.

/// Errors of `soave-robot`: bad input, malformed model files, unreachable poses, limits.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A number outside its domain: not finite, not positive, out of range.
    #[error("invalid {name} = {value}: {allowed}")]
    InvalidParameter {
        /// The parameter's name as the API spells it (with an index where it has one).
        name: String,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        allowed: String,
    },
    /// Input of the wrong shape or kind: mismatched lengths, unknown names.
    #[error("invalid {name}: {message}")]
    InvalidInput {
        /// The parameter's name.
        name: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A URDF document that cannot be read: malformed XML, a missing element or attribute.
    #[error("malformed URDF{}: {message}", location(*line, *column, element))]
    Urdf {
        /// 1-based line in the document, when known.
        line: Option<usize>,
        /// 1-based column in the line, when known.
        column: Option<usize>,
        /// The element (or element path) at fault, when known.
        element: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A joint type this crate does not model (floating, planar, spherical, or a misspelling).
    #[error("unknown joint type {kind:?} of joint {joint:?}{}: allowed are revolute, continuous, prismatic and fixed", location(*line, None, &None))]
    UnknownJointType {
        /// The joint's name.
        joint: String,
        /// The type written in the file.
        kind: String,
        /// 1-based line of the joint element, when known.
        line: Option<usize>,
    },
    /// A kinematic tree that is not one serial chain from the base to the chosen tip.
    #[error("not a serial chain: {message}")]
    NotSerial {
        /// Where the tree branches or breaks, and how to choose a chain.
        message: String,
    },
    /// A pose that no joint vector of the arm reaches.
    #[error("unreachable pose: {reason}")]
    Unreachable {
        /// Why (the distance that is too large, the offset that cannot be met, ...).
        reason: String,
    },
    /// A joint value outside the joint's position limits.
    #[error("joint {joint} ({name}) = {value} outside its limits [{lower}, {upper}]")]
    JointLimit {
        /// 0-based joint index.
        joint: usize,
        /// The joint's name.
        name: String,
        /// The value [rad or m].
        value: f64,
        /// Lower limit [rad or m].
        lower: f64,
        /// Upper limit [rad or m].
        upper: f64,
    },
    /// The numeric inverse kinematics did not converge.
    #[error("inverse kinematics did not converge: {message}")]
    NoConvergence {
        /// The residual reached and the iterations spent.
        message: String,
    },
    /// Valid input that admits no answer (for example gravity alone above a torque limit).
    #[error("infeasible {name} = {value}: {allowed}")]
    Infeasible {
        /// The parameter that cannot be met.
        name: String,
        /// The value given or needed.
        value: f64,
        /// The feasible range, with the numbers that set it.
        allowed: String,
    },
    /// A configuration too close to a singularity for the Jacobian to be inverted.
    #[error("singular configuration: the Jacobian's smallest singular value {min_singular_value:e} is below the threshold {threshold:e} (condition number {condition:e}); {context}")]
    Singular {
        /// The smallest singular value of the Jacobian (units mix m and rad).
        min_singular_value: f64,
        /// Largest over smallest singular value (infinite when the smallest is 0).
        condition: f64,
        /// The threshold the smallest singular value must reach.
        threshold: f64,
        /// What was asked (the configuration, the operation).
        context: String,
    },
    /// An error of the timing-law layer (a trajectory that could not be rebuilt).
    #[error(transparent)]
    Trajectory(#[from] soave_traj::Error),
}

fn location(line: Option<usize>, column: Option<usize>, element: &Option<String>) -> String {
    let mut s = String::new();
    if let Some(l) = line {
        s.push_str(&format!(" at line {l}"));
        if let Some(c) = column {
            s.push_str(&format!(", column {c}"));
        }
    }
    if let Some(e) = element {
        s.push_str(&format!(" in <{e}>"));
    }
    s
}

/// The result type of `soave-robot`.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::InvalidParameter`].
    pub fn invalid(name: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            value,
            allowed: allowed.into(),
        }
    }
    /// An [`Error::InvalidInput`].
    pub fn input(name: impl Into<String>, message: impl Into<String>) -> Self {
        Error::InvalidInput {
            name: name.into(),
            message: message.into(),
        }
    }
    /// An [`Error::Infeasible`].
    pub fn infeasible(name: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Error::Infeasible {
            name: name.into(),
            value,
            allowed: allowed.into(),
        }
    }
    /// An [`Error::Unreachable`].
    pub fn unreachable(reason: impl Into<String>) -> Self {
        Error::Unreachable {
            reason: reason.into(),
        }
    }
}

/// Checks that `values` has `n` elements, all finite; errors name the parameter and the index.
pub fn joint_vector(name: &str, values: &[f64], n: usize) -> Result<()> {
    if values.len() != n {
        return Err(Error::input(
            name,
            format!("has {} elements but the robot has {n} joints", values.len()),
        ));
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            format!("{name}[{i}]"),
            values[i],
            "must be finite",
        )),
    }
}

/// Checks that `value` is finite and not negative.
pub fn non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, "must be finite and >= 0"))
    }
}

/// Checks that `value` is finite.
pub fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, "must be finite"))
    }
}

/// `Ok(())` when every value of `out` (the result `what` of a computation on `model`) is
/// finite. Otherwise the inputs were too large for f64 together with the model's gravity and
/// masses: the error names the largest of them in magnitude (of `inputs`, `gravity[k]` and
/// `mass[i]`, the mass of body `i`) with its value, and the first value that overflowed.
pub(crate) fn finite_output(
    model: &crate::Model,
    what: &str,
    out: &[f64],
    inputs: &[(&str, &[f64])],
) -> Result<()> {
    // x * 0 is ±0 for a finite x and NaN otherwise: OR-ing the bits is one branch-free pass
    // that vectorizes (the kernels it guards take some hundred nanoseconds).
    let bits = out.iter().fold(0u64, |b, &x| b | (x * 0.0).to_bits());
    if bits & 0x7ff0_0000_0000_0000 == 0 {
        return Ok(());
    }
    let k = out.iter().position(|x| !x.is_finite()).unwrap_or(0);
    Err(overflowed(model, what, k, out[k], inputs))
}

#[cold]
fn overflowed(
    model: &crate::Model,
    what: &str,
    k: usize,
    value: f64,
    inputs: &[(&str, &[f64])],
) -> Error {
    let masses: Vec<f64> = model.joints().iter().map(|j| j.inertial.mass).collect();
    let (name, i, v) = inputs
        .iter()
        .copied()
        .chain([
            ("gravity", model.gravity().as_slice()),
            ("mass", &masses[..]),
        ])
        .flat_map(|(n, xs)| xs.iter().enumerate().map(move |(i, &x)| (n, i, x)))
        .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()))
        .unwrap_or(("q", 0, 0.0));
    Error::invalid(
        format!("{name}[{i}]"),
        v,
        format!(
            "makes {what}[{k}] = {value}, beyond the range of f64; the joint values, gravity, masses and lengths must be smaller together"
        ),
    )
}
