//! Solve time of `parameterize` against the grid size, with and without torque limits
//! (a 6-joint spline on the PUMA 560): `cargo run --release -p soave-topp --example topp_sizes`.

use soave_robot::builtin;
use soave_topp::{parameterize, JointPath, Limits, Options, Torque};
use soave_traj::interp::{cubic_spline_multi, SplineEnds};
use std::time::Instant;

/// As the Python extension and the `soave` command allocate.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    // A fixed pseudo-random path (a linear congruential generator: no dependency).
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let points = 10;
    let way: Vec<Vec<f64>> = (0..6)
        .map(|_| (0..points).map(|_| 2.4 * next() - 1.2).collect())
        .collect();
    let t: Vec<f64> = (0..points)
        .map(|i| i as f64 / (points - 1) as f64)
        .collect();
    let refs: Vec<&[f64]> = way.iter().map(Vec::as_slice).collect();
    let ends = SplineEnds::Clamped {
        start: 0.0,
        end: 0.0,
    };
    let path = JointPath::new(&cubic_spline_multi(&t, &refs, &[ends]).unwrap()).unwrap();
    let m = builtin("puma560").unwrap();
    let tau: Vec<f64> = m.effort_limits().iter().map(|e| 0.6 * e).collect();
    let kin = Limits::symmetric(&[2.0; 6], &[10.0; 6]).unwrap();
    let dyn_ = kin
        .clone()
        .with_torque(Torque::symmetric(m, &tau, false).unwrap());
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5);
    println!("wall time, the least of {reps} runs");
    println!("| grid | kinematic [ms] | torque [ms] | torque per interval [µs] | rounds |");
    let grids: Vec<usize> = std::env::var("GRIDS")
        .ok()
        .map(|v| v.split(',').filter_map(|g| g.parse().ok()).collect())
        .unwrap_or_else(|| vec![100, 300, 1000, 3000, 10000]);
    for grid in grids {
        let o = Options {
            grid,
            ..Options::default()
        };
        let mut best = [f64::INFINITY; 2];
        let mut rounds = 0;
        for _ in 0..reps {
            for (k, lim) in [&kin, &dyn_].into_iter().enumerate() {
                if k == 0 && std::env::var("ONLY_TORQUE").is_ok() {
                    continue;
                }
                let t0 = Instant::now();
                let p = parameterize(&path, lim, &o).unwrap();
                best[k] = best[k].min(t0.elapsed().as_secs_f64() * 1e3);
                if k == 1 {
                    rounds = p.rounds();
                }
            }
        }
        println!(
            "| {grid} | {:.3} | {:.3} | {:.2} | {rounds} |",
            best[0],
            best[1],
            best[1] * 1e3 / grid as f64
        );
    }
}
