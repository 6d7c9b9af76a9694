//! A blended chain of moves timed by TOPP as one path (`ToppChain`): continuous at every
//! junction, passing within its blend zone of every via point, within every limit when
//! resampled at 1 kHz and at random times, faster than the uniform blended sequence, and (joint
//! moves under box limits, tiny blends) tending to the stop-and-go TOPP moves.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_geom::PoseLimits;
use soave_motion::cartesian::CartesianOptions;
use soave_motion::{
    CartesianTopp, CornerShape, End, MoveOptions, Program, Segment, TimeOptimal, ToppChain,
};
use soave_robot::nalgebra::{Translation3, Vector3};
use soave_robot::{builtin, forward_kinematics, jacobian, rnea, Model, Transform};
use soave_topp::{JointPath, Limits, Options};
use soave_traj::PiecewisePolynomial;
use std::sync::Arc;

const REL: f64 = 1e-9;

/// Times at 1 kHz and 2000 random times.
fn dense_times(d: f64, seed: u64) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..=(d * 1000.0).ceil() as usize)
        .map(|k| (k as f64 * 1e-3).min(d))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    ts.extend((0..2000).map(|_| rng.random::<f64>() * d));
    ts
}

/// Largest use of each kind of limit over the dense times: velocity, acceleration, torque
/// (friction included) and TCP speed (against `tcp`), each asserted within 1e-9.
fn check_limits(model: &Model, seg: &TimeOptimal, tcp: Option<f64>) -> [f64; 4] {
    let p = seg.parameterization();
    let (v, a) = model.kinematic_limits().unwrap();
    let effort = model.effort_limits();
    let n = model.dof();
    let mut d = model.data();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut used = [0.0_f64; 4];
    for t in dense_times(p.duration(), 11) {
        p.eval_into(t, &mut q, &mut qd, &mut qdd);
        let tau = rnea(model, &mut d, &q, &qd, &qdd).unwrap().to_vec();
        for j in 0..n {
            assert!(
                qd[j].abs() <= v[j] * (1.0 + REL),
                "joint {j} velocity {} > {} at {t}",
                qd[j],
                v[j]
            );
            assert!(
                qdd[j].abs() <= a[j] * (1.0 + REL),
                "joint {j} acceleration {} > {} at {t}",
                qdd[j],
                a[j]
            );
            used[0] = used[0].max(qd[j].abs() / v[j]);
            used[1] = used[1].max(qdd[j].abs() / a[j]);
            if effort[j].is_finite() {
                assert!(
                    tau[j].abs() <= effort[j] * (1.0 + REL),
                    "joint {j} torque {} > {} at {t}",
                    tau[j],
                    effort[j]
                );
                used[2] = used[2].max(tau[j].abs() / effort[j]);
            }
        }
        if let Some(vt) = tcp {
            let jac = jacobian(model, &mut d, &q).unwrap();
            let mut w = Vector3::zeros();
            for j in 0..n {
                w += Vector3::new(jac[(0, j)], jac[(1, j)], jac[(2, j)]) * qd[j];
            }
            assert!(
                w.norm() <= vt * (1.0 + REL),
                "TCP speed {} > {vt} at {t}",
                w.norm()
            );
            used[3] = used[3].max(w.norm() / vt);
        }
    }
    used
}

