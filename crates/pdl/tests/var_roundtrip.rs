//! Issue 10's round trip of the variable file: load a `.var`/`.lsv` file, write it back with
//! `lsv::write`, compare.
//!
//! The decision (docs/pdl2.md, "Variable files"): `lsv::write` gives one canonical layout (the
//! name in a column of 14, the tag in one of 5, numbers in their shortest exact form, `*******`
//! for a missing value). A file in that layout comes back byte for byte; any other layout the
//! reader accepts comes back with the same entries, values and header (equal parse), and
//! writing that again changes nothing.

use soave_pdl::lsv::{self, PosValue, Tag, Value, VarFile};
use soave_pdl::{check_with_vars, Options};
use std::path::PathBuf;

fn repo_file(rel: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn without_lines(mut f: VarFile) -> VarFile {
    for e in &mut f.entries {
        e.line = 0;
    }
    f
}

fn load(text: &str) -> VarFile {
    let (f, d) = lsv::parse(text);
    assert!(d.is_empty(), "{d:?}");
    f
}

#[test]
fn pezzo_lsv_comes_back_byte_for_byte() {
    let text = repo_file("../../examples/pezzo.lsv");
    let f = load(&text);
    assert_eq!(f.header.len(), 2);
    let names: Vec<&str> = f.entries.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["riposo", "trasp", "tavola", "scarto"]);
    assert_eq!(
        f.entries[0].value,
        Value::Pos(PosValue {
            xyzaer: [346.624, -150.05, 971.45, -180.0, 57.296, -180.0],
            cnfg: String::new()
        })
    );
    assert_eq!(lsv::write(&f), text);
}

const EVERY_PROGRAM: &str = "PROGRAM every
VAR
  count, low, none_int : INTEGER
  speed, third, whole, none_real : REAL
  flag, shut, none_bool : BOOLEAN
  label, empty, none_str : STRING[20]
  riposo, scarto, a_rather_long_name : POSITION
  home, far : JOINTPOS
  xp, xq : XTNDPOS
BEGIN
  count := low + none_int
  speed := third + whole + none_real
  flag := shut AND none_bool
  label := STR_CAT(empty, none_str)
  MOVE TO riposo
  MOVE TO scarto
  MOVE TO a_rather_long_name
  MOVE TO home
  MOVE TO far
  xp.POS := riposo
  xq.POS := riposo
END every
";

#[test]
fn a_file_with_every_tag_comes_back_byte_for_byte() {
    let text = repo_file("tests/data/every_tag.var");
    let f = load(&text);
    // Every tag, each also without a value.
    for tag in [
        Tag::Int,
        Tag::Rea,
        Tag::Boo,
        Tag::Str,
        Tag::Pos,
        Tag::Jntp,
        Tag::Xtnd,
    ] {
        let of_tag: Vec<_> = f.entries.iter().filter(|e| e.tag == tag).collect();
        assert!(
            of_tag.iter().any(|e| e.value != Value::Uninit),
            "{tag:?} with a value"
        );
        assert!(
            of_tag.iter().any(|e| e.value == Value::Uninit),
            "{tag:?} without"
        );
    }
    assert_eq!(lsv::write(&f), text);

    // The values, as the program sees them.
    let (checked, bindings, diags) =
        check_with_vars("every.pdl", EVERY_PROGRAM, &text, &[6], &Options::default());
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    assert!(diags.is_empty(), "{diags:?}");
    let prog = checked.program.unwrap();
    assert_eq!(bindings.len(), f.entries.len());
    let get = |name: &str| {
        bindings
            .iter()
            .find(|b| prog.vars[b.var].name.text == name)
            .map(|b| b.value.clone())
            .unwrap_or_else(|| panic!("no binding for {name}"))
    };
    assert_eq!(get("low"), Value::Int(i64::from(i32::MIN)));
    assert_eq!(get("third"), Value::Real(1.0 / 3.0));
    assert_eq!(get("whole"), Value::Real(3.0));
    assert_eq!(get("shut"), Value::Bool(false));
    assert_eq!(get("label"), Value::Str("it's here".into()));
    assert_eq!(get("empty"), Value::Str(String::new()));
    assert_eq!(
        get("home"),
        Value::Jnt(vec![0.0, -10.0, 90.0, 0.0, 45.5, -0.25])
    );
    assert_eq!(
        get("xp"),
        Value::Xtnd(
            PosValue {
                xyzaer: [0.0; 6],
                cnfg: String::new()
            },
            vec![250.0]
        )
    );
    assert_eq!(
        get("a_rather_long_name"),
        Value::Pos(PosValue {
            xyzaer: [-0.001, 2.0, 300.5, -180.0, 57.296, 180.0],
            cnfg: "S E W T1:-1".into()
        })
    );
    for name in [
        "none_int",
        "none_real",
        "none_bool",
        "none_str",
        "scarto",
        "far",
        "xq",
    ] {
        assert_eq!(get(name), Value::Uninit, "{name}");
    }
}

/// The spec's example as a controller might list it: padded numbers, lower-case and mixed-case
/// tags and keys, tabs, a short name column.
const HAND_WRITTEN: &str = "CELL.VAR
  16-DEC-26 10:00:00
riposo POS Priv
\tX:1106.554 Y:-56.209 Z:1276.414 A:14.427 E:90.000 R:-157.715
\tcnfg: 'S E T1:0'
home          jntp Arm:1 AX: 6 Priv
  1: 0.0 2: -10.0 3: 90.0 4: 0.0 5: 45.0 6: 0.0
xp            XTND Arm: 1 Ax: 1 Priv
  x:0 y:0 z:0 a:0 e:0 r:0 1:250.0
  CNFG: ''
count         int  Priv 5
speed         REA  Priv 0.50
flag          BOO  Priv ON
label         STR  Priv 'abc'
unset         INT  Priv
scarto        POS  Priv
  *******
";

#[test]
fn another_layout_comes_back_with_equal_entries() {
    let f = load(HAND_WRITTEN);
    assert_eq!(f.entries.len(), 9);
    let text = lsv::write(&f);
    assert_ne!(text, HAND_WRITTEN, "the layout is normalised");
    let g = load(&text);
    assert_eq!(without_lines(g.clone()), without_lines(f));
    // Written again: the same text (the canonical layout is a fixed point).
    assert_eq!(lsv::write(&g), text);
    // What normalising does, line by line.
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "CELL.VAR");
    assert_eq!(lines[2], "riposo        POS  Priv");
    assert_eq!(
        lines[3],
        "  X:1106.554 Y:-56.209 Z:1276.414 A:14.427 E:90 R:-157.715"
    );
    assert_eq!(lines[4], "  CNFG: 'S E T1:0'");
    assert_eq!(lines[5], "home          JNTP Arm: 1 Ax: 6 Priv");
    assert_eq!(lines[6], "  1: 0 2: -10 3: 90 4: 0 5: 45 6: 0");
    assert_eq!(lines[8], "  X:0 Y:0 Z:0 A:0 E:0 R:0 1: 250");
    assert_eq!(lines[10], "count         INT  Priv 5");
    assert_eq!(lines[11], "speed         REA  Priv 0.5");
    assert_eq!(lines[12], "flag          BOO  Priv TRUE");
    assert_eq!(lines[14], "unset         INT  Priv *******");
    assert_eq!(lines[15..], ["scarto        POS  Priv", "  *******"]);
}
