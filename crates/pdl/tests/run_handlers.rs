//! Condition handlers: WHEN expr with ENABLE (self-disabling, NODISABLE), WHEN AT START / AT END
//! attached to a move with WITH CONDITION[n] (on the test double arm, tests/run_support).

mod run_support;
use run_support::{err_line, run, run_on};
use soave_pdl::io::Scenario;
use soave_pdl::run::{EventKind, IoValue};
use soave_pdl::RunOptions;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

fn pulses() -> Scenario {
    Scenario::parse(
        "[[event]]\ntime = 0.333\nport = \"$DIN[1]\"\nvalue = true\n\
         [[event]]\ntime = 0.5\nport = \"$DIN[1]\"\nvalue = false\n\
         [[event]]\ntime = 0.7\nport = \"$DIN[1]\"\nvalue = true\n",
    )
    .unwrap()
}

#[test]
fn a_when_handler_fires_once_at_the_scan_after_its_input() {
    let src = "PROGRAM t
VAR n : INTEGER
VAR c : REAL
BEGIN
  n := 0
  CONDITION[1]:
    WHEN $DIN[1] DO
      n := n + 1
      c := CLOCK
  ENDCONDITION
  ENABLE CONDITION[1]
  DELAY 1000
  WRITE (n, ' ', c, NL)
END t
";
    let (r, _) = run_on(
        "t",
        src,
        &RunOptions {
            io: pulses(),
            ..RunOptions::default()
        },
    );
    assert!(r.completed(), "{}", err_line(&r));
    // Seen at the 0.34 s scan; the handler then disables itself, so 0.7 s does not fire it.
    let parts: Vec<f64> = r
        .output
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(parts[0], 1.0);
    assert!(close(parts[1], 0.34), "{}", r.output);
}

#[test]
fn nodisable_fires_at_every_scan_while_true_and_disable_stops_it() {
    let src = "PROGRAM t
VAR n : INTEGER
BEGIN
  n := 0
  CONDITION[1] NODISABLE:
    WHEN $DIN[1] DO
      n := n + 1
  ENDCONDITION
  ENABLE CONDITION[1]
  DELAY 600
  WRITE (n, NL)
  DISABLE CONDITION[1]
  DELAY 400
  WRITE (n, NL)
END t
";
    let (r, _) = run_on(
        "t",
        src,
        &RunOptions {
            io: pulses(),
            ..RunOptions::default()
        },
    );
    assert!(r.completed(), "{}", err_line(&r));
    // True from 0.333 to 0.5 s: the scans 0.34 … 0.49 (16); disabled before 0.7 s.
    assert_eq!(r.output, "16\n16\n");
}

#[test]
fn attached_handlers_run_at_the_start_and_end_of_their_move() {
    let src = "PROGRAM t
BEGIN
  CONDITION[2]:
    WHEN AT START DO
      $DOUT[2] := ON
    WHEN AT END DO
      $DOUT[2] := OFF
  ENDCONDITION
  MOVE TO {0, 0, 0, 0, 0, 0} ADVANCE
  MOVE TO {1, 0, 0, 0, 0, 0} ADVANCE WITH CONDITION[2]
  $DOUT[3] := ON
END t
";
    let (r, _) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    let outs: Vec<(f64, u32, String, IoValue)> = r
        .timeline
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Output { port, value } => Some((e.time, e.line, port.clone(), *value)),
            _ => None,
        })
        .collect();
    // Both moves are queued at 0 s (ADVANCE); the second runs 1..2 s, and its handler's actions
    // run then, on their own lines, while $DOUT[3] was set at once.
    assert_eq!(
        outs,
        vec![
            (0.0, 11, "$DOUT[3]".into(), IoValue::Bool(true)),
            (1.0, 5, "$DOUT[2]".into(), IoValue::Bool(true)),
            (2.0, 7, "$DOUT[2]".into(), IoValue::Bool(false)),
        ]
    );
    assert_eq!(r.end_time, 2.0);
}

#[test]
fn enabling_an_undefined_handler_is_an_error() {
    let src = "PROGRAM t
BEGIN
  ENABLE CONDITION[4]
  CONDITION[4]:
    WHEN $DIN[1] DO
      $DOUT[1] := ON
  ENDCONDITION
END t
";
    let (r, _) = run(src);
    assert_eq!(
        err_line(&r),
        "t.pdl:3:20: runtime error R1: CONDITION[4] is not defined yet: its CONDITION statement has not run"
    );
}

#[test]
fn a_wait_for_sees_what_a_handler_sets_at_its_scan() {
    let src = "PROGRAM t
VAR flag : BOOLEAN
VAR c : REAL
BEGIN
  flag := FALSE
  CONDITION[1]:
    WHEN $TIMER[1] > 250 DO
      flag := TRUE
  ENDCONDITION
  ENABLE CONDITION[1]
  WAIT FOR flag
  c := CLOCK
  WRITE (c, NL)
END t
";
    let (r, _) = run(src);
    assert!(r.completed(), "{}", err_line(&r));
    // The handler fires at the 0.26 s scan; the WAIT FOR ends at that same scan.
    let c: f64 = r.output.trim().parse().unwrap();
    assert!(close(c, 0.26), "{}", r.output);
}
