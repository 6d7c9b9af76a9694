//! The input contract of soave-robot (docs/contract.md), fuzzed with proptest: joint vectors,
//! poses, options, torque limits and URDF text drawn with NaN, ±inf, subnormals, 1e±300, zeros
//! and wrong lengths, given to forward kinematics, the Jacobian and its rates, the mass matrix,
//! RNEA, every inverse kinematics solver, dynamic scaling and the URDF reader. For any input:
//!
//! - no panic (proptest reports one as a failure, with the shrunk input);
//! - `Ok` only with finite numbers (a manipulability's condition number is infinite exactly at
//!   a singularity, as documented);
//! - `Err` only with an error that names what it refuses (the parameter, the URDF element or
//!   line, the joint).
//!
//! Cases per target: `SOAVE_FUZZ` (default 256, the CI size); a long run is
//! `SOAVE_FUZZ=100000 cargo test --release -p soave-robot --test fuzz_robot`.

use nalgebra::{Matrix3, Rotation3, Translation3};
use proptest::prelude::*;
use soave_robot::*;
use soave_testkit::fuzz::{config, wild};
use soave_traj::{MultiPlan, PiecewisePolynomial, Plan};
use std::sync::OnceLock;

/// A two-link URDF whose numbers are placeholders `{0}`..`{22}` (the defaults in `DEFAULTS`).
const TEMPLATE: &str = r#"<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="{0} 0 0" rpy="0 {1} 0"/><mass value="{2}"/>
      <inertia ixx="{3}" ixy="0" ixz="{4}" iyy="{5}" iyz="0" izz="{6}"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.25 0 0" rpy="0 0 0"/><mass value="{7}"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="{8}" iyz="0" izz="0.05"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 {9} 0.1" rpy="{10} 0 0"/><axis xyz="0 {11} 1"/>
    <limit lower="{12}" upper="{13}" effort="{14}" velocity="{15}"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/><origin xyz="{16} 0 0"/><axis xyz="{17} 0 0"/>
    <limit lower="{18}" upper="{19}" effort="5" velocity="{20}"/>
    <dynamics damping="{21}" friction="{22}"/>
  </joint>
  <joint name="fix" type="fixed">
    <parent link="l2"/><child link="tool"/><origin xyz="0.5 0 0"/>
  </joint>
</robot>"#;

const DEFAULTS: [&str; 23] = [
    "0.5", "0", "2", "0.01", "0", "0.2", "0.2", "1", "0.05", "0", "0", "0", "-3", "3", "50", "2",
    "1", "1", "-0.2", "0.3", "0.5", "0.1", "0.2",
];

/// The models every target draws from: the PUMA 560 (spherical-wrist solver), the UR5e (its
/// own solver), a DH arm with a prismatic joint (numeric only) and the URDF template.
fn models() -> &'static [Model] {
    static MODELS: OnceLock<Vec<Model>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let rows = [
            DhRow::revolute(0.0, std::f64::consts::FRAC_PI_2, 0.3, 0.0).with_limits(-3.0, 3.0),
            DhRow::prismatic(0.4, 0.0, 0.0, 0.1).with_limits(0.0, 0.5),
            DhRow::revolute(0.2, 0.0, 0.0, 0.0).with_limits(-2.0, 2.0),
        ];
        vec![
            puma560().unwrap(),
            ur5e().unwrap(),
            Model::from_dh("rpr", &rows, DhConvention::Standard).unwrap(),
            Model::from_urdf_str(&fill(&DEFAULTS.map(String::from)), None).unwrap(),
        ]
    })
}

fn fill(values: &[String; 23]) -> String {
    let mut text = TEMPLATE.to_string();
    for (i, v) in values.iter().enumerate() {
        text = text.replace(&format!("{{{i}}}"), v);
    }
    text
}

/// Joint vectors of any length up to 8 (the models have 2, 3 or 6 joints).
fn joints() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        2 => prop::collection::vec(wild(), 0..9),
        3 => (2usize..7).prop_flat_map(|n| prop::collection::vec(-4.0..4.0f64, n)),
    ]
}

/// Poses: wild translations and rotation matrices (not always rotations), or rotations from
/// wild angles, or near-reachable ones.
fn pose() -> impl Strategy<Value = Transform> {
    let t = prop_oneof![
        (wild(), wild(), wild()),
        (-1.0..1.0f64, -1.0..1.0f64, -0.5..1.0f64),
    ];
    let r = prop_oneof![
        prop::collection::vec(wild(), 9)
            .prop_map(|m| { Rotation3::from_matrix_unchecked(Matrix3::from_column_slice(&m)) }),
        (wild(), wild(), wild()).prop_map(|(a, b, c)| Rotation3::from_euler_angles(a, b, c)),
        (-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64)
            .prop_map(|(a, b, c)| Rotation3::from_euler_angles(a, b, c)),
    ];
    (t, r).prop_map(|((x, y, z), r)| Transform::from_parts(Translation3::new(x, y, z), r))
}

