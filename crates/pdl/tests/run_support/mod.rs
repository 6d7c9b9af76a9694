//! Shared by the run_* tests: a deterministic test double of the `Arm` trait and helpers.
//!
//! `TestArm` is NOT the simulated arm (that is `soave_pdl::sim`): it plans nothing. Every move
//! lasts exactly `move_time` seconds and starts when the previous one ends (or when it is
//! queued, if later); it records every command, so that tests can assert exact times and
//! exact commands. Its "kinematics" are a toy: the pose of joints q is the translation
//! (q1, q2, q3) [m] with no rotation, and the joints of a pose are (x, y, z, 0, 0, 0).
#![allow(dead_code)]

use soave_pdl::arm::{
    Arm, ArmFault, ArmRecord, Destination, MoveCommand, MoveSpan, Queued, Target,
};
use soave_pdl::{RunOptions, RunResult};
use soave_robot::Transform;

pub struct TestArm {
    pub move_time: f64,
    pub commands: Vec<(f64, MoveCommand)>,
    pub spans: Vec<MoveSpan>,
    pub targets: Vec<Vec<f64>>,
    pub home: Vec<f64>,
}

impl TestArm {
    pub fn new() -> Self {
        Self {
            move_time: 1.0,
            commands: Vec::new(),
            spans: Vec::new(),
            targets: Vec::new(),
            home: vec![0.0; 6],
        }
    }
    fn last_end(&self) -> f64 {
        self.spans.last().map_or(0.0, |s| s.end)
    }
}

fn toy_joints(pose: &Transform) -> Vec<f64> {
    let p = pose.translation.vector;
    vec![p.x, p.y, p.z, 0.0, 0.0, 0.0]
}

impl Arm for TestArm {
    fn name(&self) -> &str {
        "test-double"
    }
    fn axes(&self) -> usize {
        6
    }
    fn prismatic(&self) -> Vec<bool> {
        vec![false; 6]
    }
    fn queue(&mut self, now: f64, c: &MoveCommand) -> Result<Queued, ArmFault> {
        let target = match &c.dest {
            Destination::To(Target::Joints(q)) => q.clone(),
            Destination::To(Target::Pose { pose, .. }) => toy_joints(pose),
            Destination::Circular { to, .. } | Destination::Near { target: to, .. } => match to {
                Target::Joints(q) => q.clone(),
                Target::Pose { pose, .. } => toy_joints(pose),
            },
            _ => self
                .targets
                .last()
                .cloned()
                .unwrap_or_else(|| self.home.clone()),
        };
        if target.iter().any(|x| x.abs() > 100.0) {
            return Err(ArmFault::new(
                "R4",
                "the target is out of the test arm's reach",
            ));
        }
        let start = now.max(self.last_end());
        let end = start + self.move_time;
        self.commands.push((now, c.clone()));
        self.spans.push(MoveSpan { start, end });
        self.targets.push(target);
        Ok(Queued {
            index: self.spans.len() - 1,
            resume_at: if c.advance { now } else { end },
            start,
            end,
        })
    }
    fn joints_at(&mut self, t: f64) -> Result<Vec<f64>, ArmFault> {
        let mut q = self.home.clone();
        for (s, tg) in self.spans.iter().zip(&self.targets) {
            if s.end <= t {
                q = tg.clone();
            }
        }
        Ok(q)
    }
    fn pose_of(
        &self,
        q: &[f64],
        _base: &Transform,
        _tool: &Transform,
        _uframe: &Transform,
    ) -> Result<(Transform, String), ArmFault> {
        Ok((
            Transform::from_parts(
                nalgebra::Translation3::new(q[0], q[1], q[2]),
                nalgebra::Rotation3::identity(),
            ),
            String::new(),
        ))
    }
    fn joints_of(
        &self,
        pose: &Transform,
        _config: &str,
        _near: &[f64],
        _base: &Transform,
        _tool: &Transform,
        _uframe: &Transform,
    ) -> Result<Vec<f64>, ArmFault> {
        Ok(toy_joints(pose))
    }
    fn idle_at(&mut self, now: f64) -> Result<f64, ArmFault> {
        Ok(now.max(self.last_end()))
    }
    fn finish(&mut self) -> Result<ArmRecord, ArmFault> {
        Ok(ArmRecord {
            motion: None,
            moves: self.spans.clone(),
        })
    }
}

/// Checks `src` as `name.pdl` (no error allowed) and runs it on a fresh `TestArm`.
pub fn run_on(name: &str, src: &str, opts: &RunOptions) -> (RunResult, TestArm) {
    let checked = soave_pdl::check(&format!("{name}.pdl"), src, &soave_pdl::Options::default());
    let errors: Vec<String> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.headline(name))
        .collect();
    assert!(errors.is_empty(), "check errors: {errors:#?}");
    let program = checked.program.expect("a program");
    let mut arm = TestArm::new();
    let r = soave_pdl::run(&program, &mut arm, opts);
    (r, arm)
}

/// As `run_on` with a program named `t` and default options.
pub fn run(src: &str) -> (RunResult, TestArm) {
    run_on("t", src, &RunOptions::default())
}

/// Wraps statements into a program `t` with the given declarations.
pub fn prog(decls: &str, body: &str) -> String {
    format!("PROGRAM t\n{decls}\nBEGIN\n{body}\nEND t\n")
}

/// The runtime error's first line for file `t.pdl`.
pub fn err_line(r: &RunResult) -> String {
    r.error_line("t.pdl").unwrap_or_else(|| "no error".into())
}