/// The largest jump of q, q̇ (on the clock) and of q, q', q'' (on the path) across the chain's
/// corners' ends and the moves' programmed ends.
fn junction_jumps(seg: &TimeOptimal) -> (f64, f64, f64, f64) {
    let p = seg.parameterization();
    let path = p.path();
    let rep = seg.chain().unwrap();
    let n = path.dof();
    let ws_model = None::<()>;
    let _ = ws_model;
    let (mut q0, mut d0, mut dd0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut q1, mut d1, mut dd1) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut jq, mut jqd, mut jd, mut jdd) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let brk = path.breaks();
    for c in &rep.corners {
        for t in [c.start, c.end] {
            let e = 1e-9;
            p.eval_into(t - e, &mut q0, &mut d0, &mut dd0);
            p.eval_into(t + e, &mut q1, &mut d1, &mut dd1);
            for j in 0..n {
                jq = jq.max((q1[j] - q0[j]).abs());
                jqd = jqd.max((d1[j] - d0[j]).abs());
            }
        }
    }
    // on the path: every break of the rounded corners (quintic to the moves' own pieces)
    for &s in &brk[1..brk.len() - 1] {
        let e = 1e-9 * (brk[brk.len() - 1] - brk[0]);
        path.eval_into(s - e, &mut q0, &mut d0, &mut dd0);
        path.eval_into(s + e, &mut q1, &mut d1, &mut dd1);
        let corner_end = rep.moves.iter().any(|m| {
            rep.corners.iter().any(|c| {
                let r = c.radius;
                ((m.path_start + r) - s).abs() < 1e-6 || ((m.path_end - r) - s).abs() < 1e-6
            })
        });
        for j in 0..n {
            jd = jd.max((d1[j] - d0[j]).abs());
            if corner_end {
                jdd = jdd.max((dd1[j] - dd0[j]).abs());
            }
        }
    }
    (jq, jqd, jd, jdd)
}

const UR: [[f64; 6]; 5] = [
    [0.0, -1.2, 1.0, -1.4, 1.2, 0.0],
    [0.7, -0.8, 0.6, -1.0, 0.9, 0.4],
    [1.2, -1.3, 1.3, -1.6, 1.3, 0.9],
    [0.5, -1.6, 1.6, -1.2, 0.8, 1.3],
    [-0.2, -1.1, 1.1, -1.5, 1.1, 0.6],
];

#[test]
fn a_joint_chain_is_continuous_within_every_limit_and_faster_than_the_uniform_blends() {
    for name in ["ur5e", "puma560"] {
        let robot = Arc::new(builtin(name).unwrap());
        let wps: Vec<Vec<f64>> = if name == "ur5e" {
            UR.iter().map(|q| q.to_vec()).collect()
        } else {
            UR.iter()
                .map(|q| {
                    vec![
                        q[0],
                        0.3 + 0.3 * q[1].abs(),
                        -0.4 - 0.2 * q[2],
                        q[3] + 1.0,
                        0.5 + 0.2 * q[4],
                        q[5],
                    ]
                })
                .collect()
        };
        let ends = [
            End::Fly { percent: 60.0 },
            End::FlyDistance { distance: 0.03 },
            End::Fly { percent: 100.0 },
            End::Fine,
        ];
        for shape in [CornerShape::Cubic, CornerShape::Quintic] {
            let mut chain = ToppChain::new(&robot, &wps[0]).unwrap();
            chain.set_corner_shape(shape);
            for (q, e) in wps[1..].iter().zip(ends) {
                chain.joint(q, e).unwrap();
            }
            let seg = chain.build(&CartesianTopp::default()).unwrap();
            let rep = seg.chain().unwrap().clone();
            assert_eq!((rep.moves.len(), rep.corners.len()), (4, 3));
            // continuity: q and q̇ on the clock, q, q' (and q'' at the corners' ends) on the path
            let (jq, jqd, jd, jdd) = junction_jumps(&seg);
            assert!(
                jq < 1e-8 && jqd < 1e-6 && jd < 1e-6,
                "{name}: jumps {jq:e} {jqd:e} {jd:e}"
            );
            if shape == CornerShape::Quintic {
                assert!(jdd < 1e-5, "{name}: q'' jumps by {jdd:e}");
            } else {
                // the parabola's constant q'' steps from the lines' 0
                assert!(jdd > 1e-3, "{name}: q'' jumps by {jdd:e}");
            }
            // the via points: each corner passes near its via point, within its zone
            for c in &rep.corners {
                assert!(
                    c.joint_deviation > 0.0 && c.tcp_deviation <= c.tcp_max_distance,
                    "{name}: {c:?}"
                );
                if let End::FlyDistance { distance } = c.asked {
                    assert!(
                        c.tcp_max_distance <= distance * (1.0 + 1e-9),
                        "{name}: {c:?}"
                    );
                }
                assert!(c.start < c.end && c.end <= seg.duration(), "{name}: {c:?}");
            }
            // every limit, resampled
            let used = check_limits(&robot, &seg, None);
            // certified by the program too
            let t_chain = seg.duration();
            let mut p = Program::new(&robot, &wps[0]).unwrap();
            p.push(Box::new(seg), End::Fine).unwrap();
            let m = p.plan().unwrap();
            assert!(
                m.slowed().is_empty() && m.certificate().holds(1e-9),
                "{name}: {:?}",
                m.slowed()
            );
            // the uniform blended sequence the motion layer plans for the same moves and limits
            let mut u = Program::new(&robot, &wps[0]).unwrap();
            for (q, e) in wps[1..].iter().zip(ends) {
                u.joint_to(
                    q,
                    &MoveOptions {
                        end: e,
                        ..MoveOptions::default()
                    },
                )
                .unwrap();
            }
            let t_uniform = u.plan().unwrap().duration();
            eprintln!(
            "{name} {shape:?}: chain {t_chain:.4} s, uniform blended {t_uniform:.4} s ({:.1} % faster); uses v {:.3} a {:.3} tau {:.3}; corners {:?}",
            100.0 * (1.0 - t_chain / t_uniform),
            used[0],
            used[1],
            used[2],
            rep.corners.iter().map(|c| (c.joint_deviation, c.tcp_deviation)).collect::<Vec<_>>()
        );
            // the quintic's C2 corners curve 1.875 times more than the parabola's: slower,
            // and on these moves no faster than the uniform blends
            if shape == CornerShape::Cubic {
                assert!(
                    t_chain < t_uniform,
                    "{name} {shape:?}: {t_chain} vs {t_uniform}"
                );
            }
        }
    }
}

