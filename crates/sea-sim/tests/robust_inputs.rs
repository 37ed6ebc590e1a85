//! Absurd inputs fail fast with a message in the user's words, the exit status tells the
//! truth, and nothing the user had is changed.

use std::fs;
use std::path::Path;
use std::process::Output;

use crate::common::sea_sim;
use sea_sim::scenario::PAPER_TOML;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `scenario` (the paper's TOML with `edits` applied) for `variant` into `dir/out`.
fn run_edited(dir: &Path, edits: &[(&str, &str)], variant: &str) -> Output {
    let mut text = PAPER_TOML.to_owned();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let file = dir.join("s.toml");
    fs::write(&file, &text).unwrap();
    let o = sea_sim(&[
        "run",
        file.to_str().unwrap(),
        "--variant",
        variant,
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(
        fs::read_to_string(&file).unwrap(),
        text,
        "the input is unchanged"
    );
    o
}

/// A refused run: exit 1, a message containing every one of `words`, no output folder.
fn assert_refused(dir: &Path, o: &Output, words: &[&str]) {
    assert_eq!(o.status.code(), Some(1), "{}", stderr(o));
    let err = stderr(o);
    for w in words {
        assert!(err.contains(w), "`{w}` missing from: {err}");
    }
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!dir.join("out").exists());
}

#[test]
fn absurd_sizes_are_refused_before_anything_is_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = run_edited(
        d,
        &[("duration = 40.0", "duration = 1e9")],
        "nn-consistent-sea",
    );
    assert_refused(
        d,
        &o,
        &[
            "simulation.duration",
            "1.000e12",
            "limit of",
            "limits.samples",
        ],
    );
    let o = run_edited(
        d,
        &[("control_rate = 1000.0", "control_rate = 1e12")],
        "nn-consistent-sea",
    );
    assert_refused(d, &o, &["control samples", "control_rate", "limit of"]);
    // The limit is documented and can be raised on purpose (and lowered, as here).
    let o = run_edited(
        d,
        &[
            ("duration = 40.0", "duration = 0.05"),
            (
                "[overrides.nn-consistent-sea.nn]",
                "[limits]\nsamples = 10\n\n[overrides.nn-consistent-sea.nn]",
            ),
        ],
        "model-consistent-rigid",
    );
    assert_refused(d, &o, &["control samples", "is 50", "limit of 10"]);
    let o = run_edited(
        d,
        &[("substeps = 10", "substeps = 0")],
        "model-consistent-rigid",
    );
    assert_refused(
        d,
        &o,
        &["simulation.integrator.substeps", "at least 1, got 0"],
    );
    assert!(!stderr(&o).contains("`dt`"), "{}", stderr(&o));
    let o = sea_sim(&[
        "run",
        "--duration",
        "1e9",
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    assert_refused(d, &o, &["--duration", "limit of"]);
    let csv = d.join("sweep.csv");
    let o = sea_sim(&[
        "sweep",
        "--monte-carlo",
        "1000000000",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_refused(
        d,
        &o,
        &[
            "--monte-carlo",
            "1000000000 draws",
            "limit of 100000",
            "--max-runs",
        ],
    );
    assert!(!csv.exists());
}

#[test]
fn open_loop_runs_refuse_absurd_steps() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let simulate = |torques: &str, dt: &str| {
        let file = d.join("u.csv");
        fs::write(&file, torques).unwrap();
        sea_sim(&[
            "simulate",
            "--plant",
            "paper",
            "--torques",
            file.to_str().unwrap(),
            "--q0",
            "-0.5,1.2",
            "--dt",
            dt,
            "--out",
            d.join("out").to_str().unwrap(),
        ])
    };
    let o = simulate("t,u1,u2\n0,0,0\n1e9,0,0\n", "1e-4");
    assert_refused(d, &o, &["--dt", "1.000e13", "limit of", "--max-substeps"]);
    let o = simulate("t,u1,u2\n0,0,0\n0.1,0,0\n", "1e-300");
    assert_refused(d, &o, &["--dt", "1e-300", "limit of"]);
    // A step RK4 cannot take on this plant: refused, instead of q = 7.7e54 rad.
    let o = simulate("t,u1,u2\n0,0,0\n0.1,0,0\n", "1e9");
    assert_refused(
        d,
        &o,
        &["--dt", "too long for this plant", "stable only for dt <="],
    );
    // A step it can take runs.
    let o = simulate("t,u1,u2\n0,0,0\n0.1,0,0\n", "0.01");
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn hopeless_scenarios_are_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let v = "model-consistent-rigid";
    let o = run_edited(d, &[("start = [0.85, 0.1]", "start = [0.85, 0.5]")], v);
    assert_refused(d, &o, &["`start`", "inside the wall"]);
    // At full reach (l1 + l2 = 2.64 m) the arm is singular.
    let o = run_edited(d, &[("start = [0.85, 0.1]", "start = [2.635, 0.0]")], v);
    assert_refused(d, &o, &["`start`", "singular"]);
    let o = run_edited(
        d,
        &[(
            "{ wave = \"cos\", amplitude = 1.0, frequency = 1.0 }",
            "{ wave = \"cos\", amplitude = 3.0, frequency = 1.0 }",
        )],
        v,
    );
    assert_refused(
        d,
        &o,
        &["`trajectory`", "desired path", "from the shoulder"],
    );
    let o = run_edited(d, &[("duration = 40.0", "duration = 0.0")], v);
    assert_refused(
        d,
        &o,
        &["simulation.duration", "shorter than one control period"],
    );
}

#[test]
fn a_failed_run_fails_the_command_unless_the_scenario_expects_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let huge = [
        ("duration = 40.0", "duration = 0.2"),
        ("k1 = 30.0", "k1 = 1e300"),
    ];
    let o = run_edited(d, &huge, "model-consistent-sea");
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 of 1 run failed"), "{}", stderr(&o));
    // The outputs are complete all the same, and say what failed.
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(d.join("out/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["variants"][0]["stable"], false);
    assert_eq!(summary["variants"][0]["expected_failure"], false);
    // Marked as expected: exit 0, and the table says so.
    let mut marked = huge.to_vec();
    marked.push((
        "[overrides.nn-consistent-sea.nn]",
        "[overrides.model-consistent-sea]\nexpected_failure = true\n\n[overrides.nn-consistent-sea.nn]",
    ));
    let o = run_edited(d, &marked, "model-consistent-sea");
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("no (expected)"), "{table}");
}

#[test]
fn model_eval_refuses_what_it_cannot_evaluate() {
    let o = sea_sim(&["model", "eval", "--q", "0.5,1.2", "--qd", "1e200,1e200"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty(), "no JSON with nulls");
    assert!(stderr(&o).contains("overflow"), "{}", stderr(&o));
    let o = sea_sim(&["model", "eval", "--q", "1e20,1.2", "--qd", "0,0"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("too large an angle") && !err.contains("singular"),
        "{err}"
    );
}

#[test]
fn messages_speak_the_users_words() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A missing torques file is named once.
    let missing = d.join("nope.csv");
    let o = sea_sim(&[
        "simulate",
        "--plant",
        "rigid",
        "--torques",
        missing.to_str().unwrap(),
        "--q0",
        "0,1",
        "--out",
        d.join("o.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o).matches("nope.csv").count(), 1, "{}", stderr(&o));
    // A 5 MB header is quoted in part.
    let big = d.join("big.csv");
    fs::write(&big, format!("{}\n0,0,0\n", "x".repeat(5 << 20))).unwrap();
    let o = sea_sim(&[
        "simulate",
        "--plant",
        "rigid",
        "--torques",
        big.to_str().unwrap(),
        "--q0",
        "0,1",
        "--out",
        d.join("o.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.len() < 500 && err.contains("5242880 characters in all"),
        "{}",
        &err[..500.min(err.len())]
    );
    // A missing table is not placed at line 1, column 1.
    let start = PAPER_TOML.find("[wall]").unwrap();
    let end = PAPER_TOML.find("# Appendix C: desired trajectory").unwrap();
    let no_wall = format!("{}{}", &PAPER_TOML[..start], &PAPER_TOML[end..]);
    let file = d.join("nowall.toml");
    fs::write(&file, no_wall).unwrap();
    let o = sea_sim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("missing field `wall`") && !err.contains("column 1"),
        "{err}"
    );
}
