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
