//! Distance to a singularity: Yoshikawa's manipulability and the smallest singular value.
//!
//! ```text
//! w = sqrt(det(J J^T)) = prod sigma_k       sigma_min = smallest singular value of J
//! ```
//! Both vanish at a singular configuration. For arms with fewer than six joints the product
//! runs over the non-zero singular values that exist (`J^T J` instead of `J J^T`).
//!
//! # References
//! T. Yoshikawa, "Manipulability of robotic mechanisms", IJRR 4(2), 1985.

use crate::error::Result;
use crate::jacobian::jacobian;
use crate::model::{Data, Model};
use serde::Serialize;

/// Manipulability measures at one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Manipulability {
    /// Yoshikawa's measure `sqrt(det(J J^T))` (units mix m and rad).
    pub yoshikawa: f64,
    /// Smallest singular value of the Jacobian.
    pub min_singular_value: f64,
    /// Ratio of the largest to the smallest singular value (infinite at a singularity).
    pub condition: f64,
}

/// The manipulability measures at `q`.
///
/// # Errors
/// As [`crate::forward_kinematics`].
pub fn manipulability(model: &Model, data: &mut Data, q: &[f64]) -> Result<Manipulability> {
    let j = jacobian(model, data, q)?;
    let sv = j.svd(false, false).singular_values;
    let k = sv.len().min(6);
    let mut sorted: Vec<f64> = sv.iter().copied().collect();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let prod: f64 = sorted[..k].iter().product();
    let smin = sorted[k - 1];
    crate::error::finite_output(
        model,
        "the singular values",
        &[prod, sorted[0]],
        &[("q", q)],
    )?;
    Ok(Manipulability {
        yoshikawa: prod.abs(),
        min_singular_value: smin,
        condition: if smin > 0.0 {
            sorted[0] / smin
        } else {
            f64::INFINITY
        },
    })
}
