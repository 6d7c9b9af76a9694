//! Rigorous bounds of the torque and the tool speed between grid points, and the narrowing
//! of the velocity caps and acceleration limits that spares the certificate a second round.
//!
//! On grid interval `i` the path acceleration `u` is constant and `x = ṡ²` is linear in the
//! local coordinate `σ ∈ [0, Δ]`: `x(σ) = x_i + 2 u σ`. The rigid part of the torque of joint
//! `j` (all but friction) is `f(σ) = a(s) u + b(s) x(σ) + c(s)`, with `a`, `b`, `c` functions
//! of the path alone (see [`crate::dynamics`]), so
//!
//! ```text
//! f'' = (a'' + 4 b') u + b'' x + c''
//! ```
//!
//! and a function with `m ≤ f'' ≤ M` on `[0, Δ]` lies above the chord of its end values by at
//! most `max(0, −m) Δ²/8` and below it by at most `max(0, M) Δ²/8`. The end values are exact
//! (the decomposition at the grid points); the enclosures of `a''`, `b'`, `b''`, `c''` over a
//! box of `s` come from second-order Taylor jets of intervals
//! ([`soave_robot::interval::Jet`]) pushed through the Newton–Euler recursion
//! ([`soave_robot::interval::PathDynamics`]), with the joint ranges of `q` to `q''''` on the box
//! taken exactly from the path's polynomials (their ends and the roots of their derivatives).
//! The same jets enclose `a`, `b`, `c` themselves over the box, a first-order bound that is
//! kept where it is the smaller (without viscous friction). The enclosures do not depend on
//! the timing: they are computed once per path, on first use, over boxes that start as whole
//! path pieces (halves of short ones) and are cut (a box of `len` intervals into about
//! `√len`) where an interval that exceeds a limit has a curvature margin over [`REFINE`] of
//! it. The parts of a cut box keep its enclosures (valid, wider) and compute their own only
//! where one of their intervals needs them; the two are then intersected.
//!
//! Where the margin of a whole interval is still too large, the interval is cut into
//! sub-intervals with exact ends (the float decomposition at interior points, kept for later
//! rounds): first at its middle, then each sub-interval whose bound is still too loose is
//! halved again (its margin falls as the square of its length). The points thus gather where
//! the torque comes near the bound (the top of its bump between the grid points) and stay
//! few where it lies well inside. A bound is taken where it holds the limit or comes within
//! a quarter of the excess the points show over it (half the room they leave, at least
//! [`REFINE`] of it); the interval's limits are then tightened by the excess, as for any
//! limit.
//!
//! The viscous term `w(σ) √x(σ)` (`w = fv q'`) is bounded apart from the smooth part: with
//! `ℓ_w`, `ℓ_r` the chords of `w` and `r = √x`, `w r = ℓ_w ℓ_r + ℓ_w (r − ℓ_r) + (w − ℓ_w) r`.
//! The product of two chords leaves the chord of the product by `−Δw Δr σ(Δ−σ)/Δ²`, the
//! concave `r` lies above its chord by at most `(r₁ − r₀)²/(4 (r₀ + r₁))`, and
//! `|w − ℓ_w| ≤ Δ²/8 sup |w''|` with `w'' = fv q'''` (exact from the polynomial). The Coulomb
//! term enters by its exact envelope on the interval.
//!
//! The tool speed: `|v_tcp|² = x W(s)` with `W = |J_v(q) q'|²`, so `(x W)'' = x W'' + 4 u W'`,
//! and the same chord argument applies to the squared speed, with the jets of `W` from the
//! forward velocity pass of the same recursion (the tool point's velocity at `q̇ = q'`).
//!
//! Floating point rounds to nearest, not outwards: every enclosure is widened by
//! [`soave_robot::interval::PAD`] (1e-9, relative), and the end values by the same relative pad
//! of the magnitudes of their terms plus 1e-10 N·m (the recursion's terms may cancel).
//!
//! The velocity caps: at both ends of an interval `x ≤ cap = (v/q')²`; `x` between them is
//! linear, `cap` is not, so the velocity can exceed its limit between the ends. Where the
//! chord of the caps exceeds them by at most 5 % (exactly, by the velocity's extremes), both
//! caps are lowered by that factor, which keeps the velocity within its limit everywhere;
//! likewise the acceleration limits by a bound of the acceleration's curvature where that is
//! under 1e-3 of the limit. The certificate of the joint limits stays exact; this only spares
//! it the rounds that would tighten those intervals.

use crate::Pre;
use soave_robot::interval::{Iv, Jet, PathDynamics, Scalar, PAD};
use soave_robot::Model;

/// Enclosures over boxes of grid intervals, per box: `(a'' + 4 b', b'', c'')` per joint and
/// `(W', W'')` of the squared tool speed per unit of `ṡ²`.
pub(crate) struct Enclosures {
    model: Model,
    n: usize,
    torque: bool,
    tcp: bool,
    /// Per box: its first interval and one past its last.
    span: Vec<(usize, usize)>,
    /// `box * n + j`.
    terms: Vec<[Iv; 9]>,
    /// Per box.
    speed: Vec<[Iv; 3]>,
    /// Per box: its enclosures are its own jets' ([`OWN`]), its parent's before a cut
    /// ([`INHERITED`]: valid, wider; its own are computed only where those do not do), or none
    /// yet ([`NONE`]; computed on first use).
    state: Vec<u8>,
    /// The box of each interval.
    of: Vec<u32>,
    pd: PathDynamics<Jet>,
    q: Vec<Jet>,
    d1: Vec<Jet>,
    d2: Vec<Jet>,
    coef: Vec<f64>,
    deriv: Vec<f64>,
    roots: Vec<f64>,
    /// Jet evaluations so far.
    pub(crate) evals: usize,
    /// Per interval: its decomposition at `k + 1` equally spaced points (an index into
    /// `subs`, `u32::MAX` for none yet), computed where a chord bound over the whole interval
    /// does not hold.
    sub_of: Vec<u32>,
    subs: Vec<Sub>,
    work: Option<crate::dynamics::Work>,
    /// Point decompositions so far (for the sub-intervals).
    pub(crate) points: usize,
    /// The viscous coefficient of each joint (zero without friction), set on first use.
    fv: Vec<f64>,
    /// `q`, `q'`, `q''` at a sub-interval point.
    buf: [Vec<f64>; 3],
    /// The sub-intervals of a bound: `(first point, last point, lo, hi)`.
    spans: Vec<(usize, usize, f64, f64)>,
}

/// The float decomposition of one interval at some of `k + 1` equally spaced points
/// (`have`; the two ends always), `[p n + j]`: `a`, `b`, `c` and the viscous coefficient
/// `fv q'` (zero without friction). The sub-intervals are the spans between consecutive
/// points that have it: fine only where the bound needs them.
struct Sub {
    k: usize,
    have: Vec<bool>,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    w: Vec<f64>,
}

/// The most sub-intervals of one grid interval (of equal length: the estimate from the
/// whole interval's margin, which falls as `1/k²`) before its box is cut instead, and the
/// finest of the sub-intervals, `1/MAX_SUB_ALL` of the interval, where the box is one
/// interval and the bound still exceeds a limit it is expected to hold (at rest under gravity
/// near a limit, on a long interval of a coarse grid).
const MAX_SUB: usize = 128;
/// The states of a box's enclosures (see [`Enclosures::own`]).
const NONE: u8 = 0;
const INHERITED: u8 = 1;
const OWN: u8 = 2;
const MAX_SUB_ALL: usize = 1024;
/// A box of at least `SPLIT_BOX` intervals is cut rather than an interval of it cut into
/// more than `SPLIT_SUB` sub-intervals (a box's jets cost about as much as 18 point
/// decompositions, and a box's enclosure narrows much faster than its length). Four, not
/// two: where the torque rows leave the curvature margin, the intervals that still exceed a
/// limit are few and scattered over their boxes, and the halving spends fewer of its points
/// on them than a cut spends on jets (the binding PUMA 560 problem at 1000 points: 60 jet
/// evaluations and 111 points instead of 73 and 51).
const SPLIT_SUB: usize = 4;
const SPLIT_BOX: usize = 8;

