//! Motion statements lowered to arm commands (units, modal variables, WITH, ADVANCE, ALONG),
//! arm faults as runtime errors, and the lecture's program (on the test double arm,
//! tests/run_support).

mod run_support;
use run_support::{err_line, run, run_on};
use soave_pdl::arm::{Destination, MoveKind, Target, TermType};
use soave_pdl::io::Scenario;
use soave_pdl::run::{EventKind, HandActionKind};
use soave_pdl::RunOptions;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn modal_variables_are_sampled_and_with_applies_to_one_move() {
    let src = "PROGRAM t
VAR p : POSITION
BEGIN
  p := POS(500, 100, 800, 0, 90, 0, 'S E')
  $PROG_SPD_OVR := 50
  $TOL_FINE := 2.5
  $TOOL := POS(0, 0, 100, 0, 0, 0, '')
  MOVE LINEAR TO p WITH $PROG_SPD_OVR = 20, $LIN_SPD = 0.5, $TERM_TYPE = COARSE
  MOVE TO p
  $MOVE_TYPE := LINEAR
  MOVEFLY TO {1, 2, 3, 4, 5, 6} ADVANCE
  MOVE TO p
END t
";
    let (r, arm) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    // The timeline says each move's trajectory, as the statement or $MOVE_TYPE chose it.
    let types: Vec<MoveKind> = r
        .timeline
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Move { motion, .. } => Some(motion),
            _ => None,
        })
        .collect();
    assert_eq!(
        types,
        [
            MoveKind::Linear,
            MoveKind::Joint,
            MoveKind::Linear,
            MoveKind::Linear
        ]
    );
    let c: Vec<_> = arm.commands.iter().map(|(_, c)| c).collect();
    assert_eq!(c.len(), 4);
    assert_eq!(c[0].kind, MoveKind::Linear);
    assert_eq!(c[0].settings.speed_override, 20.0);
    assert_eq!(c[0].settings.lin_spd, 0.5);
    assert_eq!(c[0].settings.term_type, TermType::Coarse);
    assert!(close(c[0].settings.tol_fine, 0.0025));
    assert!(close(c[0].settings.tool.translation.vector.z, 0.1));
    assert_eq!(c[0].target_name.as_deref(), Some("p"));
    assert_eq!(c[0].line, 8);
    match &c[0].dest {
        Destination::To(Target::Pose { pose, config }) => {
            let t = pose.translation.vector;
            assert!(close(t.x, 0.5) && close(t.y, 0.1) && close(t.z, 0.8));
            assert_eq!(config, "S E");
            // e2 = 90 degrees about y: the tool's z axis along the world x.
            let z = pose.rotation * nalgebra::Vector3::z();
            assert!(close(z.x, 1.0), "{z:?}");
        }
        d => panic!("{d:?}"),
    }
    // The next move is back to the modal values.
    assert_eq!(c[1].kind, MoveKind::Joint);
    assert_eq!(c[1].settings.speed_override, 50.0);
    assert_eq!(c[1].settings.lin_spd, 1.0);
    assert_eq!(c[1].settings.term_type, TermType::Fine);
    // $MOVE_TYPE := LINEAR makes a move without its keyword linear.
    assert_eq!(c[2].kind, MoveKind::Linear);
    assert!(c[2].fly && c[2].advance);
    assert_eq!(c[2].target_name, None);
    assert!(!c[3].fly && !c[3].advance);
    // The MOVEFLY ... ADVANCE lets the next MOVE be queued at once (t = 2 s), before it ends.
    assert_eq!(arm.commands[2].0, 2.0);
    assert_eq!(arm.commands[3].0, 2.0);
    assert_eq!(r.moves, 4);
    assert_eq!(r.end_time, 4.0);
}

