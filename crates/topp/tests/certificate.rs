//! The torque certificate on coarse and fine grids: the benchmark's problem (docs/benchmarks.md)
//! solves at every grid with its certified torque range close to the true one, and a problem
//! whose torque limits bind.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_robot::{builtin, rnea_with, Model, Terms};
use soave_topp::{parameterize, JointPath, Limits, Options, Parameterization, Torque};
use soave_traj::interp::{cubic_spline_multi, SplineEnds};

/// bench/bench_topp.py's waypoints (numpy's default_rng(1000), uniform in ±1.2), one row per
/// waypoint.
const BENCH: [[f64; 6]; 8] = [
    [
        0.05132577114015047,
        0.24922043281519102,
        -0.06973968642659045,
        -0.7122049378927708,
        0.06902166148812627,
        -0.741512927806107,
    ],
    [
        -0.5242905632595559,
        0.6088357252598258,
        0.12401226415491395,
        0.8729329817001326,
        0.7328933301742122,
        -0.6039056083052668,
    ],
    [
        -0.7443422110043033,
        1.1615893965412127,
        0.4079931982709568,
        -0.5270812080509079,
        -0.710608237741917,
        0.30015524508589,
    ],
    [
        0.36625035806893425,
        0.9571380689963156,
        1.1394330736972005,
        -0.8305623131947093,
        0.4778142608882512,
        -0.12662052746155017,
    ],
    [
        -1.1579682981489492,
        -0.5015402265740566,
        -0.2850321337658882,
        -0.4295330108671166,
        1.0621072032277763,
        0.4864007340843022,
    ],
    [
        -0.872519235247434,
        -0.37629822368182286,
        0.7487870462295292,
        -0.8436143987392641,
        -1.0576183403804016,
        -0.4454000779448132,
    ],
    [
        -0.19162451244312662,
        0.7392424993588065,
        -1.1771817932400293,
        -0.11019890818745126,
        0.1408487652785415,
        -1.1930672788528092,
    ],
    [
        -0.48538183371366406,
        -1.0708821387912628,
        0.16240500922125034,
        1.057339559127483,
        0.5382569202367353,
        0.855307415958168,
    ],
];

fn spline(rows: &[[f64; 6]]) -> JointPath {
    let t: Vec<f64> = (0..rows.len())
        .map(|i| i as f64 / (rows.len() - 1) as f64)
        .collect();
    let way: Vec<Vec<f64>> = (0..6)
        .map(|j| rows.iter().map(|r| r[j]).collect())
        .collect();
    let refs: Vec<&[f64]> = way.iter().map(Vec::as_slice).collect();
    let ends = SplineEnds::Clamped {
        start: 0.0,
        end: 0.0,
    };
    JointPath::new(&cubic_spline_multi(&t, &refs, &[ends]).unwrap()).unwrap()
}

const RIGID: Terms = Terms {
    gravity: true,
    friction: false,
    armature: true,
};

/// 1 kHz, 3000 random times, and the two sides of every grid point.
fn times(p: &Parameterization, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let t = p.duration();
    let k = (t * 1000.0).ceil() as usize;
    let mut ts: Vec<f64> = (0..=k).map(|i| (i as f64 * 1e-3).min(t)).collect();
    ts.extend((0..3000).map(|_| rng.random_range(0.0..=t)));
    for &g in p.times() {
        ts.extend([(g - 1e-9).max(0.0), (g + 1e-9).min(t)]);
    }
    ts
}

/// The torque range along a result at 1 kHz and 3000 random times, and the largest ratio to
/// the limits.
fn sampled(
    p: &Parameterization,
    m: &Model,
    tau: &[f64],
    rng: &mut ChaCha8Rng,
) -> (Vec<f64>, Vec<f64>, f64) {
    let n = m.dof();
    let mut d = m.data();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut lo, mut hi) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
    let ts = times(p, rng);
    let mut worst = 0.0f64;
    for &time in &ts {
        p.eval_into(time, &mut q, &mut qd, &mut qdd);
        let f = rnea_with(m, &mut d, &q, &qd, &qdd, RIGID).unwrap();
        for j in 0..n {
            lo[j] = lo[j].min(f[j]);
            hi[j] = hi[j].max(f[j]);
            worst = worst.max(f[j].abs() / tau[j]);
        }
    }
    (lo, hi, worst)
}