/// The exact range of the polynomial `c` (ascending) over `[0, l]`: its ends and the roots of
/// its derivative (`dc`, a buffer).
fn range(c: &[f64], l: f64, dc: &mut Vec<f64>, roots: &mut Vec<f64>) -> Iv {
    let ev = |s: f64| c.iter().rev().fold(0.0, |acc, &k| acc * s + k);
    let mut r = Iv::hull(ev(0.0), ev(l));
    if c.len() > 2 {
        dc.clear();
        dc.extend((1..c.len()).map(|k| k as f64 * c[k]));
        crate::roots_into(dc, l, roots);
        for &t in roots.iter() {
            r.include(ev(t));
        }
    }
    r.widen(PAD * r.mag())
}

impl Enclosures {
    /// The enclosures over whole path pieces (the runs of grid intervals on one piece; halves
    /// of the pieces of at most 20 intervals), computed on first use.
    pub(crate) fn new(pre: &Pre, model: &Model, torque: bool, tcp: bool) -> Self {
        let n = pre.n;
        let m = pre.intervals();
        let mut e = Self {
            model: model.clone(),
            n,
            torque,
            tcp,
            span: Vec::new(),
            terms: Vec::new(),
            speed: Vec::new(),
            state: Vec::new(),
            of: vec![0; m],
            pd: PathDynamics::new(model),
            q: vec![Jet::ZERO; n],
            d1: vec![Jet::ZERO; n],
            d2: vec![Jet::ZERO; n],
            coef: Vec::new(),
            deriv: Vec::new(),
            roots: Vec::new(),
            evals: 0,
            sub_of: vec![u32::MAX; m],
            subs: Vec::new(),
            work: None,
            points: 0,
            fv: Vec::new(),
            buf: Default::default(),
            spans: Vec::new(),
        };
        let mut i0 = 0;
        for i in 1..=m {
            if i == m || pre.piece[i] != pre.piece[i0] {
                // A piece of few (long) intervals starts in halves: its whole is nearly always
                // too coarse there.
                let k = if i - i0 <= 20 { 2.min(i - i0) } else { 1 };
                for p in 0..k {
                    e.push(i0 + (i - i0) * p / k, i0 + (i - i0) * (p + 1) / k);
                }
                i0 = i;
            }
        }
        e
    }

    /// Appends the box of intervals `[i0, i1)` (its jets are computed on first use).
    fn push(&mut self, i0: usize, i1: usize) {
        let b = self.span.len();
        self.span.push((i0, i1));
        self.terms.resize((b + 1) * self.n, [Iv::ZERO; 9]);
        self.speed.push([Iv::ZERO; 3]);
        self.state.push(NONE);
        for k in i0..i1 {
            self.of[k] = b as u32;
        }
    }

    /// The box of interval `i`, with enclosures (its own or its parent's).
    fn box_of(&mut self, pre: &Pre, i: usize) -> usize {
        let b = self.of[i] as usize;
        if self.state[b] == NONE {
            self.eval(pre, b);
        }
        b
    }

    /// Computes the own jets of interval `i`'s box where it holds its parent's enclosures:
    /// true if it did (the enclosures are then the tighter of the two).
    fn own(&mut self, pre: &Pre, i: usize) -> bool {
        let b = self.of[i] as usize;
        let inherited = self.state[b] == INHERITED;
        if inherited {
            self.eval(pre, b);
        }
        inherited
    }

    /// The jets of box `b`.
    fn eval(&mut self, pre: &Pre, b: usize) {
        let (i0, i1) = self.span[b];
        let l = pre.s[i1] - pre.s[i0];
        let o = pre.order;
        let mut dc = std::mem::take(&mut self.coef);
        for j in 0..self.n {
            // The polynomial of joint j about s_{i0} and its derivatives: ranges on [0, l].
            let p = &pre.local[(i0 * self.n + j) * o..(i0 * self.n + j + 1) * o];
            let mut r = [Iv::ZERO; 5];
            let mut d = std::mem::take(&mut self.deriv);
            d.clear();
            d.extend_from_slice(p);
            for (k, rk) in r.iter_mut().enumerate() {
                if k > 0 {
                    // Differentiate in place.
                    for t in 1..d.len() {
                        d[t - 1] = t as f64 * d[t];
                    }
                    d.pop();
                }
                if d.is_empty() {
                    break;
                }
                *rk = range(&d, l, &mut dc, &mut self.roots);
            }
            self.deriv = d;
            self.q[j] = Jet::new(r[0], r[1], r[2]);
            self.d1[j] = Jet::new(r[1], r[2], r[3]);
            self.d2[j] = Jet::new(r[2], r[3], r[4]);
        }
        self.coef = dc;
        self.pd.eval(&self.model, &self.q, &self.d1, &self.d2);
        self.evals += 1;
        let pad = |x: Iv| x.widen(PAD * x.mag() + 1e-300);
        // Where the box holds its parent's enclosures, both hold: the intersection.
        let keep = self.state[b] == INHERITED;
        let meet = |new: Iv, old: Iv| {
            if keep {
                Iv {
                    lo: new.lo.max(old.lo),
                    hi: new.hi.min(old.hi),
                }
            } else {
                new
            }
        };
        self.state[b] = OWN;
        if self.torque {
            for j in 0..self.n {
                let (a, bb, c) = (self.pd.a[j], self.pd.b[j], self.pd.c[j]);
                let old = self.terms[b * self.n + j];
                let new = [
                    pad(a.dd() + bb.d().scale(4.0)),
                    pad(bb.dd()),
                    pad(c.dd()),
                    pad(a.v()),
                    pad(bb.v()),
                    pad(c.v()),
                    pad(a.d()),
                    pad(bb.d()),
                    pad(c.d()),
                ];
                self.terms[b * self.n + j] = std::array::from_fn(|k| meet(new[k], old[k]));
            }
        }
        if self.tcp {
            let v = self.pd.tool_velocity;
            let w = v[0].sqr() + v[1].sqr() + v[2].sqr();
            let new = [pad(w.d()), pad(w.dd()), pad(w.v())];
            let old = self.speed[b];
            self.speed[b] = std::array::from_fn(|k| meet(new[k], old[k]));
        }
    }

    /// Cuts the box of interval `i`, of `len` intervals, into about `√len` boxes of about
    /// `√len` intervals (halves where `len < 7`; false when it is a single interval already).
    /// A box's enclosure widens much faster than the box: on a PUMA 560 spline, boxes of a
    /// seventh of a piece bound `a'' + 4 b'` and `b''` about 20 and 40 times closer to their
    /// true largest magnitudes than the whole piece's box, so one cut into many spares the
    /// rounds of halving (each a jet evaluation per half) down to where the bound holds.
    fn split(&mut self, i: usize) -> bool {
        let b = self.of[i] as usize;
        let (i0, i1) = self.span[b];
        let len = i1 - i0;
        if len <= 1 {
            return false;
        }
        let k = ((len as f64).sqrt().round() as usize).clamp(2, len);
        self.span[b] = (i0, i0 + len / k);
        // The parts keep the whole's enclosures until they need their own.
        let from = if self.state[b] == NONE {
            NONE
        } else {
            INHERITED
        };
        self.state[b] = from;
        for p in 1..k {
            let c = self.span.len();
            self.push(i0 + len * p / k, i0 + len * (p + 1) / k);
            self.state[c] = from;
            let n = self.n;
            self.terms.copy_within(b * n..(b + 1) * n, c * n);
            self.speed[c] = self.speed[b];
        }
        true
    }

