//! The time-optimal timing of soave-topp as a motion segment: planned in a program, checked by
//! the program's own certificate (velocity, acceleration and torque, friction included).

use soave_motion::{End, MoveOptions, Program, Segment, TimeOptimal};
use soave_robot::builtin;
use soave_topp::Options;

#[test]
fn a_time_optimal_segment_plans_within_every_limit_and_beats_the_joint_moves() {
    let ur = [
        [0.0, -0.9, 0.8, -1.0, 1.0, 0.0],
        [0.7, -0.6, 0.4, -0.7, 0.6, 0.5],
        [1.1, -1.0, 1.0, -1.2, 1.1, 0.9],
    ];
    let puma = [
        [0.0, 0.3, -0.4, 0.0, 0.5, 0.0],
        [0.6, 0.8, -0.9, 0.4, 0.8, 0.5],
        [1.0, 0.4, -0.2, 0.7, 0.3, 0.9],
    ];
    for (name, [q0, q1, q2]) in [("ur5e", ur), ("puma560", puma)] {
        let robot = builtin(name).unwrap();
        let seg =
            TimeOptimal::through(&robot, &[&q0, &q1, &q2], None, &Options::default()).unwrap();
        assert_eq!(seg.kind(), "time-optimal");
        let t_opt = seg.duration();
        let mut p = Program::new(&robot, &q0).unwrap();
        p.push(Box::new(seg), End::Fine).unwrap();
        p.joint_to(&q0, &MoveOptions::default()).unwrap();
        let m = p.plan().unwrap();
        assert!(m.slowed().is_empty(), "{name}: {:?}", m.slowed());
        let c = m.certificate();
        assert!(c.holds(1e-9), "{name}: {c:?}");
        let mv = m.moves()[0];
        assert!(
            mv.kind == "time-optimal" && (mv.end - mv.start - t_opt).abs() <= 1e-9,
            "{name}"
        );
        // The same waypoints as two joint moves (each at rest at q1) take longer.
        let mut j = Program::new(&robot, &q0).unwrap();
        j.joint_to(&q1, &MoveOptions::default()).unwrap();
        j.joint_to(&q2, &MoveOptions::default()).unwrap();
        let mj = j.plan().unwrap();
        assert!(
            t_opt < mj.duration(),
            "{name}: {t_opt} vs {}",
            mj.duration()
        );
    }
}

#[test]
fn bad_input_names_the_parameter() {
    let robot = builtin("ur5e").unwrap();
    let q0 = [0.0; 6];
    let e = TimeOptimal::through(&robot, &[&q0], None, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("waypoints"), "{e}");
    let e = TimeOptimal::through(&robot, &[&q0, &[1.0; 5]], None, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("waypoints[1]"), "{e}");
    let o = Options {
        end_speed: 0.5,
        ..Options::default()
    };
    let e = TimeOptimal::through(&robot, &[&q0, &[0.5; 6]], None, &o).unwrap_err();
    assert!(e.to_string().contains("end_speed"), "{e}");
}
