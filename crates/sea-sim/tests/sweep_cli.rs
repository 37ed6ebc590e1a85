//! `sea-sim sweep` as a user calls it: a sweep handed over as its spec (`--print-spec`, then
//! `--spec`) writes the file the flags write, and a slice (`--runs`) writes the header and
//! the same lines as the whole sweep.

use std::path::Path;

use crate::common::sea_sim;

/// The sweep's flags: a scenario file (so that the spec carries its text), 2 × 2 × 1 runs.
fn flags() -> Vec<String> {
    let paper = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml");
    [
        paper.to_str().unwrap(),
        "--param",
        "k1=20,30",
        "--monte-carlo",
        "2",
        "--seed",
        "3",
        "--variant",
        "model-consistent-rigid",
        "--duration",
        "0.2",
    ]
    .map(str::to_owned)
    .to_vec()
}

/// Runs `sea-sim sweep ARGS`, checks that it succeeded and returns its stdout.
fn sweep(args: &[String]) -> String {
    let mut all = vec!["sweep"];
    all.extend(args.iter().map(String::as_str));
    let o = sea_sim(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// `args` and `--out PATH`.
fn with_out(args: &[String], out: &Path) -> Vec<String> {
    let mut a = args.to_vec();
    a.extend(["--out".to_owned(), out.to_str().unwrap().to_owned()]);
    a
}

#[test]
fn a_sweep_handed_over_as_its_spec_writes_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(&with_out(&flags(), &d.join("flags.csv")));
    let mut print = flags();
    print.push("--print-spec".to_owned());
    let spec = sweep(&print);
    assert!(spec.contains("[scenario]") && spec.contains("k1"), "{spec}");
    std::fs::write(d.join("spec.toml"), &spec).unwrap();
    let from_spec = [
        "--spec".to_owned(),
        d.join("spec.toml").display().to_string(),
    ];
    sweep(&with_out(&from_spec, &d.join("spec.csv")));
    let a = std::fs::read_to_string(d.join("flags.csv")).unwrap();
    let b = std::fs::read_to_string(d.join("spec.csv")).unwrap();
    assert_eq!(a.lines().count(), 1 + 4);
    assert_eq!(a, b);
}

#[test]
fn a_slice_writes_the_header_and_the_same_lines_as_the_whole_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(&with_out(&flags(), &d.join("all.csv")));
    let mut slice = flags();
    slice.extend(["--runs".to_owned(), "1..3".to_owned()]);
    let said = sweep(&with_out(&slice, &d.join("slice.csv")));
    assert!(said.starts_with("2 runs written"), "{said}");
    let all = std::fs::read_to_string(d.join("all.csv")).unwrap();
    let part = std::fs::read_to_string(d.join("slice.csv")).unwrap();
    let lines: Vec<&str> = all.lines().collect();
    let expected: Vec<&str> = [&lines[..1], &lines[2..4]].concat();
    assert_eq!(part.lines().collect::<Vec<_>>(), expected);
}

#[test]
fn a_slice_beyond_the_sweep_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let mut args = flags();
    args.extend(["--runs".to_owned(), "3..5".to_owned()]);
    let mut all = vec!["sweep"];
    let args = with_out(&args, &out);
    all.extend(args.iter().map(String::as_str));
    let o = sea_sim(&all);
    assert!(!o.status.success());
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("3..5") && err.contains("4 runs"), "{err}");
    assert!(!out.exists());
}