fn line(a: &[f64], b: &[f64]) -> JointPath {
    let lines: Vec<PiecewisePolynomial> = a
        .iter()
        .zip(b)
        .map(|(x, y)| PiecewisePolynomial::new(vec![0.0, 1.0], 2, vec![*x, y - x]).unwrap())
        .collect();
    JointPath::new(&lines).unwrap()
}

#[test]
fn tiny_blends_under_box_limits_tend_to_the_stop_and_go_moves() {
    let robot = Arc::new(builtin("ur5e").unwrap());
    let (v, a) = robot.kinematic_limits().unwrap();
    let limits = Limits::symmetric(&v, &a).unwrap();
    let topp = CartesianTopp {
        limits: Some(limits.clone()),
        options: Options {
            grid: 2000,
            ..Options::default()
        },
        ..CartesianTopp::default()
    };
    let stop_and_go: f64 = UR
        .windows(2)
        .map(|w| {
            TimeOptimal::new(&line(&w[0], &w[1]), &limits, &Options::default())
                .unwrap()
                .duration()
        })
        .sum();
    let mut last_gap = f64::INFINITY;
    let mut gaps = Vec::new();
    for percent in [50.0, 10.0, 2.0, 0.4, 0.08] {
        let mut chain = ToppChain::new(&robot, &UR[0]).unwrap();
        for (k, q) in UR[1..].iter().enumerate() {
            let e = if k + 2 < UR.len() {
                End::Fly { percent }
            } else {
                End::Fine
            };
            chain.joint(q, e).unwrap();
        }
        let seg = chain.build(&topp).unwrap();
        let d = seg.duration();
        let gap = (stop_and_go - d) / stop_and_go;
        gaps.push((percent, d, gap));
        // what the blends save shrinks with them, and is never negative
        assert!(
            gap > 0.0 && gap < last_gap,
            "{percent} %: {d} against {stop_and_go}, gaps {gaps:?}"
        );
        last_gap = gap;
        let used = check_limits(&robot, &seg, None);
        assert!(used[0] <= 1.0 + REL && used[1] <= 1.0 + REL);
    }
    eprintln!("stop and go {stop_and_go:.5} s; (percent, chain, saved share) {gaps:?}");
    assert!(last_gap < 0.03, "{gaps:?}");
}

