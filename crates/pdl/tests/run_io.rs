//! Simulated time and I/O: WAIT FOR on scenario inputs, DELAY, outputs between moves, PULSE,
//! hands, $TIMER, and the scenario file's errors (on the test double arm, tests/run_support).

mod run_support;
use run_support::{err_line, run, run_on};
use soave_pdl::io::Scenario;
use soave_pdl::run::{Event, EventKind, HandActionKind, IoValue};
use soave_pdl::RunOptions;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

fn outputs(tl: &[Event]) -> Vec<(f64, u32, String, IoValue)> {
    tl.iter()
        .filter_map(|e| match &e.kind {
            EventKind::Output { port, value } => Some((e.time, e.line, port.clone(), *value)),
            _ => None,
        })
        .collect()
}

fn moves(tl: &[Event]) -> Vec<(f64, f64, u32)> {
    tl.iter()
        .filter_map(|e| match &e.kind {
            EventKind::Move { start, end, .. } => Some((*start, *end, e.line)),
            _ => None,
        })
        .collect()
}

#[test]
fn wait_for_an_input_that_changes_at_a_scheduled_time() {
    let src = "PROGRAM t
BEGIN
  MOVE TO {0, 0, 0, 0, 0, 0}
  WAIT FOR $DIN[1] = ON
  MOVE TO {10, 0, 0, 0, 0, 0}
END t
";
    let io =
        Scenario::parse("[[event]]\ntime = 2.345\nport = \"$DIN[1]\"\nvalue = true\n").unwrap();
    let (r, arm) = run_on(
        "t",
        src,
        &RunOptions {
            io,
            ..RunOptions::default()
        },
    );
    assert!(r.completed(), "{}", err_line(&r));
    // The first move ends at 1 s; the wait scans every 10 ms from there, so the input at
    // 2.345 s is seen at the scan of 2.35 s, where the second move starts.
    let m = moves(&r.timeline);
    assert_eq!(m.len(), 2);
    assert_eq!((m[0].0, m[0].1), (0.0, 1.0));
    assert!(close(m[1].0, 2.35) && close(m[1].1, 3.35), "{m:?}");
    assert!(m[1].0 > 2.345);
    let input = r
        .timeline
        .iter()
        .find(|e| matches!(e.kind, EventKind::Input { .. }))
        .unwrap();
    assert_eq!(input.time, 2.345);
    assert_eq!(input.line, 4);
    assert_eq!(
        input.kind,
        EventKind::Input {
            port: "$DIN[1]".into(),
            value: IoValue::Bool(true)
        }
    );
    let wait = r
        .timeline
        .iter()
        .find_map(|e| match e.kind {
            EventKind::Wait { start, end } => Some((e.line, start, end)),
            _ => None,
        })
        .unwrap();
    assert_eq!(wait.0, 4);
    assert_eq!(wait.1, 1.0);
    assert!(close(wait.2, 2.35));
    // The arm was asked for the second move at the end of the wait, in radians.
    assert!(close(arm.commands[1].0, 2.35));
    match &arm.commands[1].1.dest {
        soave_pdl::arm::Destination::To(soave_pdl::arm::Target::Joints(q)) => {
            assert!(close(q[0], 10f64.to_radians()));
        }
        d => panic!("{d:?}"),
    }
    assert!(close(r.end_time, 3.35));
    // The timeline is in time order.
    assert!(r.timeline.windows(2).all(|w| w[0].time <= w[1].time));
}

#[test]
fn outputs_between_moves_at_the_right_time() {
    let src = "PROGRAM t
BEGIN
  MOVE TO {0, 0, 0, 0, 0, 0}
  $DOUT[3] := ON
  MOVE TO {1, 0, 0, 0, 0, 0} ADVANCE
  $DOUT[4] := ON
  DELAY 250
  $DOUT[3] := OFF
END t
";
    let (r, _) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    assert_eq!(
        outputs(&r.timeline),
        vec![
            (1.0, 4, "$DOUT[3]".into(), IoValue::Bool(true)),
            (1.0, 6, "$DOUT[4]".into(), IoValue::Bool(true)),
            (1.25, 8, "$DOUT[3]".into(), IoValue::Bool(false)),
        ]
    );
    // The ADVANCE move runs 1..2 s while the DELAY runs; END waits for it.
    assert_eq!(moves(&r.timeline), vec![(0.0, 1.0, 3), (1.0, 2.0, 5)]);
    assert_eq!(r.end_time, 2.0);
}

