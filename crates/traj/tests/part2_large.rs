//! Long splines: the blocked elimination (blocks of 2048 points that start from a guess and
//! converge over 128 points of overlap), its threads, and the shared-breaks evaluation. Each
//! is checked against an independent path: the sequential one-joint sweep, a single thread,
//! the per-plan evaluation.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_traj::interp::{
    cubic_spline, cubic_spline_multi, cubic_spline_rows, eval_sorted_into, eval_sorted_multi,
    eval_sorted_multi_vec, SplineEnds,
};
use soave_traj::{parallel, Error, PiecewisePolynomial};

/// Times with steps drawn log-uniformly from [10^lo, 10^hi] s.
fn times(rng: &mut ChaCha8Rng, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    let mut t = vec![0.0; n];
    for k in 1..n {
        t[k] = t[k - 1] + 10f64.powf(rng.random_range(lo..hi));
    }
    t
}

fn largest(p: &PiecewisePolynomial) -> f64 {
    p.coefficients().iter().fold(1.0f64, |s, c| s.max(c.abs()))
}

const ENDS: [SplineEnds; 3] = [
    SplineEnds::Natural,
    SplineEnds::Clamped {
        start: 0.7,
        end: -2.0,
    },
    SplineEnds::Acceleration {
        start: 3.0,
        end: -1.0,
    },
];

#[test]
fn blocked_elimination_equals_the_sequential_sweep() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    // Even spacing and steps spread over four decades (the guess is forgotten at a rate that
    // does not depend on the spacing), across block boundaries (n > 2048).
    for (n, lo, hi) in [
        (9000, -0.3, 0.2),
        (7000, -2.0, 2.0),
        (2049, -1.0, 1.0),
        (2050, -0.1, 0.1),
    ] {
        let t = times(&mut rng, n, lo, hi);
        for ends in ENDS {
            let joints: Vec<Vec<f64>> = (0..3)
                .map(|_| (0..n).map(|_| rng.random_range(-9.0..9.0)).collect())
                .collect();
            let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
            let blocked = cubic_spline_multi(&t, &refs, &[ends]).unwrap();
            for (q, b) in joints.iter().zip(&blocked) {
                let one = cubic_spline(&t, q, ends).unwrap();
                let s = largest(&one);
                for (x, y) in b.coefficients().iter().zip(one.coefficients()) {
                    assert!(
                        (x - y).abs() <= 1e-12 * s,
                        "n={n} {ends:?}: {x} vs {y} (scale {s})"
                    );
                }
                assert_eq!(b.breaks(), one.breaks());
            }
        }
    }
}

#[test]
fn threads_give_the_single_thread_result_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(43);
    let n = 3 * parallel::MIN_WORK + 17;
    let t = times(&mut rng, n, -0.5, 0.5);
    let m = 2;
    let rows: Vec<f64> = (0..n * m).map(|_| rng.random_range(-1.0..1.0)).collect();
    let col: Vec<f64> = (0..n).map(|k| rows[k * m]).collect();
    let x: Vec<f64> = (0..n)
        .map(|k| t[n - 1] * k as f64 / (n - 1) as f64)
        .collect();
    let run = |threads: usize| {
        parallel::set_threads(threads).unwrap();
        let many = cubic_spline_rows(&t, &rows, m, &[SplineEnds::Natural]).unwrap();
        let one = cubic_spline(&t, &col, SplineEnds::Natural).unwrap();
        let refs: Vec<&PiecewisePolynomial> = many.iter().collect();
        let mut out = vec![0.0; n * m * 3];
        eval_sorted_multi(&refs, &x, 2, &mut out).unwrap();
        (many, one, out)
    };
    let single = run(1);
    let several = run(3);
    parallel::set_threads(parallel::threads().max(1)).unwrap();
    assert!(
        single.0 == several.0,
        "the plans differ between 1 and 3 threads"
    );
    assert!(
        single.2 == several.2,
        "the samples differ between 1 and 3 threads"
    );
    assert!(
        single.1 == several.1,
        "the one-joint plan differs between 1 and 3 threads"
    );
}

