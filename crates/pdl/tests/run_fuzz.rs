//! Random INTEGER expressions (every arithmetic, bitwise and shift operator, literals near the
//! 32-bit limits, variables) evaluated by the interpreter and by a reference written here:
//! the same value, or R3 exactly where the reference overflows or divides by zero. Run with
//! `SOAVE_FUZZ=N` for more cases.

mod run_support;
use proptest::prelude::*;
use soave_pdl::RunOptions;

#[derive(Debug, Clone)]
enum E {
    Lit(i64),
    Var(usize),
    Neg(Box<E>),
    Not(Box<E>),
    Bin(&'static str, Box<E>, Box<E>),
    Shift(&'static str, Box<E>, i64),
}

const VARS: [i64; 3] = [7, -2_147_483_648, 46_341];

fn text(e: &E) -> String {
    match e {
        E::Lit(n) if *n < 0 => format!("(-{})", -n),
        E::Lit(n) => n.to_string(),
        E::Var(i) => ["a", "b", "c"][*i].to_string(),
        E::Neg(x) => format!("(-{})", text(x)),
        E::Not(x) => format!("(NOT {})", text(x)),
        E::Bin(op, l, r) => format!("({} {op} {})", text(l), text(r)),
        E::Shift(op, l, k) => format!("({} {op} {k})", text(l)),
    }
}

/// The reference: `None` where the interpreter must stop with R3.
fn reference(e: &E) -> Option<i64> {
    let fits = |v: i64| {
        (i64::from(i32::MIN)..=i64::from(i32::MAX))
            .contains(&v)
            .then_some(v)
    };
    match e {
        E::Lit(n) => Some(*n),
        E::Var(i) => Some(VARS[*i]),
        E::Neg(x) => fits(-reference(x)?),
        E::Not(x) => Some(i64::from(!(reference(x)? as i32))),
        E::Bin(op, l, r) => {
            let a = reference(l)?;
            let b = reference(r)?;
            match *op {
                "+" => fits(a + b),
                "-" => fits(a - b),
                "*" => fits(a * b),
                "DIV" => (b != 0).then(|| a / b).and_then(fits),
                "MOD" => (b != 0).then(|| a % b).and_then(fits),
                "AND" => Some(i64::from(a as i32 & b as i32)),
                "OR" => Some(i64::from(a as i32 | b as i32)),
                _ => Some(i64::from(a as i32 ^ b as i32)),
            }
        }
        E::Shift(op, l, k) => {
            let a = reference(l)? as i32 as u32;
            if !(0..32).contains(k) {
                return None;
            }
            let k = *k as u32;
            let v = match *op {
                "SHL" => a << k,
                "SHR" => a >> k,
                "ROL" => a.rotate_left(k),
                _ => a.rotate_right(k),
            };
            Some(i64::from(v as i32))
        }
    }
}

fn expr() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        (-1000i64..1000).prop_map(E::Lit),
        prop::sample::select(vec![0i64, 1, -1, 2_147_483_647, -2_147_483_647, 65_536])
            .prop_map(E::Lit),
        (0usize..3).prop_map(E::Var),
    ];
    leaf.prop_recursive(5, 40, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|x| E::Neg(Box::new(x))),
            inner.clone().prop_map(|x| E::Not(Box::new(x))),
            (
                prop::sample::select(vec!["+", "-", "*", "DIV", "MOD", "AND", "OR", "XOR"]),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, l, r)| E::Bin(op, Box::new(l), Box::new(r))),
            (
                prop::sample::select(vec!["SHL", "SHR", "ROL", "ROR"]),
                inner,
                0i64..34
            )
                .prop_map(|(op, l, k)| E::Shift(op, Box::new(l), k)),
        ]
    })
}

proptest! {
    #![proptest_config(soave_testkit::fuzz::config())]

    #[test]
    fn integer_expressions_match_the_reference(e in expr()) {
        let src = format!(
            "PROGRAM t\nVAR a, b, c, r : INTEGER\nBEGIN\n  a := 7\n  b := -2147483647 - 1\n  c := 46341\n  r := {}\n  WRITE (r)\nEND t\n",
            text(&e)
        );
        let (res, _) = run_support::run_on("t", &src, &RunOptions::default());
        match reference(&e) {
            Some(v) => {
                prop_assert!(res.completed(), "{}: {}", text(&e), run_support::err_line(&res));
                prop_assert_eq!(res.output, v.to_string(), "{}", text(&e));
            }
            None => {
                let err = res.error.as_ref();
                prop_assert!(err.is_some_and(|d| d.code == "R3" && d.span.line == 7),
                    "{}: expected R3 on line 7, got {}", text(&e), run_support::err_line(&res));
            }
        }
    }
}