    /// Interval `i`'s decomposition, at a resolution of at least `k` (a power of two; the
    /// points it has are kept), with the ends from the grid points' own.
    fn sub_at(&mut self, pre: &Pre, i: usize, k: usize) -> usize {
        let n = self.n;
        let at = self.sub_of[i];
        if at == u32::MAX {
            let len = (k + 1) * n;
            let mut sb = Sub {
                k,
                have: vec![false; k + 1],
                a: vec![0.0; len],
                b: vec![0.0; len],
                c: vec![0.0; len],
                w: vec![0.0; len],
            };
            for (p, e) in [(0, 2 * i), (k, 2 * i + 1)] {
                let (r, g) = (p * n..(p + 1) * n, e * n..(e + 1) * n);
                sb.a[r.clone()].copy_from_slice(&pre.ta[g.clone()]);
                sb.b[r.clone()].copy_from_slice(&pre.tb[g.clone()]);
                sb.c[r.clone()].copy_from_slice(&pre.tc[g.clone()]);
                sb.w[r].copy_from_slice(&pre.tv[g]);
                sb.have[p] = true;
            }
            self.sub_of[i] = self.subs.len() as u32;
            self.subs.push(sb);
            return self.subs.len() - 1;
        }
        let sb = &mut self.subs[at as usize];
        if sb.k < k {
            // The same points at the finer resolution.
            let f = k / sb.k;
            let len = (k + 1) * n;
            let mut have = vec![false; k + 1];
            let mut v = [
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
                vec![0.0; len],
            ];
            for p in 0..=sb.k {
                if sb.have[p] {
                    have[p * f] = true;
                    let (r, g) = (p * f * n..(p * f + 1) * n, p * n..(p + 1) * n);
                    for (dst, src) in v.iter_mut().zip([&sb.a, &sb.b, &sb.c, &sb.w]) {
                        dst[r.clone()].copy_from_slice(&src[g.clone()]);
                    }
                }
            }
            let [a, b, c, w] = v;
            *sb = Sub {
                k,
                have,
                a,
                b,
                c,
                w,
            };
        }
        at as usize
    }

    /// Computes point `p` of sub-decomposition `at` of interval `i` (`fv`: the viscous
    /// coefficients).
    fn point(&mut self, pre: &Pre, i: usize, at: usize, p: usize, fv: &[f64]) {
        let n = self.n;
        let o = pre.order;
        let sb = &mut self.subs[at];
        if sb.have[p] {
            return;
        }
        let dl = pre.s[i + 1] - pre.s[i];
        let work = self
            .work
            .get_or_insert_with(|| crate::dynamics::Work::new(&self.model));
        let [q, d1, d2] = &mut self.buf;
        q.resize(n, 0.0);
        d1.resize(n, 0.0);
        d2.resize(n, 0.0);
        let sg = dl * p as f64 / sb.k as f64;
        for j in 0..n {
            let c = &pre.local[(i * n + j) * o..(i * n + j + 1) * o];
            // Horner for the value and the first two derivatives.
            let (mut v, mut d, mut dd) = (0.0, 0.0, 0.0);
            for &cf in c.iter().rev() {
                dd = dd * sg + 2.0 * d;
                d = d * sg + v;
                v = v * sg + cf;
            }
            q[j] = v;
            d1[j] = d;
            d2[j] = dd;
        }
        let r = p * n..(p + 1) * n;
        crate::dynamics::decompose_fused(
            &self.model,
            work,
            q,
            d1,
            d2,
            &mut sb.a[r.clone()],
            &mut sb.b[r.clone()],
            &mut sb.c[r.clone()],
        );
        for j in 0..n {
            sb.w[p * n + j] = fv[j] * d1[j];
        }
        sb.have[p] = true;
        self.points += 1;
    }
}

/// Bounds of joint `j`'s torque (without Coulomb) on interval `i` at `(x0, u)` from the
/// sub-intervals between the points `sub` has: on each, the largest value of the chord of its
/// exact ends plus the bump that (its length)²/8 times the range of `f''` (the box's enclosure
/// `t`) allows ([`bump`]: lower than the larger end plus the whole margin where the chord is
/// steep), and the viscous term's excess over its chord, into `spans`. Also the smallest and largest of the values at the
/// points (which the torque reaches, up to rounding): `[lo, hi, lowest value, highest value]`.
#[allow(clippy::too_many_arguments)]
fn sub_bound(
    sub: &Sub,
    t: &[Iv; 9],
    n: usize,
    j: usize,
    dl: f64,
    x0: f64,
    u: f64,
    w3: f64,
    spans: &mut Vec<(usize, usize, f64, f64)>,
) -> [f64; 4] {
    let k = sub.k;
    let h = dl / k as f64;
    let x_at = |p: usize| (x0 + 2.0 * u * h * p as f64).max(0.0);
    let end = |p: usize, y: f64| {
        let e = p * n + j;
        let (a, b, c) = (sub.a[e] * u, sub.b[e] * y, sub.c[e]);
        let w = if sub.w[e] != 0.0 {
            sub.w[e] * y.sqrt()
        } else {
            0.0
        };
        let pad = PAD * (a.abs() + b.abs() + c.abs() + w.abs()) + 1e-10;
        let v = a + b + c + w;
        (v - pad, v + pad)
    };
    spans.clear();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut pa, mut xa, mut ea) = (0, x_at(0), end(0, x_at(0)));
    let (mut elo, mut ehi) = (ea.0, ea.1);
    for pb in 1..=k {
        if !sub.have[pb] {
            continue;
        }
        let xb = x_at(pb);
        let eb = end(pb, xb);
        let hs = h * (pb - pa) as f64;
        let m = curvature(t, hs, u, xa, xb);
        let (up, down) = ((-m.lo).max(0.0), m.hi.max(0.0));
        let (wa, wb) = (sub.w[pa * n + j], sub.w[pb * n + j]);
        let (vlo, vhi) = if wa != 0.0 || wb != 0.0 {
            viscous_excess(wa, wb, w3, hs, xa, xb)
        } else {
            (0.0, 0.0)
        };
        let (sl, sh) = (-bump(-ea.0, -eb.0, down) + vlo, bump(ea.1, eb.1, up) + vhi);
        spans.push((pa, pb, sl, sh));
        hi = hi.max(sh);
        lo = lo.min(sl);
        ehi = ehi.max(eb.1);
        elo = elo.min(eb.0);
        pa = pb;
        xa = xb;
        ea = eb;
    }
    [lo, hi, elo, ehi]
}

/// Below this share of a limit a box's curvature margin is taken as it is (the limits of an
/// interval that exceeds are tightened by it); above, the box is cut first.
const REFINE: f64 = 2e-4;

/// The largest value over `[0, Δ]` of the chord from `a` to `b` plus `m` times the bump
/// `4 τ (1 − τ)` (`τ = σ/Δ`, `m ≥ 0`): what a function with those end values (at most) and
/// `f'' ≥ −8 m / Δ²` can reach. The concave sum peaks inside where the chord rises by at most
/// `4 m` (at `(a + b)/2 + m + (b − a)²/(16 m)`), at an end otherwise; never above
/// `max(a, b) + m`, and below it by up to `m` where the chord is steep. Widened by a few ulps
/// of the magnitudes for rounding.
fn bump(a: f64, b: f64, m: f64) -> f64 {
    let d = b - a;
    if m > 0.0 && d.abs() < 4.0 * m {
        let v = 0.5 * (a + b) + m + d * d / (16.0 * m);
        v + 1e-15 * (a.abs() + b.abs() + m)
    } else {
        a.max(b)
    }
}