#[test]
fn shared_breaks_evaluation_equals_per_plan_evaluation() {
    let mut rng = ChaCha8Rng::seed_from_u64(47);
    let n = 5000;
    let t = times(&mut rng, n, -1.0, 0.5);
    let joints: Vec<Vec<f64>> = (0..7)
        .map(|_| (0..n).map(|_| rng.random_range(-3.0..3.0)).collect())
        .collect();
    let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
    let plans = cubic_spline_multi(&t, &refs, &[SplineEnds::Natural]).unwrap();
    assert!(plans.iter().all(|p| p.shares_breaks_with(&plans[0])));
    // Increasing times with repeats and the ends, then times out of order and outside.
    let mut x: Vec<f64> = (0..3 * n)
        .map(|k| t[n - 1] * k as f64 / (3 * n - 1) as f64)
        .collect();
    x.extend([t[0] - 1.0, t[n - 1] + 1.0, t[n / 2], t[7], t[7], t[n - 2]]);
    for d in 0..4 {
        let w = d + 1;
        let pr: Vec<&PiecewisePolynomial> = plans.iter().collect();
        let mut all = vec![0.0; x.len() * 7 * w];
        eval_sorted_multi(&pr, &x, d, &mut all).unwrap();
        for (j, p) in plans.iter().enumerate() {
            let mut one = vec![0.0; x.len() * w];
            eval_sorted_into(p, &x, d, &mut one).unwrap();
            for k in 0..x.len() {
                assert_eq!(
                    &all[(k * 7 + j) * w..(k * 7 + j + 1) * w],
                    &one[k * w..(k + 1) * w]
                );
            }
        }
    }
}

#[test]
fn overflowing_splines_are_errors_that_name_the_cause() {
    let t: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-3).collect();
    let q: Vec<f64> = (0..3000)
        .map(|k| if k % 2 == 0 { 1e305 } else { -1e305 })
        .collect();
    for joints in [vec![&q[..]], vec![&q[..], &q[..]]] {
        match cubic_spline_multi(&t, &joints, &[SplineEnds::Natural]) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "q"),
            other => panic!("expected an error naming q, got {other:?}"),
        }
    }
    let t: Vec<f64> = (0..3000).map(|k| k as f64 * 1e160).collect();
    let q: Vec<f64> = (0..3000).map(|k| (k as f64).sin()).collect();
    for joints in [vec![&q[..]], vec![&q[..], &q[..]]] {
        match cubic_spline_multi(&t, &joints, &[SplineEnds::Natural]) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "t"),
            other => panic!("expected an error naming t, got {other:?}"),
        }
    }
}

#[test]
fn one_shared_block_and_one_vector_per_joint_agree_exactly() {
    // 7 joints of 20 000 points: 4.5 MB of coefficients, held in one block; 2 joints of the
    // same points: a vector each. The same elimination, so the same numbers.
    let mut rng = ChaCha8Rng::seed_from_u64(53);
    let n = 20_000;
    let t = times(&mut rng, n, -0.5, 0.5);
    let joints: Vec<Vec<f64>> = (0..7)
        .map(|_| (0..n).map(|_| rng.random_range(-4.0..4.0)).collect())
        .collect();
    let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
    let seven = cubic_spline_multi(&t, &refs, &[SplineEnds::Natural]).unwrap();
    for pair in refs.chunks(2) {
        let mut two = cubic_spline_multi(&t, &[pair[0], pair[0]], &[SplineEnds::Natural]).unwrap();
        let p = two.swap_remove(0);
        let j = joints.iter().position(|q| q.as_slice() == pair[0]).unwrap();
        assert!(p == seven[j], "joint {j} differs");
        assert!(p.shares_breaks_with(&two[0]) && seven[j].shares_breaks_with(&seven[0]));
    }
}