#[test]
fn relative_moves_and_arm_pos_are_converted() {
    let src = "PROGRAM t
VAR p : POSITION
VAR j : JOINTPOS
BEGIN
  MOVE TO {0.3, 0.2, 0.1, 0, 0, 0}
  MOVE LINEAR RELATIVE VEC(0, 0, 50) IN TOOL
  MOVE ABOUT VEC(0, 0, 1) BY 90 IN BASE
  MOVE AWAY 25.0
  MOVE NEAR POS(1, 2, 3, 0, 0, 0, '') BY 10
  p := ARM_POS
  j := ARM_JNTP
  WRITE (p, NL, j, NL)
END t
";
    let (r, arm) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    let d: Vec<_> = arm.commands.iter().map(|(_, c)| c.dest.clone()).collect();
    assert_eq!(
        d[1],
        Destination::Relative {
            by: [0.0, 0.0, 0.05],
            frame: soave_pdl::arm::RelFrame::Tool
        }
    );
    match &d[2] {
        Destination::About { axis, angle, frame } => {
            assert_eq!(*axis, [0.0, 0.0, 1.0]);
            assert!(close(*angle, std::f64::consts::FRAC_PI_2));
            assert_eq!(*frame, soave_pdl::arm::RelFrame::Base);
        }
        x => panic!("{x:?}"),
    }
    assert_eq!(d[3], Destination::Away { distance: 0.025 });
    match &d[4] {
        Destination::Near { distance, .. } => assert!(close(*distance, 0.01)),
        x => panic!("{x:?}"),
    }
    // The test arm's toy kinematics: the pose of q is the translation (q1, q2, q3) [m]; at 5 s
    // the last target is NEAR's POS(1, 2, 3) mm -> joints (0.001, 0.002, 0.003) rad.
    let j3 = 0.003f64.to_degrees();
    assert_eq!(
        r.output,
        format!(
            "POS(1.0, 2.0, 3.0, 0.0, 0.0, 0.0, '')\n{{{}, {}, {}, 0.0, 0.0, 0.0}}\n",
            0.001f64.to_degrees(),
            0.002f64.to_degrees(),
            j3
        )
    );
}

#[test]
fn along_a_path_makes_one_move_per_node() {
    let src = "PROGRAM t
TYPE nd = NODEDEF
  $MAIN_POS
  $LIN_SPD
  tag : INTEGER
ENDNODEDEF
VAR pth : PATH OF nd
VAR i : INTEGER
BEGIN
  NODE_APP(pth, 3)
  FOR i := 1 TO 3 DO
    pth.NODE[i].$MAIN_POS := POS(100 * i, 0, 500, 0, 180, 0, '')
    pth.NODE[i].$LIN_SPD := 0.1 * i
  ENDFOR
  WRITE (PATH_LEN(pth), NL)
  MOVE LINEAR ALONG pth[2..3]
  MOVEFLY ALONG pth ADVANCE
END t
";
    let (r, arm) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    assert_eq!(r.output, "3\n");
    let c: Vec<_> = arm.commands.iter().map(|(t, c)| (*t, c)).collect();
    assert_eq!(c.len(), 5);
    let names: Vec<_> = c
        .iter()
        .map(|(_, c)| c.target_name.clone().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "pth.NODE[2]",
            "pth.NODE[3]",
            "pth.NODE[1]",
            "pth.NODE[2]",
            "pth.NODE[3]"
        ]
    );
    assert!(close(c[0].1.settings.lin_spd, 0.2));
    assert!(close(c[1].1.settings.lin_spd, 0.3));
    assert!(c
        .iter()
        .all(|(_, c)| c.kind == MoveKind::Linear || c.line == 17));
    // MOVE ALONG: the nodes before the last are queued without waiting, the last waits.
    assert!(c[0].1.advance && !c[1].1.advance && !c[0].1.fly);
    assert_eq!((c[0].0, c[1].0), (0.0, 0.0));
    // MOVEFLY ALONG ... ADVANCE blends through every node and goes on at once.
    assert!(c[2..].iter().all(|(t, c)| c.fly && c.advance && *t == 2.0));
    assert_eq!(r.end_time, 5.0);
}

#[test]
fn an_arm_fault_is_a_runtime_error_at_the_statement() {
    let src = "PROGRAM t
BEGIN
  MOVE TO {1, 0, 0, 0, 0, 0}
  WRITE ('before', NL)
  MOVE LINEAR TO POS(200000, 0, 0, 0, 0, 0, '')
  WRITE ('after', NL)
END t
";
    let (r, _) = run(src);
    assert_eq!(
        err_line(&r),
        "t.pdl:5:3: runtime error R4: the target is out of the test arm's reach"
    );
    // What ran before the error is kept.
    assert_eq!(r.output, "before\n");
    assert_eq!(r.moves, 1);
    let (r, _) = run("PROGRAM t\nBEGIN\n  MOVE TO {1, 2, 3}\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:3:11: runtime error R4: the joint target has 3 value(s); the arm has 6 axes"
    );
}

fn lecture_fixed() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/lecture/pezzo.pdl"
    ))
    .unwrap()
    .replace("MOVE TO scarico", "MOVE TO scarto")
    .replace("OPEN HAND\n", "OPEN HAND 1\n")
}