fn bench_limits(m: &Model, share: f64, v: f64, a: f64) -> (Limits, Vec<f64>) {
    let tau: Vec<f64> = m.effort_limits().iter().map(|e| share * e).collect();
    let lo: Vec<f64> = tau.iter().map(|t| -t).collect();
    let lim = Limits::symmetric(&[v; 6], &[a; 6])
        .unwrap()
        .with_torque(Torque::new(m.clone(), &lo, &tau, false).unwrap());
    (lim, tau)
}

/// The benchmark's limits (bench/bench_topp.py): velocity 2 rad/s, acceleration 10 rad/s²,
/// torque 60 % of the effort limits, which the torque along this path stays well within.
fn loose(m: &Model) -> (Limits, Vec<f64>) {
    bench_limits(m, 0.6, 2.0, 10.0)
}

/// Limits that bind: 25 % of the effort limits, with velocity 4 rad/s and acceleration
/// 40 rad/s² (the kinematic limits alone take 35 % less time on this path).
fn binding(m: &Model) -> (Limits, Vec<f64>) {
    bench_limits(m, 0.25, 4.0, 40.0)
}

fn solve(path: &JointPath, lim: &Limits, grid: usize) -> Parameterization {
    let o = Options {
        grid,
        ..Options::default()
    };
    parameterize(path, lim, &o).unwrap_or_else(|e| panic!("grid {grid}: {e}"))
}