/// The evaluation into a new vector (written once, in chunks, on threads) gives exactly the
/// numbers of the evaluation into a given buffer: several joints, one joint, every number of
/// derivatives, a plan that is not a cubic (the fallback), and the errors.
#[test]
fn evaluation_into_a_new_vector_equals_evaluation_into_a_buffer() {
    let mut rng = ChaCha8Rng::seed_from_u64(53);
    let n = 2 * parallel::MIN_WORK + 333;
    let t = times(&mut rng, n, -0.7, 0.3);
    let m = 3;
    let rows: Vec<f64> = (0..n * m).map(|_| rng.random_range(-2.0..2.0)).collect();
    let plans = cubic_spline_rows(&t, &rows, m, &[SplineEnds::Natural]).unwrap();
    let refs: Vec<&PiecewisePolynomial> = plans.iter().collect();
    // Increasing sample times past both ends, some repeated.
    let mut x: Vec<f64> = (0..n + 50)
        .map(|_| rng.random_range(t[0] - 1.0..t[n - 1] + 1.0))
        .collect();
    x.sort_by(f64::total_cmp);
    x[7] = x[6];
    let coeffs: Vec<f64> = (0..12).map(|_| rng.random_range(-1.0..1.0)).collect();
    let quintic = Some(PiecewisePolynomial::new(vec![-0.5, 1.0, 2.5], 6, coeffs).unwrap());
    for threads in [1, 2, 3] {
        parallel::set_threads(threads).unwrap();
        for d in 0..=3 {
            for set in [&refs[..], &refs[1..2]] {
                let mut want = vec![0.0; x.len() * set.len() * (d + 1)];
                eval_sorted_multi(set, &x, d, &mut want).unwrap();
                let got = eval_sorted_multi_vec(set, &x, d).unwrap();
                assert!(
                    got == want,
                    "{} plans, {d} derivatives, {threads} threads",
                    set.len()
                );
            }
            if let Some(q) = &quintic {
                let xs: Vec<f64> = (0..1000).map(|k| k as f64 * 0.003 - 0.5).collect();
                let mut want = vec![0.0; xs.len() * (d + 1)];
                eval_sorted_multi(&[q], &xs, d, &mut want).unwrap();
                assert!(eval_sorted_multi_vec(&[q], &xs, d).unwrap() == want);
            }
        }
    }
    parallel::set_threads(2).unwrap();
    assert!(eval_sorted_multi_vec(&refs, &x, 4).is_err());
    assert!(eval_sorted_multi_vec(&refs, &[], 2).unwrap().is_empty());
    assert!(eval_sorted_multi_vec(&[], &x, 2).unwrap().is_empty());
}

/// A long spline of one joint is swept in ranges of 65536 pieces that threads share, each from
/// a guess 128 points before it: it equals the blocked elimination (itself tested against the
/// sequential sweep above) to rounding, whatever the threads, and is C2 across the ranges.
#[test]
fn one_joint_in_ranges_equals_the_blocked_elimination() {
    let mut rng = ChaCha8Rng::seed_from_u64(59);
    // Ranges of 65536 pieces: a last range of one piece, of two, exact multiples, and uneven.
    for (n, lo, hi) in [
        (2 * 65536 + 1001, -0.2, 0.2),
        (2 * 65536 + 1001, -2.0, 2.0),
        (65536 + 2, -1.0, 1.0),
        (65536 + 3, -1.0, 1.0),
        (2 * 65536 + 1, -0.5, 0.5),
    ] {
        let t = times(&mut rng, n, lo, hi);
        for ends in ENDS {
            let q: Vec<f64> = (0..n).map(|_| rng.random_range(-5.0..5.0)).collect();
            let blocked = cubic_spline_rows(&t, &q, 1, &[ends]).unwrap().remove(0);
            let mut by_threads = Vec::new();
            for threads in [1, 2, 3] {
                parallel::set_threads(threads).unwrap();
                by_threads.push(cubic_spline(&t, &q, ends).unwrap());
            }
            parallel::set_threads(2).unwrap();
            let ranges = &by_threads[0];
            assert!(
                by_threads.iter().all(|p| p == ranges),
                "{ends:?}: threads differ"
            );
            let s = largest(ranges);
            for (x, y) in ranges.coefficients().iter().zip(blocked.coefficients()) {
                assert!(
                    (x - y).abs() <= 1e-12 * s,
                    "{ends:?}: {x} vs {y} (scale {s})"
                );
            }
            // Through the points, and C2 where ranges meet: the left piece's end against the
            // right piece's start.
            for k in [65535, 65536, 65537, 131072, 131073]
                .into_iter()
                .filter(|&k| k < n - 1)
            {
                let c = ranges.coefficients();
                let (l, r) = (&c[4 * (k - 1)..4 * k], &c[4 * k..4 * k + 4]);
                let h = t[k] - t[k - 1];
                let q_left = l[0] + h * (l[1] + h * (l[2] + h * l[3]));
                let v_left = l[1] + h * (2.0 * l[2] + 3.0 * h * l[3]);
                let a_left = 2.0 * l[2] + 6.0 * h * l[3];
                assert!((r[0] - q[k]).abs() <= 1e-12 * s, "{ends:?} at {k}");
                assert!((q_left - q[k]).abs() <= 1e-9 * s, "{ends:?} at {k}");
                assert!((v_left - r[1]).abs() <= 1e-9 * s, "{ends:?} at {k}");
                assert!(
                    (a_left - 2.0 * r[2]).abs() <= 1e-8 * s / h.min(1.0),
                    "{ends:?} at {k}"
                );
            }
        }
    }
}

