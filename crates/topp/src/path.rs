//! Geometric joint paths `q(s)` made of polynomial pieces, with the derivatives `q'(s)` and
//! `q''(s)` that the parameterization needs, and each piece's polynomial re-expanded about any
//! point (what the certificate between grid points works on).

use crate::error::{Error, Result};
use soave_traj::{poly, PiecewisePolynomial};

/// A joint-space path: every joint a polynomial in `s` on each piece of one shared set of breaks.
///
/// The path parameter `s` runs from the first break to the last; it is the parameter of the
/// polynomials given (the spline's own "time"), not an arc length.
#[derive(Debug, Clone)]
pub struct JointPath {
    breaks: Vec<f64>,
    order: usize,
    dof: usize,
    /// `coeffs[(piece * dof + joint) * order + k]`, ascending powers of `s - breaks[piece]`.
    coeffs: Vec<f64>,
}

impl JointPath {
    /// One path from one piecewise polynomial per joint (a multi-joint spline from
    /// `soave_traj::interp`, for example). The joints must share their breaks; their orders may
    /// differ (the lower ones are padded with zeros).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for no joints, joints on different breaks, or a path of zero
    /// length in `s`.
    pub fn new(joints: &[PiecewisePolynomial]) -> Result<Self> {
        let first = joints
            .first()
            .ok_or_else(|| Error::input("path", "has no joints; at least one is needed"))?;
        let breaks = first.breaks().to_vec();
        for (j, p) in joints.iter().enumerate() {
            let b = p.breaks();
            if b.len() != breaks.len() || b.iter().zip(&breaks).any(|(x, y)| x != y) {
                return Err(Error::input(
                    "path",
                    format!(
                        "joint {j} has breaks that differ from joint 0's ({} against {}); all \
                         joints of a path must share one set of breaks",
                        b.len(),
                        breaks.len()
                    ),
                ));
            }
        }
        let (s0, s1) = (breaks[0], breaks[breaks.len() - 1]);
        if s1 <= s0 {
            return Err(Error::input(
                "path",
                format!(
                    "its parameter runs over [{s0}, {s1}], of zero length; nothing to parameterize"
                ),
            ));
        }
        let order = joints
            .iter()
            .map(PiecewisePolynomial::order)
            .max()
            .unwrap_or(1);
        let dof = joints.len();
        let pieces = breaks.len() - 1;
        let mut coeffs = vec![0.0; pieces * dof * order];
        for (j, p) in joints.iter().enumerate() {
            for k in 0..pieces {
                let c = p.piece(k);
                let at = (k * dof + j) * order;
                coeffs[at..at + c.len()].copy_from_slice(c);
            }
        }
        Ok(Self {
            breaks,
            order,
            dof,
            coeffs,
        })
    }

    /// Number of joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The breaks of the pieces (the first is where `s` starts, the last where it ends).
    #[must_use]
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// First value of `s`.
    #[must_use]
    pub fn start(&self) -> f64 {
        self.breaks[0]
    }

    /// Last value of `s`.
    #[must_use]
    pub fn end(&self) -> f64 {
        self.breaks[self.breaks.len() - 1]
    }

    /// The piece that holds `s` (clamped to the path).
    #[must_use]
    pub fn piece_index(&self, s: f64) -> usize {
        let n = self.breaks.len() - 1;
        match self.breaks[1..n].binary_search_by(|b| b.total_cmp(&s)) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }

    fn piece(&self, k: usize, j: usize) -> &[f64] {
        let at = (k * self.dof + j) * self.order;
        &self.coeffs[at..at + self.order]
    }

    /// `q(s)`, `q'(s)` and `q''(s)` into the three slices (each `dof` long), `s` clamped to
    /// the path. Allocates nothing.
    pub fn eval_into(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let s = s.clamp(self.start(), self.end());
        let k = self.piece_index(s);
        self.eval_in_piece(k, s, q, dq, ddq);
    }

    pub(crate) fn eval_in_piece(
        &self,
        k: usize,
        s: f64,
        q: &mut [f64],
        dq: &mut [f64],
        ddq: &mut [f64],
    ) {
        let u = s - self.breaks[k];
        for j in 0..self.dof {
            let d = poly::eval_derivatives(self.piece(k, j), u);
            q[j] = d[0];
            dq[j] = d[1];
            ddq[j] = d[2];
        }
    }

    /// Coefficients per polynomial (the highest order of the joints).
    #[must_use]
    pub fn order(&self) -> usize {
        self.order
    }

    /// Joint `j`'s polynomial on piece `k`, re-expanded in powers of `s - s0` (a Taylor shift),
    /// into `out` (`order` long).
    pub(crate) fn local_into(&self, k: usize, j: usize, s0: f64, out: &mut [f64]) {
        let c = self.piece(k, j);
        let d = s0 - self.breaks[k];
        let n = c.len();
        out.copy_from_slice(c);
        // Repeated synthetic division by (u - d): out[m] becomes the m-th Taylor coefficient.
        for m in 0..n {
            for i in (m..n - 1).rev() {
                out[i] += d * out[i + 1];
            }
        }
    }
}
