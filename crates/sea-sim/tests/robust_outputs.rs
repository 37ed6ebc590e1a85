//! Outputs a user can trust: an output folder is replaced whole or not at all, a user's own
//! files and the inputs are never overwritten, a second run into the same place is locked
//! out, and an interrupted run leaves no temporary files.

use crate::common;

use std::fs;
use std::path::Path;

use crate::common::sea_sim;

/// A short `run` of one variant into `out`, with extra arguments.
fn run(out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        "--duration",
        "0.05",
        "--variant",
        "model-consistent-rigid",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    sea_sim(&args)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_folder_of_the_users_files_is_refused_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("mine");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("notes.txt"), "keep me").unwrap();
    fs::write(out.join("summary.json"), "my own summary").unwrap();
    let o = run(&out, &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("notes.txt") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        fs::read_to_string(out.join("notes.txt")).unwrap(),
        "keep me"
    );
    assert_eq!(
        fs::read_to_string(out.join("summary.json")).unwrap(),
        "my own summary"
    );
    assert_eq!(names(dir.path()), ["mine"], "nothing left beside it");
    // With --force the folder is replaced whole.
    let o = run(&out, &["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        names(&out),
        [
            ".sea-sim-output",
            "model-consistent-rigid.csv",
            "summary.json"
        ]
    );
}

#[test]
fn a_second_run_replaces_the_first_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let o = sea_sim(&[
        "run",
        "--duration",
        "0.05",
        "--variant",
        "model-consistent-sea",
        "--variant",
        "model-consistent-rigid",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(names(&out).contains(&"figure1-model.png".to_owned()));
    // Fewer variants: no trace or figure of the first run stays.
    let o = run(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        names(&out),
        [
            ".sea-sim-output",
            "model-consistent-rigid.csv",
            "summary.json"
        ]
    );
    assert_eq!(names(dir.path()), ["results"]);
    // A user's file added to an earlier output makes it the user's folder again.
    fs::write(out.join("mine.txt"), "x").unwrap();
    let o = run(&out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("mine.txt"), "{}", stderr(&o));
}

#[test]
fn an_out_that_is_a_file_or_an_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("paper.toml");
    let text = sea_sim::scenario::PAPER_TOML.replace("duration = 40.0", "duration = 0.05");
    fs::write(&file, &text).unwrap();
    // `run --out FILE`
    let o = run(&file, &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("is a file, not a folder"), "{err}");
    assert!(!err.contains("os error"), "{err}");
    // `run DIR/CFG --out DIR --force` would delete its own input.
    let o = sea_sim(&[
        "run",
        file.to_str().unwrap(),
        "--variant",
        "model-consistent-rigid",
        "--out",
        dir.path().to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("would overwrite the input"),
        "{}",
        stderr(&o)
    );
    // `sweep CFG --out CFG`
    let o = sea_sim(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("would overwrite the input"),
        "{}",
        stderr(&o)
    );
    assert_eq!(fs::read_to_string(&file).unwrap(), text);
    // `simulate --torques F --out F`
    let torques = dir.path().join("u.csv");
    fs::write(&torques, "t,u1,u2\n0,0,0\n0.01,0,0\n").unwrap();
    let t = torques.to_str().unwrap();
    let o = sea_sim(&[
        "simulate",
        "--plant",
        "rigid",
        "--torques",
        t,
        "--q0",
        "0,1",
        "--out",
        t,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("would overwrite the input"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        fs::read_to_string(&torques).unwrap(),
        "t,u1,u2\n0,0,0\n0.01,0,0\n"
    );
    // `sweep --out .`: a folder where a file is wanted.
    let o = sea_sim(&["sweep", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("is a folder"), "{}", stderr(&o));
    // `run --out .` cannot replace the folder it runs in.
    let o = common::sea_sim_in(dir.path(), &["run", "--out", ".", "--force"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("current folder"), "{}", stderr(&o));
    assert_eq!(names(dir.path()), ["paper.toml", "u.csv"]);
}

#[test]
fn a_second_concurrent_run_is_locked_out() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    // Hold the lock a running `sea-sim run --out results` would hold.
    let lock = fs::File::create(dir.path().join(".results.sea-sim.lock")).unwrap();
    lock.lock().unwrap();
    let o = run(&out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("another sea-sim run"), "{}", stderr(&o));
    assert!(!out.exists());
    lock.unlock().unwrap();
    drop(lock);
    let o = run(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(names(dir.path()), ["results"], "the lock file is removed");
}

#[test]
fn an_unwritable_place_is_refused_before_simulating() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    fs::write(&file, "x").unwrap();
    let started = std::time::Instant::now();
    // A long run: refused at once, not after the simulation.
    let o = sea_sim(&[
        "run",
        "--duration",
        "4000",
        "--out",
        file.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(started.elapsed().as_secs() < 20);
    let err = stderr(&o);
    assert!(
        err.contains("a-file` is a file") && !err.contains(".sea-sim-"),
        "{err}"
    );
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_the_earlier_output_and_no_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    assert!(run(&out, &[]).status.success());
    let before = fs::read(out.join("summary.json")).unwrap();
    for signal in ["TERM", "INT"] {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sea-sim"))
            .args(["run", "--duration", "400", "--out", out.to_str().unwrap()])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until its staging folder exists (it is writing), then signal it.
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
        while names(dir.path()).len() < 3 && std::time::Instant::now() < deadline {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(names(dir.path()).len() >= 3, "{:?}", names(dir.path()));
        let killed = std::process::Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "SIG{signal}");
        assert_eq!(names(dir.path()), ["results"], "SIG{signal}");
        assert_eq!(fs::read(out.join("summary.json")).unwrap(), before);
    }
}