/// `Δ²/8` times the range of `f'' = A u + B x + C` over the interval (`x` in `[xa, xb]`).
fn curvature(t: &[Iv; 9], dl: f64, u: f64, xa: f64, xb: f64) -> Iv {
    let xr = Iv::hull(xa, xb);
    let f2 = t[0].scale(u) + t[1] * xr + t[2];
    f2.scale(0.125 * dl * dl)
}

/// How far the viscous term `w √x` leaves the chord of its end values on the interval:
/// `(below, above)` (`w0`, `w1`: `fv q'` at the ends; `w3`: `sup |fv q'''|`).
fn viscous_excess(w0: f64, w1: f64, w3: f64, dl: f64, x0: f64, x1: f64) -> (f64, f64) {
    let (r0, r1) = (x0.max(0.0).sqrt(), x1.max(0.0).sqrt());
    let prod = -(w1 - w0) * (r1 - r0) / 4.0;
    let er = if r0 + r1 > 0.0 {
        (r1 - r0).powi(2) / (4.0 * (r0 + r1))
    } else {
        0.0
    };
    let ew = 0.125 * dl * dl * w3 * r0.max(r1);
    let (wlo, whi) = (w0.min(w1), w0.max(w1));
    (
        prod.min(0.0) + (wlo * er).min(0.0) - ew,
        prod.max(0.0) + (whi * er).max(0.0) + ew,
    )
}

/// `sup |q'''_j|` on interval `i` (exact from its polynomial).
fn third(pre: &Pre, i: usize, j: usize, dc: &mut Vec<f64>, roots: &mut Vec<f64>) -> f64 {
    let o = pre.order;
    if o < 4 {
        return 0.0;
    }
    let p = &pre.local[(i * pre.n + j) * o..(i * pre.n + j + 1) * o];
    if o == 4 {
        return (6.0 * p[3]).abs();
    }
    let d3: Vec<f64> = (3..o)
        .map(|k| (k * (k - 1) * (k - 2)) as f64 * p[k])
        .collect();
    range(&d3, pre.s[i + 1] - pre.s[i], dc, roots).mag()
}

/// The sub-interval bound of joint `j`'s torque on interval `i` (box `b`): the interval
/// halved, then each sub-interval whose bound exceeds where its margin counts halved again,
/// down to `1/MAX_SUB_ALL` of the interval: `(lo, hi)` without Coulomb. Out of line: only the
/// intervals near a limit come here.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn refine(
    pre: &Pre,
    torque: &crate::Torque,
    enc: &mut Enclosures,
    [i, j, b]: [usize; 3],
    [dl, x0, u, w3]: [f64; 4],
    [au, al, fu, fl]: [f64; 4],
    [over_hi, over_lo]: [bool; 2],
) -> (f64, f64) {
    let n = pre.n;
    let (tu, tl) = (torque.upper[j], torque.lower[j]);
    if enc.fv.len() != n {
        enc.fv = (0..n)
            .map(|q| {
                if torque.friction {
                    torque.model.joints()[q].friction.viscous
                } else {
                    0.0
                }
            })
            .collect();
    }
    let fv = std::mem::take(&mut enc.fv);
    let mut spans = std::mem::take(&mut enc.spans);
    // The middle first, then only the sub-intervals whose bound is too loose are halved (the
    // curvature margin of each falls as the square of its length): near the top of the
    // torque's bump, not where the torque lies well inside the bound anyway.
    let mut at = enc.sub_at(pre, i, 2);
    let mid = enc.subs[at].k / 2;
    enc.point(pre, i, at, mid, &fv);
    let (sl, sh) = loop {
        let sb = &enc.subs[at];
        let [sl, sh, el, eh] =
            sub_bound(sb, &enc.terms[b * n + j], n, j, dl, x0, u, w3, &mut spans);
        // The points show how far the torque goes. A bound is taken where it holds the
        // limit, or where it is within a quarter of their excess over it (the tightening is
        // then within a quarter of the true one), or within half the room they leave.
        let target = |excess: f64, limit: f64| {
            let t = if excess > 0.0 { 0.25 } else { -0.5 } * excess;
            t.max(REFINE * limit.abs())
        };
        let acc_hi = if over_hi {
            (au - fu).max(eh + target(eh + fu - au, tu))
        } else {
            f64::INFINITY
        };
        let acc_lo = if over_lo {
            (al - fl).min(el - target(al - el - fl, tl))
        } else {
            f64::NEG_INFINITY
        };
        if sh <= acc_hi && sl >= acc_lo {
            break (sl, sh);
        }
        let loose = |&(_, _, l, h): &(usize, usize, f64, f64)| h > acc_hi || l < acc_lo;
        let k = sb.k;
        if k < MAX_SUB_ALL && spans.iter().any(|s| s.1 - s.0 == 1 && loose(s)) {
            // A finer resolution, the same points.
            at = enc.sub_at(pre, i, 2 * k);
            for s in spans.iter_mut() {
                s.0 *= 2;
                s.1 *= 2;
            }
        }
        let mut added = false;
        for s in &spans {
            if loose(s) && s.1 - s.0 > 1 {
                enc.point(pre, i, at, (s.0 + s.1) / 2, &fv);
                added = true;
            }
        }
        if !added {
            break (sl, sh);
        }
    };
    enc.spans = spans;
    enc.fv = fv;
    (sl, sh)
}

