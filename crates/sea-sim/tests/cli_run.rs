//! `sea-sim run` and `sea-sim scenario` as a user calls them.

use crate::common::sea_sim;

#[test]
fn run_writes_trace_summary_and_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = sea_sim(&[
        "run",
        "--duration",
        "3",
        "--variant",
        "model-consistent-rigid",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert!(table.contains("model-consistent-rigid"), "{table}");
    let path = dir.path().join("model-consistent-rigid.csv");
    let csv = std::fs::read_to_string(&path).unwrap();
    let (first, rest) = csv.split_once('\n').unwrap();
    assert!(rest.starts_with(
        "t,x,y,x_d,y_d,e_x,e_y,f_x,f_y,tau_x,tau_y,z_x,z_y,eta_x,eta_y,V,w_M,w_C,w_G\n"
    ));
    assert_eq!(rest.lines().count(), 301);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    // The trace's head names what made it: the provenance of summary.json, the 3 s included.
    let head: serde_json::Value =
        serde_json::from_str(first.strip_prefix("# provenance: ").unwrap()).unwrap();
    assert_eq!(head, summary["provenance"]);
    assert_eq!(head["duration_s"], 3.0);
    assert!(
        head["command_line"]
            .as_array()
            .unwrap()
            .iter()
            .any(|a| a == "--duration")
    );
    // A CSV reader told `#` starts a comment reads the trace as it was before the head.
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .unwrap();
    assert_eq!(reader.headers().unwrap().len(), 19);
    assert_eq!(reader.records().count(), 300);
    assert_eq!(summary["scenario"], "paper");
    let v = &summary["variants"][0];
    assert_eq!(v["name"], "model-consistent-rigid");
    assert_eq!(v["law"], "model");
    assert_eq!(v["form"], "consistent");
    assert_eq!(v["sea"], false);
    assert_eq!(v["stable"], true);
    assert!(v["final_weight_norm"].is_null());
    assert!(v["max_command"].is_f64());
    // Only one half of Figure 1's pair ran: no figure, and no stray temporary files; the
    // manifest lists what the run wrote.
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".sea-sim-output",
            "model-consistent-rigid.csv",
            "summary.json"
        ]
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join(".sea-sim-output")).unwrap(),
        "model-consistent-rigid.csv\nsummary.json\n"
    );
}

#[test]
fn scenario_show_parses_back() {
    let o = sea_sim(&["scenario", "show", "paper"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let s = sea_sim::scenario::Scenario::from_toml(&text, "stdout").unwrap();
    assert_eq!(
        s,
        sea_sim::scenario::Scenario {
            origin: "stdout".into(),
            ..sea_sim::scenario::Scenario::paper()
        }
    );
    let o = sea_sim(&["scenario", "list"]);
    assert_eq!(String::from_utf8(o.stdout).unwrap(), "paper\n");
}

#[test]
fn unknown_variant_lists_the_valid_ones() {
    let dir = tempfile::tempdir().unwrap();
    let o = sea_sim(&[
        "run",
        "--variant",
        "nope",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("nope") && err.contains("nn-literal-rigid"),
        "{err}"
    );
}

#[test]
fn config_errors_name_the_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.toml");
    let o = sea_sim(&[
        "run",
        missing.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8(o.stderr)
            .unwrap()
            .contains("missing.toml")
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        sea_sim::scenario::PAPER_TOML.replace("beta = 10.0", "beta = \"ten\""),
    )
    .unwrap();
    let o = sea_sim(&[
        "run",
        bad.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("bad.toml") && err.contains("beta"), "{err}");
}

#[test]
fn sweep_rejects_unknown_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let o = sea_sim(&["sweep", "--param", "kk=1,2", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("kk") && err.contains("width"), "{err}");
    assert!(!out.exists());
}

#[test]
fn sweep_writes_one_row_per_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let o = sea_sim(&[
        "sweep",
        "--param",
        "k1=20,30",
        "--monte-carlo",
        "2",
        "--seed",
        "1",
        "--duration",
        "0.2",
        "--variant",
        "model-consistent-rigid",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 5);
    assert!(text.starts_with("k1,draw,mismatch_m1"));
}
