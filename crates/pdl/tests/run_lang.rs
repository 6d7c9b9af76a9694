//! The interpreter's non-motion language: values, expressions, statements, routines, built-ins
//! and the runtime errors, on the test double arm (tests/run_support).

mod run_support;
use run_support::{err_line, prog, run, run_on};
use soave_pdl::run::EventKind;
use soave_pdl::RunOptions;

fn output(decls: &str, body: &str) -> String {
    let (r, _) = run(&prog(decls, body));
    assert!(r.completed(), "{}", err_line(&r));
    r.output
}

#[test]
fn arithmetic_and_precedence() {
    let out = output(
        "VAR i, j : INTEGER\nVAR x : REAL",
        "  i := 7 DIV 2 + 7 MOD 3 * 4\n  x := 7 / 2\n  j := -2 * 3 + 0x10 SHL 2\n  WRITE (i, ' ', x, ' ', j, ' ', 5 AND 3, ' ', 5 OR 2 XOR 1, ' ', NOT 0, NL)",
    );
    // 3 + 1*4 = 7; 3.5; -6 + 64 = 58; 5 AND 3 = 1; (5 OR 2) XOR 1 = 6; NOT 0 = -1
    assert_eq!(out, "7 3.5 58 1 6 -1\n");
}

#[test]
fn integer_to_real_and_strings() {
    let out = output(
        "VAR x : REAL\nVAR s : STRING[5]\nVAR b : BOOLEAN",
        "  x := 3\n  s := STR_CAT('abc', 'defgh')\n  b := ('abc' < 'abd')\n  WRITE (x, '|', s, '|', STR_LEN(s), '|', b, NL)",
    );
    assert_eq!(out, "3.0|abcde|5|TRUE\n");
}

#[test]
fn loops_and_select() {
    let out = output(
        "VAR i, s, n : INTEGER",
        "  s := 0\n  FOR i := 1 TO 10 DO\n    s := s + i\n  ENDFOR\n  WRITE (s, ' ')\n  FOR i := 5 DOWNTO 3 DO\n    WRITE (i)\n  ENDFOR\n  n := 0\n  WHILE n < 100 DO\n    n := n * 2 + 1\n    IF n = 15 THEN\n      BREAK\n    ENDIF\n  ENDWHILE\n  WRITE (' ', n)\n  REPEAT\n    n := n - 4\n  UNTIL n < 0\n  WRITE (' ', n, ' ')\n  FOR i := 1 TO 6 DO\n    SELECT i OF\n      CASE (1, 3):\n        WRITE ('a')\n      CASE (2):\n        WRITE ('b')\n      CASE (6):\n        WRITE ('f')\n      ELSE:\n        WRITE ('-')\n    ENDSELECT\n  ENDFOR\n  s := 0\n  FOR i := 1 TO 10 DO\n    IF i MOD 2 = 0 THEN\n      CONTINUE\n    ENDIF\n    s := s + i\n  ENDFOR\n  WRITE (' ', s, NL)",
    );
    // 55; 543; 1,3,7,15 -> BREAK at 15; 15-4*4 = -1; a b a - - f; 1+3+5+7+9 = 25
    assert_eq!(out, "55 543 15 -1 aba--f 25\n");
}

#[test]
fn routines_by_reference_and_by_value() {
    let src = "PROGRAM t
VAR a, b, c : INTEGER
VAR arr : ARRAY[3] OF INTEGER
ROUTINE bump(n : INTEGER)
BEGIN
  n := n + 10
END bump
ROUTINE twice(x : INTEGER) : INTEGER
BEGIN
  RETURN (x * 2)
END twice
ROUTINE fact(n : INTEGER) : INTEGER
BEGIN
  IF n <= 1 THEN
    RETURN (1)
  ENDIF
  RETURN (n * fact(n - 1))
END fact
ROUTINE swap(p, q : INTEGER)
VAR tmp : INTEGER
BEGIN
  tmp := p
  p := q
  q := tmp
END swap
BEGIN
  a := 1
  b := 2
  c := 3
  bump(a)
  bump((b))
  bump(c + 0)
  arr[1] := 5
  arr[2] := 6
  bump(arr[2])
  swap(a, arr[1])
  WRITE (a, ' ', b, ' ', c, ' ', arr[1], ' ', arr[2], ' ', twice(b), ' ', fact(10), NL)
END t
";
    let (r, _) = run_on("t", src, &RunOptions::default());
    assert!(r.completed(), "{}", err_line(&r));
    // a by reference: 11; (b) by value: 2; c + 0 by value: 3; arr[2] by reference: 16;
    // swap(a, arr[1]): a = 5, arr[1] = 11; twice(2) = 4; 10! = 3628800
    assert_eq!(r.output, "5 2 3 11 16 4 3628800\n");
}