/// Bounds of the torque of every joint on interval `i` at `(x_i, u)` into `lo`/`hi` (Coulomb
/// included), and the worst ratio to the limits (≤ 1 holds; over the room the limit leaves
/// over gravity and Coulomb where it exceeds). Where the curvature margin of a limit that is
/// exceeded (or of the aim, where one is given) is over [`REFINE`] of it, the interval is cut
/// into sub-intervals, or its box cut.
#[allow(clippy::too_many_arguments)]
pub(crate) fn certify_torque(
    pre: &Pre,
    t: &crate::Torque,
    enc: &mut Enclosures,
    i: usize,
    x0: f64,
    u: f64,
    lo: &mut [f64],
    hi: &mut [f64],
    aim: Option<(&[f64], &[f64])>,
) -> f64 {
    let n = pre.n;
    let dl = pre.s[i + 1] - pre.s[i];
    let x1 = (x0 + 2.0 * dl * u).max(0.0);
    let mut worst = 0.0f64;
    let (mut dc, mut roots) = (Vec::new(), Vec::new());
    for j in 0..n {
        let (e0, e1) = ((2 * i) * n + j, (2 * i + 1) * n + j);
        let end = |e: usize, y: f64| {
            let (a, b, c) = (pre.ta[e] * u, pre.tb[e] * y, pre.tc[e]);
            let w = if pre.tv[e] != 0.0 {
                pre.tv[e] * y.sqrt()
            } else {
                0.0
            };
            // Rounding is relative to the terms of the recursion, which may cancel: an
            // absolute floor as well (1e-10 N·m).
            let pad = PAD * (a.abs() + b.abs() + c.abs() + w.abs()) + 1e-10;
            let v = a + b + c + w;
            (v - pad, v + pad)
        };
        let ((l0, h0), (l1, h1)) = (end(e0, x0.max(0.0)), end(e1, x1));
        let viscous = pre.tv[e0] != 0.0 || pre.tv[e1] != 0.0;
        let w3 = if viscous {
            t.model.joints()[j].friction.viscous.abs() * third(pre, i, j, &mut dc, &mut roots)
        } else {
            0.0
        };
        let (vlo, vhi) = if viscous {
            viscous_excess(pre.tv[e0], pre.tv[e1], w3, dl, x0, x1)
        } else {
            (0.0, 0.0)
        };
        let (fu, fl) = (pre.tfu[i * n + j], pre.tfl[i * n + j]);
        let (tu, tl) = (t.upper[j], t.lower[j]);
        // Where the bound is refined: over the limits, or over the aim where one is given.
        let (au, al) = aim.map_or((tu, tl), |(l, h)| (h[j], l[j]));
        let torque = t;
        let (l, h) = loop {
            let b = enc.box_of(pre, i);
            let t = &enc.terms[b * n + j];
            let m = curvature(t, dl, u, x0, x1);
            // Above the chord by at most -inf f'' Δ²/8, below it by at most sup f'' Δ²/8.
            let (up, down) = ((-m.lo).max(0.0), m.hi.max(0.0));
            let mut h = h0.max(h1) + up + vhi + fu;
            let mut l = l0.min(l1) - down + vlo + fl;
            if !viscous && (h > au || l < al) {
                // First-order bounds, wider than the chord bound near the grid, at times
                // tighter on a coarse box far from a limit: the enclosure of the torque itself
                // over the box, and the ends plus half the interval times the range of
                // f' = a' u + b' x + 2 u b + c'.
                let xr = Iv::hull(x0.max(0.0), x1);
                let f = t[3].scale(u) + t[4] * xr + t[5];
                let f1 = (t[6].scale(u) + t[7] * xr + t[4].scale(2.0 * u) + t[8]).scale(0.5 * dl);
                let (rise, fall) = (f1.hi.max(0.0), (-f1.lo).max(0.0));
                h = h.min(f.hi + fu).min((h0 + rise).max(h1 + fall) + fu);
                l = l.max(f.lo + fl).max((l0 - fall).min(l1 - rise) + fl);
            }
            let over_hi = h > au && up > REFINE * tu;
            let over_lo = l < al && -down < REFINE * tl;
            // A box that holds its parent's enclosures computes its own where they leave a
            // margin over half of REFINE beyond a limit (a smaller one is taken as it is).
            let near = 0.5 * REFINE;
            if ((h > au && up > near * tu) || (l < al && -down < near * tl)) && enc.own(pre, i) {
                continue;
            }
            if !(over_hi || over_lo) {
                break (l, h);
            }
            // Sub-intervals: the margin falls as 1/k², the ends of each are exact. k such that
            // the margin comes under half the room the ends leave (or half their excess), and
            // not under REFINE of the limit.
            let need = |margin: f64, room: f64, limit: f64| {
                let target = (0.5 * room.abs()).max(REFINE * limit.abs());
                (margin / target).sqrt()
            };
            let mut want = 1.0f64;
            if over_hi {
                want = want.max(need(up, au - h0.max(h1) - vhi - fu, tu));
            }
            if over_lo {
                want = want.max(need(down, l0.min(l1) + vlo + fl - al, tl));
            }
            let k = (want.ceil() as usize).max(2).next_power_of_two();
            let (b0, b1) = enc.span[b];
            if (k > MAX_SUB || (k > SPLIT_SUB && b1 - b0 >= SPLIT_BOX)) && enc.split(i) {
                continue;
            }
            let (sl, sh) = refine(
                pre,
                torque,
                enc,
                [i, j, b],
                [dl, x0, u, w3],
                [au, al, fu, fl],
                [over_hi, over_lo],
            );
            break (l.max(sl + fl), h.min(sh + fu));
        };
        lo[j] = lo[j].min(l);
        hi[j] = hi[j].max(h);
        // The ratio of the motion's own torque to the room the limit leaves over gravity and
        // Coulomb friction at the ends (the solver's scale tightens that room), or to the
        // limit where gravity leaves none.
        let ratio = |v: f64, lim: f64, rest: f64| {
            if v / lim <= 1.0 || (lim - rest) / lim <= 0.0 {
                v / lim
            } else {
                (v - rest) / (lim - rest)
            }
        };
        let (c0, c1) = (pre.tc[e0], pre.tc[e1]);
        worst = worst
            .max(ratio(h, tu, c0.max(c1) + fu))
            .max(ratio(l, tl, c0.min(c1) + fl));
        if !(l.is_finite() && h.is_finite()) {
            worst = f64::INFINITY;
        }
    }
    worst
}

/// How close the certified torque range comes to the true one: an interval whose bound is
/// more than this share of the limit beyond the largest (smallest) torque known to be reached
/// is refined once the solution holds.
pub(crate) const RANGE_SLACK: f64 = 5e-3;

/// Narrows the certified torque range of a solution that holds (`x` per grid point, `u` per
/// interval; `tlo`, `thi` per interval and joint, from [`certify_torque`]): the torque at the
/// grid points is reached (the rigid and viscous terms exactly, Coulomb at least at its least),
/// and every interval whose bound leaves that by more than [`RANGE_SLACK`] of the limit is
/// refined towards it (sub-intervals, finer boxes), keeping the smaller bound.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tighten_range(
    pre: &Pre,
    t: &crate::Torque,
    enc: &mut Enclosures,
    x: &[f64],
    u: &[f64],
    tlo: &mut [f64],
    thi: &mut [f64],
) {
    let n = pre.n;
    let m = pre.intervals();
    let (mut top, mut bottom) = (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]);
    for i in 0..m {
        for k in 0..2 {
            let y = x[i + k].max(0.0);
            for j in 0..n {
                let e = (2 * i + k) * n + j;
                let f = pre.ta[e] * u[i] + pre.tb[e] * y + pre.tc[e] + pre.tv[e] * y.sqrt();
                top[j] = top[j].max(f + pre.tfl[i * n + j]);
                bottom[j] = bottom[j].min(f + pre.tfu[i * n + j]);
            }
        }
    }
    let aim_hi: Vec<f64> = (0..n)
        .map(|j| top[j] + RANGE_SLACK * t.upper[j].abs())
        .collect();
    let aim_lo: Vec<f64> = (0..n)
        .map(|j| bottom[j] - RANGE_SLACK * t.lower[j].abs())
        .collect();
    let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..m {
        let r = i * n..(i + 1) * n;
        let loose = (0..n).any(|j| thi[i * n + j] > aim_hi[j] || tlo[i * n + j] < aim_lo[j]);
        if !loose {
            continue;
        }
        lo.fill(f64::INFINITY);
        hi.fill(f64::NEG_INFINITY);
        certify_torque(
            pre,
            t,
            enc,
            i,
            x[i],
            u[i],
            &mut lo,
            &mut hi,
            Some((&aim_lo, &aim_hi)),
        );
        for (j, (l, h)) in tlo[r.clone()].iter_mut().zip(&mut thi[r]).enumerate() {
            *l = l.max(lo[j]);
            *h = h.min(hi[j]);
        }
    }
}

/// Certifies the tool speed on interval `i`: the ratio to the limit and the bound.
pub(crate) fn certify_tcp(
    pre: &Pre,
    t: &crate::TcpSpeed,
    enc: &mut Enclosures,
    i: usize,
    x0: f64,
    u: f64,
) -> (f64, f64) {
    let dl = pre.s[i + 1] - pre.s[i];
    let x1 = (x0 + 2.0 * dl * u).max(0.0);
    let (g0, g1) = (
        pre.gain[2 * i].powi(2) * x0.max(0.0),
        pre.gain[2 * i + 1].powi(2) * x1,
    );
    let v2 = t.speed * t.speed;
    let top = loop {
        let b = enc.box_of(pre, i);
        let [w1, w2, w0] = enc.speed[b];
        // (x W)'' = x W'' + 4 u W'.
        let xr = Iv::hull(x0.max(0.0), x1);
        let f2 = w2 * xr + w1.scale(4.0 * u);
        let m = 0.125 * dl * dl * (-f2.lo).max(0.0);
        // Or the enclosure of x W over the box itself, where that is smaller.
        let top = (g0.max(g1) * (1.0 + 2.0 * PAD) + m).min((w0 * xr).hi) + 1e-24;
        if top > v2 && m > REFINE * v2 && (enc.own(pre, i) || enc.split(i)) {
            continue;
        }
        break top;
    };
    let h = top.sqrt();
    (
        if h.is_finite() {
            h / t.speed
        } else {
            f64::INFINITY
        },
        h,
    )
}