#[test]
fn the_lecture_program_without_its_variable_file() {
    let (r, arm) = run_on("pezzo", &lecture_fixed(), &RunOptions::default());
    assert_eq!(
        r.error_line("pezzo.pdl").unwrap(),
        "pezzo.pdl:5:11: runtime error R1: 'riposo' is uninitialised (no value in pezzo.lsv)"
    );
    assert!(arm.commands.is_empty());
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/pezzo.pdl"
    ))
    .unwrap();
    let opts = RunOptions {
        var_file: "taught.var".into(),
        ..RunOptions::default()
    };
    let (r, _) = run_on("pezzo", &example, &opts);
    assert_eq!(
        r.error_line("pezzo.pdl").unwrap(),
        "pezzo.pdl:9:11: runtime error R1: 'riposo' is uninitialised (no value in taught.var)"
    );
}

#[test]
fn the_lecture_program_with_its_positions_and_inputs() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let src = std::fs::read_to_string(format!("{dir}pezzo.pdl")).unwrap();
    let lsv = std::fs::read_to_string(format!("{dir}pezzo.lsv")).unwrap();
    let (checked, vars, vdiags) = soave_pdl::check_with_vars(
        "pezzo.pdl",
        &src,
        &lsv,
        &[6],
        &soave_pdl::Options::default(),
    );
    assert!(!checked.has_errors() && vdiags.is_empty());
    assert_eq!(vars.len(), 4);
    // Cycle 1: a piece at 2 s, good; cycle 2: a piece at 6 s, rejected ($DIN[2] ON at 5 s).
    let io = Scenario::parse(
        "[[event]]\ntime = 2.0\nport = \"$DIN[1]\"\nvalue = true\n\
         [[event]]\ntime = 3.1\nport = \"$DIN[1]\"\nvalue = false\n\
         [[event]]\ntime = 5.0\nport = \"$DIN[2]\"\nvalue = true\n\
         [[event]]\ntime = 6.0\nport = \"$DIN[1]\"\nvalue = true\n",
    )
    .unwrap();
    let opts = RunOptions {
        vars,
        io,
        cycles: 2,
        ..RunOptions::default()
    };
    let mut arm = run_support::TestArm::new();
    let r = soave_pdl::run(checked.program.as_ref().unwrap(), &mut arm, &opts);
    assert!(
        r.completed(),
        "{}",
        r.error_line("pezzo.pdl").unwrap_or_default()
    );
    let moves: Vec<(f64, f64, String)> = r
        .timeline
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Move {
                start, end, target, ..
            } => Some((*start, *end, target.clone().unwrap())),
            _ => None,
        })
        .collect();
    let expect = [
        // riposo 0-1, OPEN 1-1.2, wait to 2.0, trasp 2-3, CLOSE 3-3.2, tavola 3.2-4.2, OPEN to 4.4
        (0.0, 1.0, "riposo"),
        (2.0, 3.0, "trasp"),
        (3.2, 4.2, "tavola"),
        // cycle 2 from 4.4: riposo 4.4-5.4, OPEN to 5.6, wait to 6.0, trasp 6-7, CLOSE to 7.2,
        // $DIN[2] is ON: scarto 7.2-8.2, OPEN to 8.4
        (4.4, 5.4, "riposo"),
        (6.0, 7.0, "trasp"),
        (7.2, 8.2, "scarto"),
    ];
    assert_eq!(moves.len(), expect.len(), "{moves:?}");
    for (m, e) in moves.iter().zip(expect) {
        assert!(
            close(m.0, e.0) && close(m.1, e.1) && m.2 == e.2,
            "{m:?} vs {e:?}"
        );
    }
    assert_eq!(r.cycle_starts.len(), 2);
    assert!(close(r.cycle_starts[1], 4.4));
    assert!(close(r.end_time, 8.4));
    let hands: Vec<HandActionKind> = r
        .timeline
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Hand { action, .. } => Some(action),
            _ => None,
        })
        .collect();
    assert_eq!(hands.len(), 6);
    assert_eq!(hands[1], HandActionKind::Close);
    // riposo in metres reached the arm: X 346.624 mm.
    match &arm.commands[0].1.dest {
        Destination::To(Target::Pose { pose, .. }) => {
            assert!(close(pose.translation.vector.x, 0.346624));
        }
        d => panic!("{d:?}"),
    }
}