/// That `e` names what it refuses.
fn named(e: &Error) -> std::result::Result<(), TestCaseError> {
    let text = e.to_string();
    let what: String = match e {
        Error::InvalidParameter { name, .. }
        | Error::InvalidInput { name, .. }
        | Error::Infeasible { name, .. } => {
            prop_assert!(text.contains(name.as_str()), "{text}");
            name.clone()
        }
        // What is wrong in the document (a missing field or element, bad XML), with its
        // place where the reader knows it.
        Error::Urdf { message, .. } => message.clone(),
        Error::UnknownJointType { joint, kind, .. } => format!("{joint} {kind}"),
        Error::NotSerial { message } => message.clone(),
        Error::Unreachable { reason } => reason.clone(),
        Error::JointLimit { name, .. } => name.clone(),
        Error::NoConvergence { message } => message.clone(),
        Error::Singular { context, .. } => context.clone(),
        Error::Trajectory(inner) => {
            let t = inner.to_string();
            prop_assert!(
                t.starts_with("invalid ") || t.starts_with("infeasible "),
                "{t}"
            );
            t
        }
        other => return Err(TestCaseError::fail(format!("an unknown error: {other}"))),
    };
    prop_assert!(
        !what.trim().is_empty(),
        "an error that names nothing: {text}"
    );
    Ok(())
}

fn finite(what: &str, values: &[f64]) -> std::result::Result<(), TestCaseError> {
    prop_assert!(
        values.iter().all(|x| x.is_finite()),
        "{what} not finite: {values:?}"
    );
    Ok(())
}

fn finite_pose(what: &str, t: &Transform) -> std::result::Result<(), TestCaseError> {
    finite(what, t.translation.vector.as_slice())?;
    finite(what, t.rotation.matrix().as_slice())
}