/// The caps on `x = ṡ²` at the two ends of interval `i` by the joints' velocity limits
/// (`cap_jk = (v/q'_jk)²`, `v` the limit of the side `q'` is on there), and where the cost is
/// small, narrowed so that the velocity also holds between the ends. With `χ` the chord of a
/// joint's two caps (linear in `s`, as `x` is), `R = max (q' √χ / v)²` over the interval is
/// exact (the velocity's extremes, as the certificate finds them), and `x_k ≤ cap_jk / R` at
/// both ends keeps `q'² x ≤ v²` everywhere. Where `R` is over 1.05 (the cap changes fast
/// across the interval, where `x` seldom follows it) the caps are left as they are and the
/// certificate decides. Only the joints whose caps come within 5 % of the smallest are
/// narrowed (the others cannot bind). Per end: the cap (infinite for none) and the joint.
pub(crate) fn velocity_caps(
    pre: &Pre,
    lim: &crate::Limits,
    i: usize,
    buf: &mut crate::CertBuf,
) -> [(f64, Option<usize>); 2] {
    let n = pre.n;
    let dl = pre.s[i + 1] - pre.s[i];
    let plain = |j: usize, k: usize| {
        let d = pre.d1[(2 * i + k) * n + j];
        let v = if d > 0.0 {
            lim.velocity_upper[j]
        } else {
            -lim.velocity_lower[j]
        };
        if d == 0.0 {
            f64::INFINITY
        } else {
            (v / d).powi(2)
        }
    };
    let mut low = [f64::INFINITY; 2];
    for j in 0..n {
        for (k, l) in low.iter_mut().enumerate() {
            *l = l.min(plain(j, k));
        }
    }
    let mut out = [(f64::INFINITY, None); 2];
    for j in 0..n {
        let cap = [plain(j, 0), plain(j, 1)];
        let mut c = cap;
        if (cap[0] <= 1.05 * low[0] || cap[1] <= 1.05 * low[1])
            && cap[0].is_finite()
            && cap[1].is_finite()
        {
            let (vu, vl) = (lim.velocity_upper[j], -lim.velocity_lower[j]);
            let u = (cap[1] - cap[0]) / (2.0 * dl);
            let [vmin, vmax, _, _] = crate::interval_extremes(pre, i, j, cap[0], u, buf);
            let r = (vmax.max(0.0) / vu)
                .powi(2)
                .max((vmin.min(0.0) / vl).powi(2))
                .max(1.0);
            if r <= 1.05 {
                c = cap.map(|x| x / r * (1.0 - 1e-13));
            }
        }
        for k in 0..2 {
            if c[k] < out[k].0 {
                out[k] = (c[k], Some(j));
            }
        }
    }
    out
}

/// How much joint `j`'s acceleration limits are narrowed on interval `i` so that the first
/// solution already keeps the acceleration within them between the grid points (the
/// certificate, exact, decides; this only spares it another round). The acceleration
/// `q' u + q'' x` has `(q' u + q'' x)'' = 5 q''' u + q'''' x`, so it leaves the chord of its end
/// values by at most `Δ²/8 (5 |q'''| U + |q''''| X)` with `U`, `X` bounds of `|u|` and `x` that
/// the limits at the interval's ends impose. Zero where that is over 1e-3 of the limit (the
/// rounds then tighten by the excess found), or where nothing bounds `u` and `x`.
pub(crate) fn acceleration_margin(pre: &Pre, lim: &crate::Limits, i: usize, out: &mut [f64]) {
    let n = pre.n;
    let o = pre.order;
    out.fill(0.0);
    if o < 4 {
        return;
    }
    let dl = pre.s[i + 1] - pre.s[i];
    let x = pre.cap[2 * i].max(pre.cap[2 * i + 1]);
    if !x.is_finite() {
        return;
    }
    // |u| from each joint's acceleration limits at each end: |q' u| ≤ a + |q''| x.
    let mut u = f64::INFINITY;
    for k in 0..n {
        let a = lim.acceleration_upper[k].max(-lim.acceleration_lower[k]);
        for e in [2 * i, 2 * i + 1] {
            let (d1, d2) = (pre.d1[e * n + k].abs(), pre.d2[e * n + k].abs());
            if d1 > 0.0 {
                u = u.min((a + d2 * x) / d1);
            }
        }
    }
    for j in 0..n {
        let p = &pre.local[(i * n + j) * o..(i * n + j + 1) * o];
        // sup |q'''| and sup |q''''| on [0, Δ]: the sums of the magnitudes of their terms.
        let (mut d3, mut d4) = (0.0f64, 0.0f64);
        for t in 3..o {
            let f = (t * (t - 1) * (t - 2)) as f64 * p[t].abs();
            d3 += f * dl.powi(t as i32 - 3);
            if t >= 4 {
                d4 += f * (t - 3) as f64 * dl.powi(t as i32 - 4);
            }
        }
        let m = 0.125 * dl * dl * (5.0 * d3 * u + d4 * x) * (1.0 + 1e-6);
        let a = lim.acceleration_upper[j].min(-lim.acceleration_lower[j]);
        if m.is_finite() && m <= 1e-3 * a {
            out[j] = m;
        }
    }
}

/// The enclosures `[a'' + 4 b', b'', c'']` of joint `j`'s torque terms over the box of
/// interval `i` (its jets computed on first use): what [`certify_torque`]'s curvature margin is
/// made of, for the solver to leave that margin beforehand (`crate::torque_margins`).
impl Enclosures {
    pub(crate) fn curvature_terms(&mut self, pre: &Pre, i: usize, j: usize) -> [Iv; 3] {
        let b = self.box_of(pre, i);
        let t = &self.terms[b * self.n + j];
        [t[0], t[1], t[2]]
    }

    /// The intervals `[i0, i1)` of the box of interval `i`.
    pub(crate) fn box_span(&self, i: usize) -> (usize, usize) {
        self.span[self.of[i] as usize]
    }