#[test]
fn records_arrays_and_builtins() {
    let out = output(
        "TYPE pt = RECORD\n  x, y : REAL\n  tag : INTEGER\nENDRECORD\nVAR r : pt\nVAR m : ARRAY[2, 3] OF INTEGER\nVAR i, j, k : INTEGER\nVAR v : VECTOR\nVAR p, q : POSITION\nVAR x, y, z, e1, e2, e3 : REAL\nVAR cf : STRING[20]",
        "  r.x := 1.5\n  r.tag := 7\n  FOR i := 1 TO 2 DO\n    FOR j := 1 TO 3 DO\n      m[i, j] := i * 10 + j\n    ENDFOR\n  ENDFOR\n  WRITE (r.x, ' ', r.tag, ' ', m[2, 3], ' ', m[1, 2], NL)\n  WRITE (ROUND(2.5), ' ', TRUNC(-2.7), ' ', ABS(-4), ' ', SQRT(16), ' ', ROUND(SIN(30) * 1000), ' ', ROUND(ATAN2(1, 1)), NL)\n  k := 0\n  BIT_SET(k, 3)\n  BIT_SET(k, 1)\n  BIT_CLEAR(k, 1)\n  WRITE (k, ' ', BIT_TEST(k, 3), ' ', BIT_TEST(k, 1), NL)\n  v := VEC(1, 2, 3) * 2 - VEC(1, 1, 1)\n  WRITE (v, NL)\n  p := POS(100, 0, 0, 90, 0, 0, 'S')\n  q := p : POS(10, 0, 0, 0, 0, 0, '')\n  POS_SHIFT(q, VEC(0, 0, 5))\n  POS_XTRT(q, x, y, z, e1, e2, e3, cf)\n  WRITE (x, ' ', y, ' ', z, ' ', cf, ' ', VAR_UNINIT(e1), ' ', VAR_UNINIT(r.y), NL)",
    );
    assert_eq!(
        out,
        "1.5 7 23 12\n3 -2 4 4.0 500 45\n4 TRUE FALSE\nVEC(1.0, 3.0, 5.0)\n100.0 10.0 5.0 S FALSE TRUE\n"
    );
}

#[test]
fn write_to_the_teach_pendant_is_not_standard_output() {
    let (r, _) = run(&prog(
        "",
        "  WRITE LUN_TP ('tp', NL)\n  WRITE LUN_CRT ('crt', NL)",
    ));
    assert_eq!(r.output, "crt\n");
    let writes: Vec<(&str, u32)> = r
        .timeline
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Write { text } => Some((text.as_str(), e.line)),
            _ => None,
        })
        .collect();
    assert_eq!(writes, vec![("tp\n", 4), ("crt\n", 5)]);
}

#[test]
fn random_is_seeded() {
    let src = prog(
        "VAR i : INTEGER",
        "  FOR i := 1 TO 5 DO\n    WRITE (RANDOM(100), ' ')\n  ENDFOR",
    );
    let a = run_on("t", &src, &RunOptions::default()).0.output;
    let b = run_on("t", &src, &RunOptions::default()).0.output;
    let c = run_on(
        "t",
        &src,
        &RunOptions {
            seed: 7,
            ..RunOptions::default()
        },
    )
    .0
    .output;
    assert_eq!(a, b);
    assert_ne!(a, c);
    let nums: Vec<i64> = a.split_whitespace().map(|s| s.parse().unwrap()).collect();
    assert_eq!(nums.len(), 5);
    assert!(nums.iter().all(|n| (0..100).contains(n)), "{nums:?}");
}

// ---- runtime errors, each with its exact place ----

#[test]
fn r1_uninitialised_local_and_global() {
    let (r, _) = run("PROGRAM t\nVAR n, m : INTEGER\nBEGIN\n  n := 1\n  n := n + m\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:5:12: runtime error R1: 'm' is uninitialised (no value in t.lsv)"
    );
    let (r, _) = run(
        "PROGRAM t\nVAR n : INTEGER\nROUTINE f : INTEGER\nVAR k : INTEGER\nBEGIN\n  RETURN (k)\nEND f\nBEGIN\n  n := f\nEND t\n",
    );
    assert_eq!(
        err_line(&r),
        "t.pdl:6:11: runtime error R1: 'k' is uninitialised"
    );
}

#[test]
fn r2_port_and_array_index() {
    let (r, _) = run(
        "PROGRAM t\nVAR i : INTEGER\nVAR b : BOOLEAN\nBEGIN\n  i := 0\n  b := $DIN[i]\nEND t\n",
    );
    assert_eq!(
        err_line(&r),
        "t.pdl:6:13: runtime error R2: $DIN[0]: the index is out of range 1..4096"
    );
    let (r, _) = run("PROGRAM t\nVAR i : INTEGER\nVAR a : ARRAY[3] OF INTEGER\nBEGIN\n  i := 4\n  a[i] := 1\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:6:5: runtime error R2: index 4 of 'a' is out of range 1..3"
    );
}