/// Valid programs that reach most of the interpreter; the mutations change one number each.
const CORPUS: &[&str] = &[
    "PROGRAM t
VAR n, k : INTEGER
VAR j : JOINTPOS
VAR s : STRING[10]
BEGIN
  n := 0
  CONDITION[1] NODISABLE:
    WHEN $TIMER[1] > 300 DO
      n := n + 1
  ENDCONDITION
  CONDITION[2]:
    WHEN AT START DO
      $DOUT[1] := ON
    WHEN AT END DO
      $DOUT[1] := OFF
  ENDCONDITION
  ENABLE CONDITION[1]
CYCLE
  j := {10, 20, 30, 0, 45, 0}
  MOVE TO j WITH CONDITION[2]
  MOVEFLY TO {1, 2, 3, 4, 5, 6} ADVANCE
  k := 7
  SELECT k MOD 3 OF
    CASE (1):
      s := 'one'
    ELSE:
      s := 'other'
  ENDSELECT
  DELAY 200
  WRITE (n, ' ', s, ' ', $CYCLE, NL)
  IF $CYCLE >= 2 THEN
    EXIT CYCLE
  ENDIF
END t
",
    "PROGRAM t
TYPE nd = NODEDEF
  $MAIN_POS
  $LIN_SPD
ENDNODEDEF
VAR a : ARRAY[4, 3] OF INTEGER
VAR i, j, s : INTEGER
VAR x : REAL
VAR pth : PATH OF nd
VAR p : POSITION
ROUTINE f(n : INTEGER) : INTEGER
BEGIN
  IF n <= 1 THEN
    RETURN (1)
  ENDIF
  RETURN (n * f(n - 1))
END f
BEGIN
  s := 0
  FOR i := 1 TO 4 DO
    FOR j := 1 TO 3 DO
      a[i, j] := i * 100 DIV j MOD 7
      s := s + a[i, j] SHL 2
    ENDFOR
  ENDFOR
  x := SQRT(s) / 3 + LN(s + 1) + ASIN(0.5)
  s := f(6) + ROUND(x)
  NODE_APP(pth, 3)
  FOR i := 1 TO 3 DO
    pth.NODE[i].$MAIN_POS := POS(100 * i, 20, 500, 0, 180, 0, '')
    pth.NODE[i].$LIN_SPD := 0.5
  ENDFOR
  MOVE LINEAR ALONG pth[1..3]
  p := POS(300, 0, 400, 0, 90, 0, '')
  MOVE TO p ADVANCE
  $DOUT[2] := ON
  DELAY 150
  PULSE $DOUT[3], 40
  WAIT FOR $TIMER[1] > 400
  WRITE (s, ' ', x, ' ', $DIN[1], NL)
END t
",
];

fn numbers(src: &str) -> Vec<(usize, usize)> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit()
            && (i == 0
                || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'))
        {
            let s = i;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i >= b.len() || !(b[i].is_ascii_alphabetic() || b[i] == b'.') {
                out.push((s, i));
            }
        } else {
            i += 1;
        }
    }
    out
}

proptest! {
    #![proptest_config(soave_testkit::fuzz::config())]

    #[test]
    fn mutated_programs_run_or_stop_with_a_runtime_error(
        which in 0usize..CORPUS.len(),
        at in any::<prop::sample::Index>(),
        to in prop::sample::select(vec!["0", "1", "2", "3", "5", "9", "33", "100", "4096", "4097", "65535", "1000000", "2147483647"]),
    ) {
        let base = CORPUS[which];
        let nums = numbers(base);
        let (s, e) = nums[at.index(nums.len())];
        let src = format!("{}{to}{}", &base[..s], &base[e..]);
        let checked = soave_pdl::check("t.pdl", &src, &soave_pdl::Options::default());
        if checked.has_errors() {
            return Ok(());
        }
        let opts = RunOptions { max_steps: 20_000, max_time: 1000.0, ..RunOptions::default() };
        let mut arm = run_support::TestArm::new();
        let r = soave_pdl::run(checked.program.as_ref().unwrap(), &mut arm, &opts);
        if let Some(d) = &r.error {
            prop_assert!(d.code.starts_with('R'), "{}", run_support::err_line(&r));
            prop_assert!(d.span.line >= 1 && d.span.line as usize <= src.lines().count());
        }
        prop_assert!(r.timeline.windows(2).all(|w| w[0].time <= w[1].time));
        prop_assert!(r.timeline.iter().all(|e| e.time.is_finite()));
    }
}

#[test]
fn the_corpus_runs_as_written() {
    let mut outputs = Vec::new();
    for src in CORPUS {
        let checked = soave_pdl::check("t.pdl", src, &soave_pdl::Options::default());
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        let mut arm = run_support::TestArm::new();
        let opts = RunOptions {
            cycles: 3,
            ..RunOptions::default()
        };
        let r = soave_pdl::run(checked.program.as_ref().unwrap(), &mut arm, &opts);
        assert!(r.completed(), "{}", run_support::err_line(&r));
        outputs.push((r.output, r.moves));
    }
    // Cycle 1: MOVE 0..1 s, the MOVEFLY queued at 1 s, DELAY to 1.2 s. The NODISABLE handler
    // counts every 10 ms instant where $TIMER[1] > 300: 0.31 … 1.20 s (90), and the checks
    // before each of the 6 statements after the MOVE and after the MOVEFLY's (zero-length)
    // wait, at 1.0 s (7): 97.
    assert_eq!(outputs[0].1, 6);
    let lines: Vec<&str> = outputs[0].0.lines().collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0], "97 one 1");
    assert!(
        lines[1].ends_with(" one 2") && lines[2].ends_with(" one 3"),
        "{lines:?}"
    );
    assert_eq!(outputs[1].1, 4);
}