#[test]
fn pulse_and_hands_drive_outputs_later() {
    let src = "PROGRAM t
BEGIN
  PULSE $DOUT[2], 100
  CLOSE HAND 1
  OPEN HAND 1
END t
";
    let opts = RunOptions {
        hand_outputs: vec![5],
        hand_time: 0.25,
        ..RunOptions::default()
    };
    let (r, _) = run_on("t", src, &opts);
    assert!(r.completed(), "{}", err_line(&r));
    assert_eq!(
        outputs(&r.timeline),
        vec![
            (0.0, 3, "$DOUT[2]".into(), IoValue::Bool(true)),
            (0.1, 3, "$DOUT[2]".into(), IoValue::Bool(false)),
            (0.25, 4, "$DOUT[5]".into(), IoValue::Bool(true)),
            (0.5, 5, "$DOUT[5]".into(), IoValue::Bool(false)),
        ]
    );
    let hands: Vec<(f64, i64, HandActionKind)> = r
        .timeline
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Hand { hand, action } => Some((e.time, hand, action)),
            _ => None,
        })
        .collect();
    assert_eq!(
        hands,
        vec![
            (0.0, 1, HandActionKind::Close),
            (0.25, 1, HandActionKind::Open)
        ]
    );
    assert_eq!(r.end_time, 0.5);
}

#[test]
fn timers_and_clock_follow_simulated_time() {
    let src = "PROGRAM t
VAR c : REAL
BEGIN
  DELAY 1500
  $TIMER[1] := 0
  WAIT FOR $TIMER[1] > 500
  c := CLOCK
  WRITE (c, ' ', $TIMER[1], NL)
END t
";
    let (r, _) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    // The timer counts from 1.5 s; 500 ms is not > 500, so the scan of 2.01 s ends the wait.
    let parts: Vec<f64> = r
        .output
        .split_whitespace()
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(close(parts[0], 2.01), "{}", r.output);
    assert_eq!(parts[1], 510.0);
}

#[test]
fn analog_inputs_and_a_wait_that_cannot_end() {
    let src = "PROGRAM t
VAR a : INTEGER
BEGIN
  WAIT FOR $AIN[2] > 100
  a := $AIN[2]
  WRITE (a, NL)
  WAIT FOR $DIN[7]
END t
";
    let io = Scenario::parse(
        "[[event]]\ntime = 0.5\nport = \"$AIN[2]\"\nvalue = 50\n[[event]]\ntime = 0.75\nport = \"$AIN[2]\"\nvalue = 150\n",
    )
    .unwrap();
    let (r, _) = run_on(
        "t",
        src,
        &RunOptions {
            io,
            ..RunOptions::default()
        },
    );
    assert_eq!(r.output, "150\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:7:3: runtime error R5: WAIT FOR can never end: its condition is false at 0.75 s and the I/O scenario changes no input after that"
    );
    // Both input changes are on the timeline, during the first WAIT FOR (line 4).
    let inputs: Vec<(f64, u32)> = r
        .timeline
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Input { .. }))
        .map(|e| (e.time, e.line))
        .collect();
    assert_eq!(inputs, vec![(0.5, 4), (0.75, 4)]);
}

#[test]
fn scenario_errors_have_line_and_column() {
    let src = "# pezzo's inputs\n[[event]]\ntime = 1.0\nport = \"$DIN[1]\"\nvalue = true\n\n[[event]]\ntime = \"soon\"\nport = \"$DIN[1]\"\nvalue = 1\n[[event]]\ntime = 2\nprot = \"$DIN[2]\"\nvalue = true\n";
    let e = Scenario::parse(src).unwrap_err();
    let lines: Vec<String> = e
        .iter()
        .map(|d| format!("{}:{}: {} {}", d.span.line, d.span.col, d.code, d.message))
        .collect();
    assert_eq!(
        lines,
        vec![
            "8:8: S1 time is a string: it must be a number of seconds ≥ 0",
            "11:1: S1 the event has no 'port' (an event has time, port and value)",
            "13:1: S1 unknown key 'prot' in an event: the keys are time, port and value",
        ]
    );
    let e = Scenario::parse("[[event]]\ntime = 1\nport = \"$AIN[1]\"\nvalue = 2.5\n").unwrap_err();
    assert_eq!((e[0].span.line, e[0].span.col), (4, 9));
    assert_eq!(
        e[0].message,
        "value for $AIN[1] is 2.5 (not an integer): $AIN[1] is an INTEGER port"
    );
    let e = Scenario::parse("[[event]\n").unwrap_err();
    assert_eq!(e[0].span.line, 1);
    assert!(
        e[0].message.starts_with("not valid TOML"),
        "{}",
        e[0].message
    );
}
