//! The `sea-sim model` commands, run as a user runs them: the built binary, its stdout, its
//! stderr and its exit status, checked against `sea_dynamics` called directly.

use crate::common::sea_sim;

use std::process::Output;

use approx::relative_eq;
use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{
    Elbow, Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TaskSpace, TwoLinkParams,
};
use serde_json::Value;

fn stdout(o: &Output) -> &str {
    std::str::from_utf8(&o.stdout).unwrap()
}

fn stderr(o: &Output) -> &str {
    std::str::from_utf8(&o.stderr).unwrap()
}

fn eval(args: &[&str]) -> Value {
    let mut all = vec!["model", "eval"];
    all.extend_from_slice(args);
    let out = sea_sim(&all);
    assert!(out.status.success(), "{all:?}: {}", stderr(&out));
    assert!(stderr(&out).is_empty(), "{}", stderr(&out));
    // Exactly one JSON value on stdout.
    let mut values = serde_json::Deserializer::from_str(stdout(&out)).into_iter::<Value>();
    let v = values.next().unwrap().unwrap();
    assert!(values.next().is_none(), "more than one JSON value");
    v
}

fn vector(v: &Value) -> Vector2<f64> {
    let a = v.as_array().expect("array");
    assert_eq!(a.len(), 2);
    Vector2::new(a[0].as_f64().unwrap(), a[1].as_f64().unwrap())
}

/// Reads a row-major nested array `[[a, b], [c, d]]` as `[[a, b], [c, d]]`.
fn matrix(v: &Value) -> Matrix2<f64> {
    let r = v.as_array().expect("rows");
    assert_eq!(r.len(), 2);
    let (r0, r1) = (vector(&r[0]), vector(&r[1]));
    Matrix2::new(r0[0], r0[1], r1[0], r1[1])
}

fn arm(dist: MassDistribution) -> PlanarTwoLink {
    PlanarTwoLink::new(TwoLinkParams {
        mass_distribution: dist,
        ..TwoLinkParams::PAPER
    })
    .unwrap()
}

/// JSON numbers are printed shortest-round-trip; allow an ulp or two for the parser.
fn same<T: approx::RelativeEq<Epsilon = f64>>(a: &T, b: &T) -> bool {
    relative_eq!(a, b, max_relative = 1e-15, epsilon = 1e-300)
}

#[test]
fn eval_prints_exactly_the_documented_keys() {
    let v = eval(&["--q", "0.3,1.1", "--qd", "-0.5,2"]);
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut expected = [
        "q", "qd", "M", "C", "G", "x", "J", "Jdot_qd", "Mx", "Cx", "Gx",
    ];
    expected.sort_unstable();
    assert_eq!(keys, expected);
}

#[test]
fn eval_values_equal_the_library() {
    let cases = [
        (["0.3,1.1", "-0.5,2"], MassDistribution::UniformRods),
        (["-2.0,-0.7", "1.5,0.25"], MassDistribution::UniformRods),
        (["0.3,1.1", "-0.5,2"], MassDistribution::DistalPointMasses),
    ];
    for ([qs, qds], dist) in cases {
        let mut args = vec!["--q", qs, "--qd", qds];
        if dist == MassDistribution::DistalPointMasses {
            args.push("--point-masses");
        }
        let v = eval(&args);
        let arm = arm(dist);
        let (q, qd) = (vector(&v["q"]), vector(&v["qd"]));
        let parse = |s: &str| {
            let p: Vec<f64> = s.split(',').map(|t| t.parse().unwrap()).collect();
            Vector2::new(p[0], p[1])
        };
        assert_eq!((q, qd), (parse(qs), parse(qds)));

        let joint = arm.dynamics(&q, &qd).unwrap();
        let branch = if q[1].sin() >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        };
        let task = TaskSpace::new(arm, branch).at_joint(&q, &qd).unwrap();
        assert!(same(&matrix(&v["M"]), &joint.inertia), "{args:?}");
        assert!(same(&matrix(&v["C"]), &joint.coriolis), "{args:?}");
        assert!(same(&vector(&v["G"]), &joint.gravity), "{args:?}");
        assert!(same(&vector(&v["x"]), &arm.forward(&q)));
        assert!(same(&matrix(&v["J"]), &arm.jacobian(&q)));
        assert!(same(
            &vector(&v["Jdot_qd"]),
            &(arm.jacobian_dot(&q, &qd) * qd)
        ));
        assert!(same(&matrix(&v["Mx"]), &task.terms.inertia));
        assert!(same(&matrix(&v["Cx"]), &task.terms.coriolis));
        assert!(same(&vector(&v["Gx"]), &task.terms.gravity));
    }
}

