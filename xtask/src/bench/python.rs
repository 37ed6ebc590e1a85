//! The Python bindings' step timing (`python/bench/bench_step.py`: the Rust step, the call
//! overhead of `sea_impedance.Controller.step`, a NumPy network step), as the last section of
//! `docs/performance.md`. It runs when `sea_impedance` imports in the interpreter that
//! `SEA_IMPEDANCE_PYTHON` names (`python3` by default); otherwise the section says
//! "skipped: …" and why.

use std::fs;
use std::path::Path;
use std::process::Command;

use crate::Error;

/// The section's heading; the section runs from it to the end of the report.
const HEADING: &str = "## From Python";

/// The interpreter to run the script with.
fn interpreter() -> String {
    std::env::var("SEA_IMPEDANCE_PYTHON").unwrap_or_else(|_| "python3".to_owned())
}

/// The section, measured now on `host` (its description), or saying why it was skipped.
pub fn section(root: &Path, quick: bool, host: &str) -> Result<String, Error> {
    let python = interpreter();
    let mut md = format!("{HEADING}\n\n");
    let imports = Command::new(&python)
        .args(["-c", "import sea_impedance"])
        .output();
    match imports {
        Ok(out) if out.status.success() => {}
        Ok(_) => {
            md.push_str(&format!(
                "skipped: `sea_impedance` does not import in `{python}` (install it with \
                 `pip install ./python`, or name an interpreter that has it in \
                 `SEA_IMPEDANCE_PYTHON`).\n"
            ));
            println!("python bench skipped: sea_impedance does not import in {python}");
            return Ok(md);
        }
        Err(e) => {
            md.push_str(&format!("skipped: cannot run `{python}`: {e}.\n"));
            println!("python bench skipped: cannot run {python}: {e}");
            return Ok(md);
        }
    }
    let mut cmd = Command::new(&python);
    cmd.current_dir(root).arg("python/bench/bench_step.py");
    if quick {
        cmd.arg("--quick");
    }
    let load = super::load_average().map_or_else(|| "?".into(), |l| format!("{l:.2}"));
    let out = cmd.output()?;
    if !out.status.success() {
        return Err(format!(
            "python/bench/bench_step.py failed: {}",
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    md.push_str(&format!(
        "`python python/bench/bench_step.py{}` (run by `cargo xtask bench` after the closed \
         loop, on {host}, load average {load} at its start; thread CPU time, best of several \
         runs): (a) `ImpedanceController::step` of the NN law (`ControllerSpec::default()`) \
         timed in Rust through `Controller.time_step`, (b) `sea_impedance.Controller.step` \
         called from Python, and its overhead over (a), (c) the network's step alone (the \
         basis over 256 centres in 9-D, the prediction, the weight update) in NumPy, checked \
         against the Rust network to 1e-12 first. Targets: overhead ≤ 2 µs per call; \
         `Controller.step` ≥ 10× faster than the NumPy network step.\n\n```text\n{}```\n",
        if quick { " --quick" } else { "" },
        String::from_utf8_lossy(&out.stdout)
    ));
    Ok(md)
}

/// Measures the section again and puts it in place of the one in `docs/performance.md`
/// (appended when there is none), leaving the rest of the report as it was.
pub fn update_report(root: &Path, quick: bool, host: &str) -> Result<(), Error> {
    let path = root.join("docs/performance.md");
    let report = fs::read_to_string(&path)?;
    let kept = report
        .find(HEADING)
        .map_or(report.as_str(), |at| &report[..at]);
    let section = section(root, quick, host)?;
    fs::write(&path, format!("{}\n\n{section}", kept.trim_end()))?;
    println!("wrote the Python section of docs/performance.md");
    Ok(())
}