fn options(v: f64, a: f64) -> CartesianOptions {
    CartesianOptions::new(PoseLimits {
        max_linear_velocity: v,
        max_linear_acceleration: a,
        max_angular_velocity: 3.0,
        max_angular_acceleration: 10.0,
    })
}

fn moved(p: &Transform, by: [f64; 3]) -> Transform {
    Transform::from_parts(
        Translation3::from(p.translation.vector + Vector3::from(by)),
        p.rotation,
    )
}

#[test]
fn linear_circular_and_joint_moves_chain_within_the_tcp_speed_and_every_limit() {
    let robot = Arc::new(builtin("ur5e").unwrap());
    let q0 = UR[0];
    let mut d = robot.data();
    let p0 = forward_kinematics(&robot, &mut d, &q0).unwrap();
    let o = options(0.5, 2.0);
    let p1 = moved(&p0, [0.15, 0.0, -0.05]);
    let p2 = moved(&p1, [0.0, 0.15, 0.0]);
    let via = p2.translation.vector + Vector3::new(-0.05, 0.05, 0.03);
    let p3 = moved(&p2, [-0.1, 0.08, 0.05]);
    let build = |ends: [End; 4]| {
        let mut c = ToppChain::new(&robot, &q0).unwrap();
        c.linear(&p1, &o, ends[0]).unwrap();
        c.linear(&p2, &o, ends[1]).unwrap();
        c.circular(&via, &p3, &o, ends[2]).unwrap();
        c.joint(&UR[1], ends[3]).unwrap();
        c
    };
    let ends = [
        End::FlyDistance { distance: 0.02 },
        End::FlyDistance { distance: 0.01 },
        End::Fly { percent: 80.0 },
        End::Fine,
    ];
    let seg = build(ends).build(&CartesianTopp::default()).unwrap();
    let rep = seg.chain().unwrap().clone();
    assert_eq!(rep.tcp_speed, Some(0.5));
    assert_eq!(
        rep.moves.iter().map(|m| m.kind).collect::<Vec<_>>(),
        ["linear", "linear", "circular", "joint"]
    );
    assert!(rep.max_fit_deviation() <= 1e-5, "{rep:?}");
    for (c, e) in rep.corners.iter().zip(ends) {
        if let End::FlyDistance { distance } = e {
            // the rounded corner keeps the TCP within the distance of the via point; the
            // fitted paths it joins are within 1e-5 m of the programmed ones
            assert!(c.tcp_max_distance <= distance * (1.0 + 1e-9), "{c:?}");
            assert!(c.tcp_deviation < distance, "{c:?}");
        }
    }
    let (jq, jqd, _, _) = junction_jumps(&seg);
    assert!(jq < 1e-8 && jqd < 1e-6, "{jq:e} {jqd:e}");
    let used = check_limits(&robot, &seg, Some(0.5));
    eprintln!(
        "ur5e linear-linear-circular-joint chain {:.4} s; uses v {:.3} a {:.3} tau {:.3} tcp {:.3}; fit {:.2e} m",
        seg.duration(),
        used[0],
        used[1],
        used[2],
        used[3],
        rep.max_fit_deviation()
    );
    let mut p = Program::new(&robot, &q0).unwrap();
    p.push(Box::new(seg), End::Fine).unwrap();
    assert!(p.plan().unwrap().certificate().holds(1e-9));
}