    /// Cuts the box of interval `i` into `k` boxes of about equal length (at most its length).
    pub(crate) fn cut_into(&mut self, i: usize, k: usize) {
        let b = self.of[i] as usize;
        let (i0, i1) = self.span[b];
        let len = i1 - i0;
        let k = k.min(len);
        if k < 2 {
            return;
        }
        // Each part computes its own jets on first use (the solver wants the tighter bound).
        self.span[b] = (i0, i0 + len / k);
        self.state[b] = NONE;
        for p in 1..k {
            self.push(i0 + len * p / k, i0 + len * (p + 1) / k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{dynamics, parameterize, JointPath, Limits, Options, TcpSpeed, Torque};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use soave_robot::{jacobian, rnea_with, Terms};
    use soave_traj::interp::{cubic_spline_multi, SplineEnds};

    /// A 7R arm in URDF: offsets, joints about y and x as well as z (the general rotation),
    /// masses, and viscous and Coulomb friction.
    const ARM7: &str = r#"<?xml version="1.0"?>
<robot name="arm7">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="4"/><inertia ixx="0.05" iyy="0.05" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.02 0 0.15"/><mass value="3.5"/><inertia ixx="0.04" iyy="0.04" izz="0.01" ixy="0.001" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0 0.01 0.12"/><mass value="3"/><inertia ixx="0.03" iyy="0.03" izz="0.01" ixy="0" ixz="0.002" iyz="0"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0 0 0.08"/><mass value="1.5"/><inertia ixx="0.01" iyy="0.01" izz="0.005" ixy="0" ixz="0" iyz="0.001"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0.03 0 0"/><mass value="1"/><inertia ixx="0.004" iyy="0.005" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l7"><inertial><origin xyz="0 0 0.03"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="150" velocity="3"/><dynamics damping="2" friction="1.5"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0.05 0.2" rpy="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="150" velocity="3"/><dynamics damping="2" friction="1.5"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 -0.02 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="80" velocity="3"/><dynamics damping="1" friction="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0.02 0 0.25" rpy="0 0.2 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="80" velocity="3"/><dynamics damping="1" friction="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="30" velocity="4"/><dynamics damping="0.5" friction="0.5"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><origin xyz="0 0 0.12"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="20" velocity="4"/><dynamics damping="0.3" friction="0.3"/></joint>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/><origin xyz="0.06 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/><dynamics damping="0.1" friction="0.2"/></joint>
  <joint name="flange" type="fixed"><parent link="l7"/><child link="tool"/><origin xyz="0.05 0 0.02"/></joint>
</robot>"#;

    fn arms() -> Vec<(&'static str, Model)> {
        vec![
            ("puma560", soave_robot::builtin("puma560").unwrap()),
            ("ur5e", soave_robot::builtin("ur5e").unwrap()),
            ("arm7", Model::from_urdf_str(ARM7, None).unwrap()),
        ]
    }

    fn spline(rng: &mut ChaCha8Rng, dof: usize, points: usize, amp: f64) -> JointPath {
        let t: Vec<f64> = (0..points)
            .map(|i| i as f64 / (points - 1) as f64)
            .collect();
        let way: Vec<Vec<f64>> = (0..dof)
            .map(|_| (0..points).map(|_| rng.random_range(-amp..amp)).collect())
            .collect();
        let refs: Vec<&[f64]> = way.iter().map(Vec::as_slice).collect();
        let ends = SplineEnds::Clamped {
            start: 0.0,
            end: 0.0,
        };
        JointPath::new(&cubic_spline_multi(&t, &refs, &[ends]).unwrap()).unwrap()
    }

    /// Torque limits that bind: the largest gravity torque along the path and a share of the
    /// effort limit (with the Coulomb friction where it counts).
    fn binding_limits(
        m: &Model,
        path: &JointPath,
        rng: &mut ChaCha8Rng,
        friction: bool,
    ) -> Vec<f64> {
        let n = m.dof();
        let mut d = m.data();
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut g = vec![0.0f64; n];
        for k in 0..=200 {
            let s = path.start() + (path.end() - path.start()) * k as f64 / 200.0;
            path.eval_into(s, &mut q, &mut d1, &mut d2);
            let t = soave_robot::gravity_torques(m, &mut d, &q).unwrap();
            for j in 0..n {
                g[j] = g[j].max(t[j].abs());
            }
        }
        let e = m.effort_limits();
        (0..n)
            .map(|j| {
                let f = &m.joints()[j].friction;
                let c = if friction {
                    f.coulomb(1.0).abs().max(f.coulomb(-1.0).abs())
                } else {
                    0.0
                };
                1.1 * g[j] + c + rng.random_range(0.03..0.15) * e[j].min(200.0)
            })
            .collect()
    }

    /// The torque and tool-speed bounds of every interval of a result hold at many random
    /// points inside it (the full RNEA with every term of the limit), and at 1 kHz over the
    /// motion; near a limit they are within a small share of the largest torque sampled.
    #[test]
    fn certified_bounds_hold_inside_every_interval_and_are_tight_near_the_limits() {
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        let (mut binding, mut excess, mut samples) = (0usize, Vec::new(), 0usize);
        let mut jets = 0;
        let mut tcp_excess = Vec::new();
        for (name, m) in arms() {
            let n = m.dof();
            let mut data = m.data();
            for case in 0..3 {
                let friction = case != 1;
                let points = rng.random_range(5..10);
                let path = spline(&mut rng, n, points, 1.2);
                let tau = binding_limits(&m, &path, &mut rng, friction);
                let lo: Vec<f64> = tau.iter().map(|t| -t).collect();
                let tcp = 0.6 + 0.2 * case as f64;
                let lim = Limits::symmetric(&vec![3.0; n], &vec![20.0; n])
                    .unwrap()
                    .with_torque(Torque::new(m.clone(), &lo, &tau, friction).unwrap())
                    .with_tcp_speed(TcpSpeed::new(m.clone(), tcp).unwrap());
                let grid = [300, 1000, 200][case];
                let o = Options {
                    grid,
                    ..Options::default()
                };
                let p = parameterize(&path, &lim, &o)
                    .unwrap_or_else(|e| panic!("{name} case {case}: {e}"));
                let pre = crate::precompute(&path, p.grid().to_vec(), &lim);
                let mut enc = Enclosures::new(&pre, &m, true, true);
                let t = lim.torque.as_ref().unwrap();
                let ts = lim.tcp_speed.as_ref().unwrap();
                let terms = Terms {
                    gravity: true,
                    friction,
                    armature: true,
                };
                let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                let (mut blo, mut bhi) = (vec![0.0; n], vec![0.0; n]);
                for i in 0..pre.intervals() {
                    let (x0, u) = (p.path_speed_squared()[i], p.path_acceleration()[i]);
                    blo.fill(f64::INFINITY);
                    bhi.fill(f64::NEG_INFINITY);
                    // (Its boxes are refined in another order than the solver's, so its ratio
                    // to the limits may differ from theirs by the refinement tolerance.)
                    certify_torque(&pre, t, &mut enc, i, x0, u, &mut blo, &mut bhi, None);
                    let (_, vb) = certify_tcp(&pre, ts, &mut enc, i, x0, u);
                    let dl = pre.s[i + 1] - pre.s[i];
                    let (mut top, mut bottom) =
                        (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]);
                    let mut vtop = 0.0f64;
                    for k in 0..42 {
                        let sg = match k {
                            0 => 0.0,
                            1 => dl,
                            _ => rng.random_range(0.0..dl),
                        };
                        path.eval_in_piece(pre.piece[i], pre.s[i] + sg, &mut q, &mut d1, &mut d2);
                        let sd = (x0 + 2.0 * u * sg).max(0.0).sqrt();
                        let qd: Vec<f64> = d1.iter().map(|v| v * sd).collect();
                        let qdd: Vec<f64> = (0..n).map(|j| d1[j] * u + d2[j] * sd * sd).collect();
                        let tq = rnea_with(&m, &mut data, &q, &qd, &qdd, terms).unwrap();
                        for j in 0..n {
                            assert!(
                                blo[j] <= tq[j] && tq[j] <= bhi[j],
                                "{name} case {case} interval {i} joint {j}: {} outside [{}, {}]",
                                tq[j],
                                blo[j],
                                bhi[j]
                            );
                            top[j] = top[j].max(tq[j]);
                            bottom[j] = bottom[j].min(tq[j]);
                        }
                        let jac = jacobian(&m, &mut data, &q).unwrap();
                        let v = (jac.fixed_rows::<3>(0)
                            * soave_robot::nalgebra::DVector::from_column_slice(&qd))
                        .norm();
                        assert!(
                            v <= vb,
                            "{name} case {case} interval {i}: tool speed {v} > {vb}"
                        );
                        vtop = vtop.max(v);
                        samples += 1;
                    }
                    for j in 0..n {
                        // Where the torque comes within 2 % of a limit: how far the bound is
                        // above the largest sample.
                        if top[j] >= 0.98 * tau[j] {
                            binding += 1;
                            excess.push((bhi[j] - top[j]) / tau[j]);
                        }
                        if bottom[j] <= 0.98 * lo[j] {
                            binding += 1;
                            excess.push((bottom[j] - blo[j]) / tau[j]);
                        }
                    }
                    if vtop >= 0.98 * tcp {
                        tcp_excess.push((vb - vtop) / tcp);
                    }
                }
                jets += enc.evals;
                // The whole motion at 1 kHz: within the limits and the certified range.
                let (rlo, rhi) = p.torque_range().unwrap();
                let steps = (p.duration() * 1000.0).ceil() as usize;
                let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
                for k in 0..=steps {
                    let time = (k as f64 * 1e-3).min(p.duration());
                    p.eval_into(time, &mut q, &mut qd, &mut qdd);
                    let tq = rnea_with(&m, &mut data, &q, &qd, &qdd, terms).unwrap();
                    for j in 0..n {
                        assert!(
                            tq[j].abs() <= tau[j] * (1.0 + 1e-9),
                            "{name} case {case} at {time}"
                        );
                        assert!(
                            rlo[j] <= tq[j] && tq[j] <= rhi[j],
                            "{name} case {case} at {time}"
                        );
                    }
                }
            }
        }
        excess.sort_by(f64::total_cmp);
        tcp_excess.sort_by(f64::total_cmp);
        let worst = excess.last().copied().unwrap_or(0.0);
        let median = excess.get(excess.len() / 2).copied().unwrap_or(0.0);
        eprintln!("{jets} box enclosures (jets) for the re-certification");
        eprintln!(
            "{samples} samples; {binding} torques within 2 % of a limit: the bound above the \
             largest sample by {median:.1e} of the limit (median), {worst:.1e} (largest); tool \
             speed: {} intervals within 2 %, {:.1e} (median), {:.1e} (largest)",
            tcp_excess.len(),
            tcp_excess.get(tcp_excess.len() / 2).copied().unwrap_or(0.0),
            tcp_excess.last().copied().unwrap_or(0.0)
        );
        assert!(binding > 200, "only {binding} bounds near a limit");
        assert!(
            worst < 2e-2 && median < 5e-4,
            "loose: median {median:e}, largest {worst:e}"
        );
        let tmed = tcp_excess.get(tcp_excess.len() / 2).copied().unwrap_or(1.0);
        let tmax = tcp_excess.last().copied().unwrap_or(1.0);
        assert!(
            tcp_excess.len() > 100 && tmed < 5e-4 && tmax < 5e-2,
            "tool speed: {tmed:e} {tmax:e}"
        );
    }

    /// The enclosures of a box hold the values and derivatives of `a`, `b`, `c` (by central
    /// differences of the point decomposition) and of the squared tool speed per unit of `ṡ²`
    /// at random points of the box, on boxes of many sizes.
    #[test]
    fn box_enclosures_hold_the_derivatives_along_the_path() {
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let (mut checked, mut inherited, mut own) = (0, 0, 0);
        for (name, m) in arms() {
            let n = m.dof();
            let path = spline(&mut rng, n, 6, 1.5);
            let lim = Limits::symmetric(&vec![3.0; n], &vec![20.0; n])
                .unwrap()
                .with_torque(Torque::from_model(m.clone(), false).unwrap());
            let mut s: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
            s.extend_from_slice(path.breaks());
            s.sort_by(f64::total_cmp);
            s.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
            let pre = crate::precompute(&path, s, &lim);
            let mut enc = Enclosures::new(&pre, &m, true, true);
            let mut w = dynamics::Work::new(&m);
            let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let h = 1e-4;
            for trial in 0..300 {
                let i = rng.random_range(0..pre.intervals());
                // Boxes of every size: halve some on the way.
                if trial % 3 == 0 {
                    enc.split(i);
                }
                let bx = enc.box_of(&pre, i);
                // A cut box holds its parent's enclosures until asked for its own (then the
                // intersection of both): check either.
                match enc.state[bx] {
                    INHERITED if trial % 2 == 0 => {
                        assert!(enc.own(&pre, i));
                        own += 1;
                    }
                    INHERITED => inherited += 1,
                    _ => {}
                }
                let (i0, i1) = enc.span[bx];
                let (lo, hi) = (pre.s[i0] + 1.5 * h, pre.s[i1] - 1.5 * h);
                if hi <= lo {
                    continue;
                }
                let sm = rng.random_range(lo..hi);
                let mut at = |s: f64| -> (Vec<f64>, f64) {
                    path.eval_in_piece(pre.piece[i], s, &mut q, &mut d1, &mut d2);
                    dynamics::decompose_fused(&m, &mut w, &q, &d1, &d2, &mut a, &mut b, &mut c);
                    let g = dynamics::tcp_gain(&m, &mut w, &q, &d1);
                    let mut v = a.clone();
                    v.extend(&b);
                    v.extend(&c);
                    (v, g * g)
                };
                let ((fm, wm), (f0, w0), (fp, wp)) = (at(sm - h), at(sm), at(sm + h));
                let d1f = |k: usize| (fp[k] - fm[k]) / (2.0 * h);
                let d2f = |k: usize| (fp[k] - 2.0 * f0[k] + fm[k]) / (h * h);
                for j in 0..n {
                    let t = &enc.terms[bx * n + j];
                    let (ka, kb, kc) = (j, n + j, 2 * n + j);
                    let scale = 1.0 + f0[ka].abs() + f0[kb].abs() + f0[kc].abs();
                    let tol = 1e-3 * scale + 1e-4 * (t[0].mag() + t[1].mag() + t[2].mag());
                    let inside = |x: Iv, v: f64| x.lo - tol <= v && v <= x.hi + tol;
                    assert!(
                        inside(t[0], d2f(ka) + 4.0 * d1f(kb)),
                        "{name} {j}: a''+4b' {} {:?}",
                        d2f(ka) + 4.0 * d1f(kb),
                        t[0]
                    );
                    assert!(
                        inside(t[1], d2f(kb)),
                        "{name} {j}: b'' {} {:?}",
                        d2f(kb),
                        t[1]
                    );
                    assert!(
                        inside(t[2], d2f(kc)),
                        "{name} {j}: c'' {} {:?}",
                        d2f(kc),
                        t[2]
                    );
                    assert!(
                        t[3].contains(f0[ka]) && t[4].contains(f0[kb]) && t[5].contains(f0[kc]),
                        "{name} {j}: values"
                    );
                    let tol1 = 1e-6 * scale + 1e-6 * (t[6].mag() + t[7].mag() + t[8].mag());
                    let in1 = |x: Iv, v: f64| x.lo - tol1 <= v && v <= x.hi + tol1;
                    assert!(
                        in1(t[6], d1f(ka)) && in1(t[7], d1f(kb)) && in1(t[8], d1f(kc)),
                        "{name} {j}: first derivatives"
                    );
                }
                let [s1, s2, s0] = enc.speed[bx];
                let tol = 1e-3 * (1.0 + w0.abs()) + 1e-4 * (s1.mag() + s2.mag());
                assert!(s0.contains(w0), "{name}: W {w0} {s0:?}");
                assert!(
                    s1.lo - tol <= (wp - wm) / (2.0 * h) && (wp - wm) / (2.0 * h) <= s1.hi + tol,
                    "{name}: W'"
                );
                let w2 = (wp - 2.0 * w0 + wm) / (h * h);
                assert!(
                    s2.lo - tol <= w2 && w2 <= s2.hi + tol,
                    "{name}: W'' {w2} {s2:?}"
                );
                checked += 1;
            }
        }
        assert!(
            checked > 600 && inherited > 50 && own > 50,
            "{checked} {inherited} {own}"
        );
    }
}