#[test]
fn r3_division_overflow_and_domains() {
    let (r, _) = run("PROGRAM t\nVAR i, z : INTEGER\nBEGIN\n  z := 0\n  i := 7 DIV z\nEND t\n");
    assert_eq!(err_line(&r), "t.pdl:5:14: runtime error R3: DIV by zero");
    let (r, _) = run("PROGRAM t\nVAR i : INTEGER\nBEGIN\n  i := MAXINT\n  i := i + 1\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:5:8: runtime error R3: INTEGER overflow: 2147483647 + 1 is outside -2147483648..2147483647"
    );
    let (r, _) = run("PROGRAM t\nVAR x : REAL\nBEGIN\n  x := -1\n  x := SQRT(x)\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:5:13: runtime error R3: SQRT(-1): the argument must be ≥ 0"
    );
    let (r, _) = run("PROGRAM t\nVAR i : INTEGER\nBEGIN\n  i := ROUND(3.0e9)\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:4:8: runtime error R3: ROUND(3000000000) = 3000000000 is outside the INTEGER range -2147483648..2147483647"
    );
    // A motion setting out of its range stops the run where it is stored, never clamped.
    let (r, _) = run("PROGRAM t\nBEGIN\n  $PROG_SPD_OVR := 0\nEND t\n");
    assert_eq!(
        err_line(&r),
        "t.pdl:3:3: runtime error R3: 0 is not allowed for $PROG_SPD_OVR: an override is 1..100 %"
    );
}

#[test]
fn r7_recursion_is_bounded() {
    let src = "PROGRAM t\nVAR n : INTEGER\nROUTINE down(k : INTEGER) : INTEGER\nBEGIN\n  RETURN (down(k + 1))\nEND down\nBEGIN\n  n := down(0)\nEND t\n";
    let (r, _) = run(src);
    assert_eq!(
        err_line(&r),
        "t.pdl:5:11: runtime error R7: stack overflow: calling 'down' would nest 201 routine calls (at most 200)"
    );
}

#[test]
fn r8_endless_loop_hits_the_statement_budget() {
    let opts = RunOptions {
        max_steps: 10_000,
        ..RunOptions::default()
    };
    let (r, _) = run_on(
        "t",
        &prog(
            "VAR i : INTEGER",
            "  i := 0\n  WHILE TRUE DO\n    i := i + 1\n  ENDWHILE",
        ),
        &opts,
    );
    assert_eq!(
        err_line(&r),
        "t.pdl:6:5: runtime error R8: the run executed its limit of 10000 statements (an endless loop?)"
    );
    // A WAIT FOR past the run's time limit.
    let opts = RunOptions {
        max_time: 5.0,
        ..RunOptions::default()
    };
    let (r, _) = run_on(
        "t",
        &prog(
            "",
            "  DELAY 1000
  WAIT FOR $TIMER[1] < 0",
        ),
        &opts,
    );
    assert_eq!(
        err_line(&r),
        "t.pdl:5:3: runtime error R8: the run passed its time limit of 5 s of simulated time"
    );
}

#[test]
fn a_million_iterations_run_fast() {
    let src = prog(
        "VAR i, s, k : INTEGER\nVAR x : REAL",
        "  s := 0\n  x := 0.0\n  FOR i := 1 TO 1000000 DO\n    k := (i * 3 + 7) MOD 1000\n    s := (s + k) MOD 65536\n    x := x + k / 2\n  ENDFOR\n  WRITE (s, ' ', ROUND(x), NL)",
    );
    let t0 = std::time::Instant::now();
    let (r, _) = run(&src);
    let dt = t0.elapsed().as_secs_f64();
    assert!(r.completed(), "{}", err_line(&r));
    let mut s: i64 = 0;
    let mut x = 0.0;
    for i in 1..=1_000_000i64 {
        let k = (i * 3 + 7) % 1000;
        s = (s + k) % 65536;
        x += k as f64 / 2.0;
    }
    assert_eq!(r.output, format!("{s} {}\n", x.round() as i64));
    // 3 statements + the loop step per iteration; the target is 1 s in a release build (this
    // bound is loose for a loaded machine and debug builds; the bench measures it).
    let limit = if cfg!(debug_assertions) { 30.0 } else { 3.0 };
    assert!(dt < limit, "10^6 iterations took {dt:.3} s");
}

#[test]
fn a_reference_to_a_deleted_path_node_reads_as_uninitialised() {
    let src = "PROGRAM t
TYPE nd = NODEDEF
  k : INTEGER
ENDNODEDEF
VAR pth : PATH OF nd
VAR n : INTEGER
ROUTINE shrink(v : INTEGER)
BEGIN
  NODE_DEL(pth, 2)
  n := v
END shrink
BEGIN
  NODE_APP(pth, 2)
  pth.NODE[2].k := 5
  shrink(pth.NODE[2].k)
END t
";
    let (r, _) = run(src);
    assert_eq!(
        err_line(&r),
        "t.pdl:10:8: runtime error R1: 'v' is uninitialised"
    );
}
