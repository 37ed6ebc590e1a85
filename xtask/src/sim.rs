//! Driving the `sea-sim` program: scenarios as TOML tables, runs, sweeps, their outputs.
//!
//! The tasks use the program's public interface (scenario files, `summary.json`, the sweep
//! CSV), the same one a user has, so that what is validated is what users run.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::Error;

/// The release-built `sea-sim` program.
pub struct SeaSim {
    bin: PathBuf,
    work: PathBuf,
}

/// The build's target folder: `CARGO_TARGET_DIR` (relative to the workspace) if set, else
/// the workspace's `target/`.
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .filter(|d| !d.is_empty())
        .map_or_else(|| root.join("target"), |d| root.join(d))
}

impl SeaSim {
    /// Builds `sea-sim` in release mode; scratch files go under `<target>/xtask/<task>`, with
    /// `<target>` the workspace's `target/` or `CARGO_TARGET_DIR` (relative to the workspace),
    /// where the build puts the program.
    pub fn build(root: &Path, task: &str) -> Result<Self, Error> {
        let status = Command::new(env!("CARGO"))
            .current_dir(root)
            .args(["build", "--release", "--quiet", "-p", "sea-sim"])
            .status()?;
        if !status.success() {
            return Err("building sea-sim failed".into());
        }
        let target = target_dir(root);
        let work = target.join("xtask").join(task);
        fs::create_dir_all(&work)?;
        Ok(Self {
            bin: target.join("release").join("sea-sim"),
            work,
        })
    }

    /// Writes `scenario` to `<work>/<name>.toml` and returns the path.
    pub fn write_scenario(&self, name: &str, scenario: &toml::Table) -> Result<PathBuf, Error> {
        let path = self.work.join(format!("{name}.toml"));
        fs::write(&path, toml::to_string(scenario)?)?;
        Ok(path)
    }

    /// `sea-sim run SCENARIO --out <work>/<name> [--variant V]…`; returns the parsed summary.
    pub fn run(&self, name: &str, scenario: &Path, variants: &[&str]) -> Result<Summary, Error> {
        let out = self.work.join(name);
        let mut cmd = Command::new(&self.bin);
        cmd.arg("run").arg(scenario).arg("--out").arg(&out);
        for v in variants {
            cmd.args(["--variant", v]);
        }
        run_quietly(&mut cmd)?;
        let text = fs::read_to_string(out.join("summary.json"))?;
        Ok(Summary {
            json: serde_json::from_str(&text)?,
            dir: out,
        })
    }

    /// [`Self::sweep`] of one variant over `params` (each `NAME=V1,V2,…`).
    pub fn sweep_variant(
        &self,
        name: &str,
        scenario: &Path,
        variant: &str,
        params: &[&str],
    ) -> Result<Vec<BTreeMap<String, String>>, Error> {
        let mut args: Vec<String> = params
            .iter()
            .flat_map(|p| ["--param".to_owned(), (*p).to_owned()])
            .collect();
        args.extend(["--variant".to_owned(), variant.to_owned()]);
        self.sweep(name, scenario, &args)
    }

    /// `sea-sim sweep SCENARIO --param …` or `--monte-carlo N --seed S`, one CSV row per run,
    /// returned as column → value maps.
    pub fn sweep(
        &self,
        name: &str,
        scenario: &Path,
        args: &[String],
    ) -> Result<Vec<BTreeMap<String, String>>, Error> {
        let out = self.work.join(format!("{name}.csv"));
        let mut cmd = Command::new(&self.bin);
        cmd.arg("sweep")
            .arg(scenario)
            .args(args)
            .arg("--out")
            .arg(&out);
        run_quietly(&mut cmd)?;
        let mut reader = csv::Reader::from_path(&out)?;
        let header = reader.headers()?.clone();
        reader
            .records()
            .map(|r| {
                let r = r?;
                Ok(header
                    .iter()
                    .zip(r.iter())
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect())
            })
            .collect()
    }
}

/// Runs `cmd`, turning a failed exit into an error with its stderr. Exit status 3 (every
/// output written, some runs failed) is not an error here: the claims read the failures from
/// the outputs.
fn run_quietly(cmd: &mut Command) -> Result<(), Error> {
    let output = cmd.output()?;
    if output.status.success() || output.status.code() == Some(3) {
        Ok(())
    } else {
        Err(format!(
            "{:?} failed: {}",
            cmd,
            String::from_utf8_lossy(&output.stderr).trim()
        )
        .into())
    }
}

/// The paper scenario as shipped (`crates/sea-sim/scenarios/paper.toml`).
pub fn paper_scenario(root: &Path) -> Result<toml::Table, Error> {
    let path = root.join("crates/sea-sim/scenarios/paper.toml");
    Ok(fs::read_to_string(&path)?.parse::<toml::Table>()?)
}

/// Sets `value` at the dotted `path` of `table`, creating tables on the way.
pub fn set(table: &mut toml::Table, path: &str, value: impl Into<toml::Value>) {
    let mut keys: Vec<&str> = path.split('.').collect();
    let last = keys.pop().expect("a non-empty path");
    let mut t = table;
    for k in keys {
        t = t
            .entry(k)
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .expect("a table on the path");
    }
    t.insert(last.to_string(), value.into());
}

/// A run's `summary.json` and the folder it was written in.
pub struct Summary {
    json: Value,
    /// The output folder (traces, figures).
    pub dir: PathBuf,
}

impl Summary {
    /// The summary of variant `name`.
    pub fn variant(&self, name: &str) -> Option<&Value> {
        self.json["variants"]
            .as_array()?
            .iter()
            .find(|v| v["name"] == name)
    }

    /// Names of all variants, in order.
    pub fn names(&self) -> Vec<String> {
        self.json["variants"]
            .as_array()
            .map(|vs| {
                vs.iter()
                    .filter_map(|v| v["name"].as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// A number of variant `name`, `None` if absent, null or the variant failed.
    pub fn num(&self, name: &str, key: &str) -> Option<f64> {
        let v = self.variant(name)?;
        if v["bounded"] == false {
            return None;
        }
        v[key].as_f64()
    }
}