/// The bound that every piece stays within f64 is decided for a whole spline from the sums of
/// its coefficients' absolute values and the span of its times, and piece by piece only when
/// that bound overflows. Positions of 1e300 to 4e307 at steps of 1 s are such cases: each
/// piece's bound is finite, but the sums over thousands of pieces times the span cubed are not.
/// Those splines must still be built (every path: one joint, its ranges past 65536 pieces,
/// several joints from columns and from rows), and positions of 6e307, where the bound of some
/// piece overflows, must still be an error naming q with its value (the verdicts are those of
/// the bound computed for every piece, which this replaced: the same from 1e306 to 1e308).
#[test]
fn splines_near_the_limits_of_f64_are_decided_piece_by_piece() {
    for n in [3000, 70_000] {
        let t: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let wave: Vec<f64> = (0..n).map(|k| (k as f64 * 0.7).sin()).collect();
        let build = |scale: f64| {
            let q: Vec<f64> = wave.iter().map(|x| scale * x).collect();
            let neg: Vec<f64> = q.iter().map(|x| -x).collect();
            let rows: Vec<f64> = q.iter().flat_map(|&x| [x, -x]).collect();
            [
                cubic_spline(&t, &q, SplineEnds::Natural).map(|p| vec![p]),
                cubic_spline_multi(&t, &[&q, &neg], &[SplineEnds::Natural]),
                cubic_spline_rows(&t, &rows, 2, &[SplineEnds::Natural]),
            ]
        };
        for scale in [1e300, 4e307] {
            let [one, cols, from_rows] = build(scale).map(Result::unwrap);
            // The sums' bound, as the builders compute it, is infinite: the pieces were
            // tested one by one.
            let c = one[0].coefficients();
            let s: Vec<f64> = (0..4)
                .map(|i| c.iter().skip(i).step_by(4).map(|x| x.abs()).sum())
                .collect();
            let l = t[n - 1] - t[0];
            let b0 = s[0] + l * (s[1] + l * (s[2] + l * s[3]));
            assert!(b0.is_infinite(), "n = {n}, scale {scale}: {b0}");
            for p in [&one[0], &cols[0], &cols[1], &from_rows[0], &from_rows[1]] {
                // Every piece within f64 (PiecewisePolynomial::new checks each one).
                PiecewisePolynomial::new(t.clone(), 4, p.coefficients().to_vec()).unwrap();
                assert!(largest(p) >= 0.9 * scale, "{}", largest(p));
            }
            // Columns and rows take the same blocked elimination; one joint its own sweep,
            // equal to rounding.
            assert!(cols == from_rows);
            let worst = c
                .iter()
                .zip(cols[0].coefficients())
                .fold(0.0f64, |w, (a, b)| w.max((a - b).abs()));
            assert!(worst < 1e-12 * largest(&one[0]), "{worst}");
        }
        for e in build(6e307) {
            match e {
                Err(Error::InvalidParameter { name, value, .. }) => {
                    assert_eq!(name, "q");
                    assert!(value > 5.9e307, "{value}");
                }
                other => panic!("n = {n}: expected an error naming q, got {other:?}"),
            }
        }
    }
}