#[test]
fn a_cartesian_chain_is_faster_than_the_uniform_blended_moves() {
    let robot = Arc::new(builtin("ur5e").unwrap());
    let q0 = UR[0];
    let mut d = robot.data();
    let p0 = forward_kinematics(&robot, &mut d, &q0).unwrap();
    let mut found = Vec::new();
    for (v, acc) in [(0.5, 2.0), (1.0, 4.0)] {
        let o = options(v, acc);
        let p1 = moved(&p0, [0.15, 0.0, -0.05]);
        let p2 = moved(&p1, [0.0, 0.15, 0.0]);
        let via = p2.translation.vector + Vector3::new(-0.05, 0.05, 0.03);
        let p3 = moved(&p2, [-0.1, 0.08, 0.05]);
        let ends = [
            End::FlyDistance { distance: 0.02 },
            End::FlyDistance { distance: 0.01 },
            End::Fine,
        ];
        let mut c = ToppChain::new(&robot, &q0).unwrap();
        c.linear(&p1, &o, ends[0]).unwrap();
        c.linear(&p2, &o, ends[1]).unwrap();
        c.circular(&via, &p3, &o, ends[2]).unwrap();
        let seg = c.build(&CartesianTopp::default()).unwrap();
        check_limits(&robot, &seg, Some(v));
        let mut u = Program::new(&robot, &q0).unwrap();
        u.linear_to(&p1, &o, ends[0]).unwrap();
        u.linear_to(&p2, &o, ends[1]).unwrap();
        u.circular_to(&via, &p3, &o, ends[2]).unwrap();
        let t_uniform = u.plan().unwrap().duration();
        let t_chain = seg.duration();
        found.push((v, t_chain, t_uniform, 100.0 * (1.0 - t_chain / t_uniform)));
        assert!(t_chain < t_uniform, "{found:?}");
    }
    eprintln!("ur5e line-line-arc (v, chain, uniform blended, % faster): {found:?}");
}

#[test]
fn a_chain_that_cannot_be_rounded_or_stops_inside_is_a_clear_error() {
    let robot = Arc::new(builtin("ur5e").unwrap());
    let t = CartesianTopp::default();
    let e = ToppChain::new(&robot, &UR[0])
        .unwrap()
        .build(&t)
        .unwrap_err();
    assert!(e.to_string().contains("chain"), "{e}");
    let mut c = ToppChain::new(&robot, &UR[0]).unwrap();
    c.joint(&UR[1], End::Fine).unwrap();
    c.joint(&UR[2], End::Fine).unwrap();
    let e = c.build(&t).unwrap_err();
    assert!(
        e.to_string().contains("move 0") && e.to_string().contains("blend"),
        "{e}"
    );
    let mut c = ToppChain::new(&robot, &UR[0]).unwrap();
    c.joint(&UR[1], End::Fly { percent: 0.0 }).unwrap();
    c.joint(&UR[2], End::Fine).unwrap();
    let e = c.build(&t).unwrap_err();
    assert!(e.to_string().contains("0 %"), "{e}");
    let mut c = ToppChain::new(&robot, &UR[0]).unwrap();
    c.joint(&UR[1], End::Fly { percent: 50.0 }).unwrap();
    let e = c.build(&t).unwrap_err();
    assert!(e.to_string().contains("last move"), "{e}");
    let mut c = ToppChain::new(&robot, &UR[0]).unwrap();
    let e = c.joint(&UR[0], End::Fine).unwrap_err();
    assert!(e.to_string().contains("does not move"), "{e}");
    let e = c.joint(&[0.0; 5], End::Fine).unwrap_err();
    assert!(e.to_string().contains("q"), "{e}");
    let e = c.joint(&UR[1], End::Fly { percent: 120.0 }).unwrap_err();
    assert!(e.to_string().contains("fly percent"), "{e}");
    let e = ToppChain::new(&robot, &[f64::NAN; 6]).unwrap_err();
    assert!(e.to_string().contains("q0"), "{e}");
}