/// `J` is not symmetric, so it shows the layout: row 0 is ∂x/∂q, row 1 is ∂y/∂q. At
/// q = (0, π/2): x = l1 cos q1 + l2 cos(q1 + q2), so J = [[−l2, −l2], [l1, 0]] = [[−1.24,
/// −1.24], [1.4, 0]]. `C` at q̇ = (1, 0) is [[0, −h], [h, 0]] with h = m2 l1 lc2 = 0.7378.
#[test]
fn matrices_are_row_major() {
    let v = eval(&["--q", "0,1.5707963267948966", "--qd", "1,0"]);
    let j = &v["J"];
    let entry = |m: &Value, r: usize, c: usize| m[r][c].as_f64().unwrap();
    assert!((entry(j, 0, 0) + 1.24).abs() < 1e-12);
    assert!((entry(j, 0, 1) + 1.24).abs() < 1e-12);
    assert!((entry(j, 1, 0) - 1.4).abs() < 1e-12);
    assert!(entry(j, 1, 1).abs() < 1e-12);
    let c = &v["C"];
    assert!((entry(c, 0, 1) + 0.7378).abs() < 1e-12, "{c}");
    assert!((entry(c, 1, 0) - 0.7378).abs() < 1e-12, "{c}");
}

/// Point masses: `M11 = m1 l1² + m2 (l1² + l2² + 2 l1 l2 cos q2)` (q2 = 0 itself is singular in
/// task space, which `eval` also prints, hence q2 = 0.1).
#[test]
fn point_masses_flag_switches_the_distribution() {
    let rods = eval(&["--q", "0,0.5", "--qd", "0,0"]);
    let points = eval(&[
        "--q",
        "0,0.5",
        "--qd",
        "0,0",
        "--point-masses",
        "--preset",
        "paper",
    ]);
    assert_ne!(rods["M"], points["M"]);
    let bent = eval(&["--q", "0,0.1", "--qd", "0,0", "--point-masses"]);
    let m11 = bent["M"][0][0].as_f64().unwrap();
    // m1 l1² = 3.92, l1² + l2² = 3.4976, l1 l2 = 1.736.
    let expected = 3.92 + 0.85 * (3.4976 + 2.0 * 1.736 * 0.1f64.cos());
    assert!((m11 - expected).abs() < 1e-12, "{m11} vs {expected}");
}

#[test]
fn negative_values_are_accepted() {
    let a = eval(&["--q", "-0.5,-1.2", "--qd", "-1,-2"]);
    let b = eval(&["--q=-0.5,-1.2", "--qd=-1,-2"]);
    assert_eq!(a, b);
    assert_eq!(vector(&a["q"]), Vector2::new(-0.5, -1.2));
}

fn assert_usage_error(args: &[&str], mention: &str) {
    let out = sea_sim(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(stdout(&out).is_empty());
    let err = stderr(&out);
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains(mention), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_arguments_are_usage_errors() {
    let eval = |q: &'static str| ["model", "eval", "--q", q, "--qd", "0,0"];
    assert_usage_error(&eval("1"), "expected two comma-separated numbers");
    assert_usage_error(&eval("1,2,3"), "got 3 values");
    assert_usage_error(&eval("a,b"), "`a` is not a number");
    assert_usage_error(&eval("0.1,inf"), "not finite");
    assert_usage_error(&eval("0.1,NaN"), "not finite");
    assert_usage_error(&["model", "eval", "--q", "0.3,1"], "--qd");
    assert_usage_error(&["model", "urdf", "--preset", "ur5"], "ur5");
    assert_usage_error(&["model", "frobnicate"], "frobnicate");
}

/// A singular posture is the model's typed error, as the single line `error: <text>`.
#[test]
fn singular_configuration_is_one_line_with_the_typed_error() {
    for q in ["0.3,0", "0.3,3.141592653589793", "1,1e-5"] {
        let out = sea_sim(&["model", "eval", "--q", q, "--qd", "1,1"]);
        assert_eq!(out.status.code(), Some(1), "{q}");
        assert!(stdout(&out).is_empty());
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{err}");
        let arm = PlanarTwoLink::paper();
        let qv: Vec<f64> = q.split(',').map(|t| t.parse().unwrap()).collect();
        let expected = TaskSpace::new(arm, Elbow::Positive)
            .at_joint(&Vector2::new(qv[0], qv[1]), &Vector2::new(1.0, 1.0))
            .unwrap_err();
        assert_eq!(err.trim_end(), format!("error: {expected}"));
    }
}

#[test]
fn urdf_is_the_library_document() {
    for (flag, dist) in [
        (None, MassDistribution::UniformRods),
        (Some("--point-masses"), MassDistribution::DistalPointMasses),
    ] {
        let mut args = vec!["model", "urdf", "--preset", "paper"];
        args.extend(flag);
        let out = sea_sim(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(
            stdout(&out),
            sea_dynamics::urdf::to_urdf(&arm(dist), "planar_two_link")
        );
    }
}