/// Checks a result: `Ok` values through `check`, errors through [`named`].
fn either<T>(
    r: std::result::Result<T, Error>,
    check: impl FnOnce(T) -> std::result::Result<(), TestCaseError>,
) -> std::result::Result<(), TestCaseError> {
    match r {
        Ok(v) => check(v),
        Err(e) => named(&e),
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn kinematics(m in 0usize..4, q in joints(), qd in joints(),
                  tw in prop::array::uniform6(wild()), twd in prop::array::uniform6(wild())) {
        let model = &models()[m];
        let mut data = model.data();
        either(forward_kinematics(model, &mut data, &q), |t| finite_pose("fk", &t))?;
        either(tool_pose(model, &q), |t| finite_pose("tool_pose", &t))?;
        either(jacobian(model, &mut data, &q), |j| finite("jacobian", j.as_slice()))?;
        either(jacobian_dot_times_qd(model, &mut data, &q, &qd), |a| finite("jdot qd", &a))?;
        either(mass_matrix(model, &mut data, &q), |mm| finite("mass matrix", mm.as_slice()))?;
        either(manipulability(model, &mut data, &q), |w| {
            finite("manipulability", &[w.yoshikawa, w.min_singular_value])?;
            prop_assert!(w.condition >= 1.0, "{w:?}");
            Ok(())
        })?;
        either(joint_rates(model, &mut data, &q, &tw, &twd), |(a, b)| {
            finite("qd", &a)?;
            finite("qdd", &b)
        })?;
        either(model.check_limits(&q), |()| Ok(()))?;
        either(configuration_of(model, &q), |_| Ok(()))?;
    }

    #[test]
    fn dynamics(m in 0usize..4, q in joints(), qd in joints(), qdd in joints(),
                g in prop::array::uniform3(wild()), terms in any::<(bool, bool, bool)>(),
                rows in 0usize..4) {
        let mut model = models()[m].clone();
        let terms = Terms { gravity: terms.0, friction: terms.1, armature: terms.2 };
        match model.set_gravity(nalgebra::Vector3::from(g)) {
            Ok(()) => {}
            Err(e) => named(&e)?,
        }
        let mut data = model.data();
        either(rnea(&model, &mut data, &q, &qd, &qdd).map(<[f64]>::to_vec), |t| {
            finite("rnea", &t)
        })?;
        either(rnea_with(&model, &mut data, &q, &qd, &qdd, terms).map(<[f64]>::to_vec), |t| {
            finite("rnea_with", &t)
        })?;
        either(gravity_torques(&model, &mut data, &q).map(<[f64]>::to_vec), |t| {
            finite("gravity_torques", &t)
        })?;
        // Several samples: the vectors repeated `rows` times (lengths that may not divide).
        let rep = |v: &[f64]| v.repeat(rows);
        either(torques_along(&model, &rep(&q), &rep(&qd), &rep(&qdd), terms), |t| {
            finite("torques_along", &t)
        })?;
    }

    #[test]
    fn inverse_kinematics(m in 0usize..4, target in pose(), reference in joints(),
                          flags in any::<(bool, bool, bool)>(),
                          turns in prop::array::uniform6(-3i32..4),
                          tol in prop_oneof![3 => Just(1e-10), 1 => wild()],
                          iterations in 0usize..40, restarts in 0usize..3, seed in any::<u64>(),
                          from_fk in any::<bool>(), q in joints()) {
        let model = &models()[m];
        // Half the time a pose the arm reaches (from a drawn q, when that is valid).
        let target = match (from_fk, tool_pose(model, &q)) {
            (true, Ok(t)) => t,
            _ => target,
        };
        either(ik_all(model, &target), |sols| {
            for s in sols.as_slice() {
                finite("ik_all", &s.q)?;
            }
            Ok(())
        })?;
        let config = Configuration { turns, ..Configuration::flags(flags.0, flags.1, flags.2) };
        either(ik_config(model, &target, &config), |q| finite("ik_config", &q))?;
        either(ik_nearest(model, &target, &reference), |q| finite("ik_nearest", &q))?;
        let options = NumericOptions {
            position_tolerance: tol,
            rotation_tolerance: tol,
            max_iterations: iterations,
            restarts,
            seed,
        };
        let initial = (!reference.is_empty()).then_some(reference.as_slice());
        either(ik_numeric(model, &target, initial, &options), |s| {
            finite("ik_numeric", &s.q)?;
            finite("ik_numeric errors", &[s.position_error, s.rotation_error])?;
            prop_assert!(s.position_error <= tol && s.rotation_error <= tol, "{s:?}");
            Ok(())
        })?;
    }

    #[test]
    fn urdf_numbers(picks in prop::collection::vec((0usize..23, wild()), 0..4),
                    tip in prop_oneof![Just(None), Just(Some("tool")), Just(Some("l1")),
                                       Just(Some("nowhere"))],
                    q in joints()) {
        let mut values = DEFAULTS.map(String::from);
        for (i, v) in &picks {
            values[*i] = format!("{v}");
        }
        either(Model::from_urdf_str(&fill(&values), tip), |model| {
            let mut data = model.data();
            let zeros = vec![0.0; model.dof()];
            either(forward_kinematics(&model, &mut data, &zeros), |t| finite_pose("fk", &t))?;
            either(mass_matrix(&model, &mut data, &zeros), |mm| finite("M", mm.as_slice()))?;
            either(rnea(&model, &mut data, &q, &q, &q).map(<[f64]>::to_vec), |t| {
                finite("rnea", &t)
            })
        })?;
    }

    #[test]
    fn urdf_mutations(edits in prop::collection::vec(
                          (0usize..1200, 0usize..12, prop::sample::select(vec![
                              "", "nan", "inf", "-inf", "1e309", "-0", "1e-320", "<", ">", "\"",
                              "/>", "<joint name=\"x\" type=\"floating\">", "</link>", "<link",
                              "type=\"planar\"", "xyz=\"1 2\"", "rpy=\"a b c\"", "&amp;", "&bad;",
                              "<!--", "\u{e9}", "<robot>", "parent", "child link=\"l1\""])),
                          1..5)) {
        // Byte edits of the template with its defaults: deletions, insertions, replacements,
        // on character boundaries (the template is ASCII, the tokens mostly).
        let mut text = fill(&DEFAULTS.map(String::from));
        for (at, len, token) in &edits {
            let at = (*at).min(text.len());
            let end = (at + len).min(text.len());
            if text.is_char_boundary(at) && text.is_char_boundary(end) {
                text.replace_range(at..end, token);
            }
        }
        either(Model::from_urdf_str(&text, None), |model| {
            let mut data = model.data();
            let zeros = vec![0.0; model.dof()];
            either(forward_kinematics(&model, &mut data, &zeros), |t| finite_pose("fk", &t))?;
            either(mass_matrix(&model, &mut data, &zeros), |mm| finite("M", mm.as_slice()))
        })?;
    }

    #[test]
    fn scaling(m in 0usize..4, h in prop::collection::vec(wild(), 6),
               duration in prop_oneof![3 => 0.05..5.0f64, 1 => wild()],
               limits in prop::collection::vec(prop_oneof![3 => 1.0..500.0f64, 1 => wild()], 0..7),
               period in prop_oneof![3 => 1e-3..0.1f64, 1 => wild()],
               min_intervals in prop_oneof![3 => 0usize..400, 1 => Just(usize::MAX),
                                            1 => Just(1usize << 40)],
               refine_steps in prop_oneof![3 => 0usize..60, 1 => Just(usize::MAX)],
               r in wild()) {
        let model = &models()[m];
        let n = model.dof();
        // Quintic rest-to-rest moves of displacement h[i] over `duration`; a plan that the
        // traj layer refuses is not this target's business.
        let axes: std::result::Result<Vec<Plan>, _> = (0..n)
            .map(|i| {
                let (hi, t) = (h[i % h.len()], duration);
                let c = vec![0.0, 0.0, 0.0, 10.0 * hi / t.powi(3), -15.0 * hi / t.powi(4),
                             6.0 * hi / t.powi(5)];
                PiecewisePolynomial::new(vec![0.0, t], 6, c).map(Plan::Piecewise)
            })
            .collect();
        let Ok(axes) = axes else { return Ok(()) };
        let Ok(plan) = MultiPlan::new(axes, None) else { return Ok(()) };
        // A grid of more than 1e5 points is legal but slow; the fuzz leaves it out (the
        // refusal of one beyond MAX_SAMPLES is cheap and stays in).
        let points = duration / period;
        if points > 1e5 && points < soave_traj::MAX_SAMPLES as f64 {
            return Ok(());
        }
        let options = ScalingOptions { period, min_intervals, refine_steps };
        either(dynamic_scaling(model, &plan, &limits, &options), |s| {
            prop_assert!(s.factor.is_finite() && s.factor >= 1.0, "{}", s.factor);
            finite("ratios before", &s.ratios_before)?;
            finite("ratios after", &s.ratios_after)?;
            prop_assert!(s.trajectory.duration().is_finite());
            Ok(())
        })?;
        either(stretch(&plan, r), |p| {
            prop_assert!(p.duration().is_finite() && p.start_time().is_finite());
            Ok(())
        })?;
    }
}

fn named_as(e: &Error, want: &str, v: f64) -> bool {
    matches!(e, Error::InvalidParameter { name, value, .. } if name == want && *value == v)
}

/// What the fuzz found, as fixed cases: results beyond f64 are errors naming the largest
/// input, and scaling options that asked for memory beyond reach or a hang are refused.
#[test]
fn fuzz_regressions_overflow_and_scaling_options() {
    let [_, _, _, two] = models() else {
        panic!("four models")
    };
    // A prismatic joint at 1e300 m: the pose is finite, but the mass matrix (m r^2) and the
    // torque that accelerates joint 0 (r x m (qdd r)) overflow.
    let q = [0.1, 1e300];
    let mut data = two.data();
    forward_kinematics(two, &mut data, &q).unwrap();
    for e in [
        mass_matrix(two, &mut data, &q).map(|_| ()).unwrap_err(),
        rnea(two, &mut data, &q, &[0.0; 2], &[1.0, 0.0])
            .map(|_| ())
            .unwrap_err(),
    ] {
        assert!(named_as(&e, "q[1]", 1e300), "{e}");
    }
    // Gravity of f64::MAX: the torques overflow at any q.
    let mut heavy = two.clone();
    heavy
        .set_gravity(nalgebra::Vector3::new(0.0, f64::MAX, 0.0))
        .unwrap();
    let mut data = heavy.data();
    let e = gravity_torques(&heavy, &mut data, &[0.0, 0.0])
        .map(|_| ())
        .unwrap_err();
    assert!(named_as(&e, "gravity[1]", f64::MAX), "{e}");
    // Scaling options.
    let axes = (0..2)
        .map(|_| {
            Plan::Piecewise(PiecewisePolynomial::new(vec![0.0, 1.0], 2, vec![0.0, 0.1]).unwrap())
        })
        .collect();
    let plan = MultiPlan::new(axes, None).unwrap();
    let base = ScalingOptions::default();
    for (options, name) in [
        (
            ScalingOptions {
                min_intervals: usize::MAX,
                ..base
            },
            "min_intervals",
        ),
        (
            ScalingOptions {
                refine_steps: usize::MAX,
                ..base
            },
            "refine_steps",
        ),
    ] {
        let e = dynamic_scaling(two, &plan, &[50.0, 5.0], &options).unwrap_err();
        assert!(
            e.to_string().starts_with(&format!("invalid {name} = ")),
            "{e}"
        );
    }
    assert!(dynamic_scaling(two, &plan, &[50.0, 5.0], &base).is_ok());
}
