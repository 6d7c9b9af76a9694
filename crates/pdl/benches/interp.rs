//! The interpreter's speed on a 10^6-iteration loop of assignments and arithmetic (issue 10:
//! under 1 s). The program does not move, so the arm is a stand-in that refuses every move.

use criterion::{criterion_group, criterion_main, Criterion};
use soave_pdl::arm::{Arm, ArmFault, ArmRecord, MoveCommand, Queued};
use soave_robot::Transform;
use std::hint::black_box;

/// An arm for programs that do not move (every motion request is refused).
struct Still;

impl Arm for Still {
    fn name(&self) -> &str {
        "still"
    }
    fn axes(&self) -> usize {
        6
    }
    fn prismatic(&self) -> Vec<bool> {
        vec![false; 6]
    }
    fn queue(&mut self, _now: f64, _c: &MoveCommand) -> Result<Queued, ArmFault> {
        Err(ArmFault::new("R4", "this bench's arm does not move"))
    }
    fn joints_at(&mut self, _t: f64) -> Result<Vec<f64>, ArmFault> {
        Ok(vec![0.0; 6])
    }
    fn pose_of(
        &self,
        _q: &[f64],
        _b: &Transform,
        _t: &Transform,
        _u: &Transform,
    ) -> Result<(Transform, String), ArmFault> {
        Err(ArmFault::new("R4", "this bench's arm has no kinematics"))
    }
    fn joints_of(
        &self,
        _p: &Transform,
        _c: &str,
        _n: &[f64],
        _b: &Transform,
        _t: &Transform,
        _u: &Transform,
    ) -> Result<Vec<f64>, ArmFault> {
        Err(ArmFault::new("R4", "this bench's arm has no kinematics"))
    }
    fn idle_at(&mut self, now: f64) -> Result<f64, ArmFault> {
        Ok(now)
    }
    fn finish(&mut self) -> Result<ArmRecord, ArmFault> {
        Ok(ArmRecord {
            motion: None,
            moves: Vec::new(),
        })
    }
}

const LOOP: &str = "PROGRAM loop
VAR i, s, k : INTEGER
VAR x : REAL
BEGIN
  s := 0
  x := 0.0
  FOR i := 1 TO 1000000 DO
    k := (i * 3 + 7) MOD 1000
    s := (s + k) MOD 65536
    x := x + k / 2
  ENDFOR
  WRITE (s, ' ', ROUND(x), NL)
END loop
";

fn bench(c: &mut Criterion) {
    let checked = soave_pdl::check("loop.pdl", LOOP, &soave_pdl::Options::default());
    assert!(!checked.has_errors());
    let program = checked.program.expect("a program");
    let opts = soave_pdl::RunOptions::default();
    let mut g = c.benchmark_group("interp");
    g.sample_size(10);
    g.bench_function("loop_1e6", |b| {
        b.iter(|| {
            let r = soave_pdl::run(black_box(&program), &mut Still, &opts);
            assert!(r.completed());
            r.output
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