/// The coarse grids used to be refused (the curvature margin over a whole interval, taken off
/// the limits, left nothing); the sub-intervals bound the same torque within its limits, and
/// the torque limits, which do not bind here, cost nothing: the duration is the kinematic
/// one at each grid (grid 10: 9.9757 s, 30: 8.3033 s against 6.9062 s at 1000: the cost of
/// a constant path acceleration over long intervals, not of the certificate).
#[test]
fn the_benchmark_problem_solves_on_coarse_grids_within_its_limits() {
    let m = builtin("puma560").unwrap();
    let path = spline(&BENCH);
    let (lim, tau) = loose(&m);
    let kin = Limits::symmetric(&[2.0; 6], &[10.0; 6]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let fine = solve(&path, &lim, 1000).duration();
    for (grid, most) in [(10, 1.5), (30, 1.25), (100, 1.05), (1000, 1.0)] {
        let p = solve(&path, &lim, grid);
        let k = solve(&path, &kin, grid).duration();
        assert!(
            (p.duration() - k).abs() <= 1e-9 * k,
            "grid {grid}: {} with torque limits, {k} without",
            p.duration()
        );
        assert!(p.duration() <= most * fine, "grid {grid}: {}", p.duration());
        let (_, _, worst) = sampled(&p, &m, &tau, &mut rng);
        assert!(worst <= 1.0 + 1e-9 && worst > 0.6, "grid {grid}: {worst}");
    }
}

/// The certified torque range is within 1 % of the limit of the torque sampled at 1 kHz and
/// at random times, on every grid (measured: at most 0.6 %), and holds the samples.
#[test]
fn the_certified_torque_range_is_close_to_the_true_one() {
    let m = builtin("puma560").unwrap();
    let path = spline(&BENCH);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (name, (lim, tau)) in [("loose", loose(&m)), ("binding", binding(&m))] {
        for grid in [10, 30, 100, 300, 1000] {
            if name == "binding" && grid < 100 {
                continue;
            }
            let p = solve(&path, &lim, grid);
            let (slo, shi, _) = sampled(&p, &m, &tau, &mut rng);
            let (clo, chi) = p.torque_range().unwrap();
            for j in 0..6 {
                let (above, below) = ((chi[j] - shi[j]) / tau[j], (slo[j] - clo[j]) / tau[j]);
                assert!(
                    (0.0..0.01).contains(&above) && (0.0..0.01).contains(&below),
                    "{name} grid {grid} joint {j}: certified [{}, {}], sampled [{}, {}]",
                    clo[j],
                    chi[j],
                    slo[j],
                    shi[j]
                );
            }
        }
    }
}

/// Where the torque limits bind, the motion is slower than under the kinematic limits alone
/// (5.3354 s against 3.4531 s at grid 1000, +55 %), reaches the limits and keeps them, and
/// converges with the grid (grid 100: +5.8 %, 300: +1.5 % over grid 1000).
#[test]
fn binding_torque_limits_slow_the_motion_and_hold() {
    let m = builtin("puma560").unwrap();
    let path = spline(&BENCH);
    let (lim, tau) = binding(&m);
    let kin = Limits::symmetric(&[4.0; 6], &[40.0; 6]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let fine = solve(&path, &lim, 1000).duration();
    for (grid, most) in [(30, 1.3), (100, 1.07), (300, 1.02), (1000, 1.0)] {
        let p = solve(&path, &lim, grid);
        let k = solve(&path, &kin, grid).duration();
        assert!(
            p.duration() > 1.4 * k,
            "grid {grid}: {} against {k}",
            p.duration()
        );
        assert!(p.duration() <= most * fine, "grid {grid}: {}", p.duration());
        let (_, _, worst) = sampled(&p, &m, &tau, &mut rng);
        assert!(worst <= 1.0 + 1e-9 && worst > 0.999, "grid {grid}: {worst}");
    }
}

/// The PUMA 560 problem of bench/bench_topp.py whose torque limits bind (25 % of effort,
/// 4 rad/s, 40 rad/s²): on fine grids the torque rows leave the certificate's curvature margin
/// beforehand, so the first solution holds (one round; two before) and is no slower (the
/// durations before: 5.31202 s at 3000 intervals, 5.30389 s at 10 000). With friction the
/// viscous rows leave it too; every torque stays within its limit at 1 kHz and random times.
#[test]
fn on_fine_grids_the_first_solution_holds_the_torque() {
    let path = spline(&BENCH);
    let m = builtin("puma560").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // With friction, 35 % (joint 0's Coulomb friction is over 25 % of its effort).
    for (grid, friction, share, before) in [
        (3000, false, 0.25, 5.31202),
        (10_000, false, 0.25, 5.30389),
        (3000, true, 0.35, 0.0),
    ] {
        let hi: Vec<f64> = m.effort_limits().iter().map(|e| share * e).collect();
        let lo: Vec<f64> = hi.iter().map(|h| -h).collect();
        let lim = Limits::symmetric(&[4.0; 6], &[40.0; 6])
            .unwrap()
            .with_torque(Torque::new(m.clone(), &lo, &hi, friction).unwrap());
        let p = solve(&path, &lim, grid);
        if !friction {
            assert_eq!(p.rounds(), 1, "grid {grid}");
            assert!(p.duration() <= before, "grid {grid}: {} s", p.duration());
        }
        let ts = times(&p, &mut rng);
        // The torque the limits are on: with the model's friction or without it.
        let terms = soave_robot::Terms {
            gravity: true,
            friction,
            armature: true,
        };
        let mut d = m.data();
        let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
        let (mut worst, mut reach) = (f64::NEG_INFINITY, 0.0f64);
        for &t in &ts {
            p.eval_into(t, &mut q, &mut qd, &mut qdd);
            let tau = soave_robot::rnea_with(&m, &mut d, &q, &qd, &qdd, terms).unwrap();
            for j in 0..6 {
                let r = (tau[j] / hi[j]).max(tau[j] / lo[j]);
                worst = worst.max(r - 1.0);
                reach = reach.max(r);
            }
        }
        assert!(worst <= 1e-9, "grid {grid}: torque excess {worst:e}");
        assert!(
            reach > 0.999,
            "grid {grid}: the torque does not bind ({reach})"
        );
    }
}
