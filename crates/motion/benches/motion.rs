//! Criterion benchmark of the sequencer: a 20-move blended program on the default arm, planned
//! with its certificate (blends, exact kinematic peaks, the torque bound by branch and bound on
//! interval inverse dynamics), and one evaluation of the planned motion.

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_motion::{End, JointState, MoveOptions, Program, Workspace};
use std::hint::black_box;

fn targets(robot: &soave_robot::Model, n: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    (0..n)
        .map(|_| {
            robot
                .joints()
                .iter()
                .map(|j| {
                    let (lo, hi) = (j.limits.lower.max(-2.0), j.limits.upper.min(2.0));
                    lo + (hi - lo) * (0.25 + 0.5 * rng.random::<f64>())
                })
                .collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let robot = soave_robot::builtin(soave_robot::DEFAULT_ROBOT).expect("built-in");
    let q0 = [0.0, 0.8, -0.8, 0.0, 0.5, 0.0];
    let goals = targets(&robot, 20);
    let fly = MoveOptions {
        end: End::Fly { percent: 100.0 },
        ..MoveOptions::default()
    };
    let build = || {
        let mut p = Program::new(&robot, &q0).expect("start");
        for g in &goals {
            p.joint_to(g, &fly).expect("move");
        }
        p
    };
    c.bench_function("motion/20_joint_moves_blended_build_and_plan", |b| {
        b.iter(|| build().plan().map(|m| m.duration()))
    });
    let p = build();
    c.bench_function("motion/20_joint_moves_blended_plan", |b| {
        b.iter(|| p.plan().map(|m| m.duration()))
    });
    let m = p.plan().expect("plan");
    let mut ws = Workspace::new(&robot);
    let mut s = JointState::zeros(6);
    let t = 0.37 * m.duration();
    c.bench_function("motion/eval", |b| {
        b.iter(|| m.eval(black_box(t), &mut ws, &mut s).map(|_| s.q[0]))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
