//! `cargo xtask bench`: criterion benchmarks and the closed-loop speed, written to
//! `docs/performance.md` as ratios against baselines measured in the same run.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use serde_json::Value;

use crate::Error;
use crate::sim::{self, SeaSim};

/// One benchmark: its criterion id, median (ns), and the per-iteration time of its fastest
/// sample (ns).
struct Measured {
    id: String,
    median_ns: f64,
    fastest_ns: Option<f64>,
}

/// Runs the benchmarks and writes the report.
pub fn run(root: &Path, quick: bool) -> Result<(), Error> {
    // Criterion's folder keeps every benchmark ever run there; the report must show this
    // run's only, so it starts empty.
    let criterion = sim::target_dir(root).join("criterion");
    if criterion.exists() {
        fs::remove_dir_all(&criterion)?;
    }
    let load_before = load_average();
    let mut cmd = Command::new(env!("CARGO"));
    cmd.current_dir(root)
        .args(["bench", "-p", "benches", "--bench", "rbf", "--"]);
    if quick {
        cmd.args(["--warm-up-time", "1", "--measurement-time", "2"]);
    }
    if !cmd.status()?.success() {
        return Err("cargo bench failed".into());
    }
    let measured = collect(&criterion)?;
    let load = (load_before, load_average());
    let closed_loop = closed_loop_speed(root)?;
    let md = render(&measured, closed_loop, load)?;
    fs::write(root.join("docs/performance.md"), md)?;
    println!("wrote docs/performance.md");
    Ok(())
}

/// Every `new/estimates.json` under criterion's folder, as (id, median), with the fastest
/// sample of `new/sample.json` beside it.
fn collect(dir: &Path) -> Result<Vec<Measured>, Error> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n == "new") {
                    let estimates = path.join("estimates.json");
                    if estimates.exists() {
                        let v: Value = serde_json::from_str(&fs::read_to_string(&estimates)?)?;
                        let id = path
                            .parent()
                            .and_then(|p| p.strip_prefix(dir).ok())
                            .map(|p| p.display().to_string())
                            .unwrap_or_default();
                        if let Some(median) = v["median"]["point_estimate"].as_f64() {
                            out.push(Measured {
                                id,
                                median_ns: median,
                                fastest_ns: fastest_sample(&path.join("sample.json")),
                            });
                        }
                    }
                } else if path.file_name().is_none_or(|n| n != "report") {
                    stack.push(path);
                }
            }
        }
    }
    out.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(out)
}

/// The smallest `times[i] / iters[i]` of a criterion `sample.json`: on a shared host, where
/// other guests' work slows some samples, the least disturbed sample.
fn fastest_sample(path: &Path) -> Option<f64> {
    let v: Value = serde_json::from_str(&fs::read_to_string(path).ok()?).ok()?;
    let (iters, times) = (v["iters"].as_array()?, v["times"].as_array()?);
    iters
        .iter()
        .zip(times)
        .filter_map(|(n, t)| Some(t.as_f64()? / n.as_f64()?))
        .min_by(f64::total_cmp)
}

/// Simulated seconds per wall-clock second of the paper scenario, model-consistent-sea (1 kHz
/// controller, release build).
fn closed_loop_speed(root: &Path) -> Result<f64, Error> {
    let sim = SeaSim::build(root, "bench")?;
    let paper = sim::paper_scenario(root)?;
    let duration = paper["simulation"]["duration"].as_float().unwrap_or(40.0);
    let path = sim.write_scenario("paper", &paper)?;
    let start = Instant::now();
    let summary = sim.run("paper", &path, &["model-consistent-sea"])?;
    let wall = summary
        .num("model-consistent-sea", "wall_time_s")
        .unwrap_or_else(|| start.elapsed().as_secs_f64());
    Ok(duration / wall)
}

/// The 1-minute load average (`/proc/loadavg`), if the host reports one.
fn load_average() -> Option<f64> {
    fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The first `/proc/cpuinfo` line starting with `key`, after its colon.
fn cpuinfo(key: &str) -> Option<String> {
    let info = fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with(key))?;
    Some(line.split(':').nth(1)?.trim().to_string())
}

/// The report: each rbfnn figure next to the baseline of its group, then rbfnn against the
/// C floor of each instruction set.
fn render(
    measured: &[Measured],
    closed_loop: f64,
    load: (Option<f64>, Option<f64>),
) -> Result<String, Error> {
    let mut md = String::new();
    let cpu = cpuinfo("model name").unwrap_or_else(|| "unknown CPU".into());
    let flags = cpuinfo("flags").unwrap_or_default();
    let isa: Vec<&str> = flags
        .split_whitespace()
        .filter(|f| ["avx2", "fma", "avx512f"].contains(f))
        .collect();
    let fmt_load = |l: Option<f64>| l.map_or_else(|| "?".into(), |l| format!("{l:.1}"));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    writeln!(
        md,
        "# Performance\n\nGenerated by `cargo xtask bench` (do not edit by hand) on {cpu}, \
         {cores} cores, flags {} (load average {} before the benchmarks, {} after). Medians from criterion; each figure is also given as a ratio to the \
         straightforward baseline of its group (nalgebra `DMatrix`, scalar `exp`, an \
         allocation per call) measured in the same run, since absolute times on a shared \
         machine move from run to run. The last column is the per-iteration time of the \
         fastest of criterion's samples: the least disturbed by other work on the host.\n",
        if isa.is_empty() {
            "without AVX2, FMA or AVX-512F".to_string()
        } else {
            isa.join(", ")
        },
        fmt_load(load.0),
        fmt_load(load.1),
    )?;
    writeln!(
        md,
        "| benchmark | median | speed-up over the baseline of its group | fastest sample |"
    )?;
    writeln!(md, "|---|---:|---:|---:|")?;
    for m in measured {
        let group = m.id.split('/').next().unwrap_or("");
        let baseline = measured
            .iter()
            .find(|b| b.id.starts_with(group) && b.id.contains("naive"))
            .map(|b| b.median_ns);
        let ratio = baseline.map_or_else(|| "—".into(), |b| format!("{:.1}×", b / m.median_ns));
        let fastest = m.fastest_ns.map_or_else(|| "—".into(), fmt_time);
        writeln!(
            md,
            "| `{}` | {} | {} | {} |",
            m.id,
            fmt_time(m.median_ns),
            ratio,
            fastest
        )?;
    }
    render_floor(&mut md, measured)?;
    writeln!(
        md,
        "\n## The NN step's floor\n\nThe paper's NN update: L = 256 nodes, D = 9 inputs, 10 \
         weight vectors (M̂ 4, Ĉ 4, Ĝ 2: 2,560 weights). Per 8 nodes (one 512-bit vector) the \
         direct basis takes 9 × (sub + FMA) + 2 for the distance and ≈ 20 for the `exp`; per 8 \
         weights the weight pass takes 2 (an FMA for the prediction, one for the update, the σ \
         decay going to one scale per block), one load and one store. FMA-port floor (two \
         512-bit ports): basis 32 × 40 / 2 ≈ 640 cycles, weight pass 320 × 2 / 2 ≈ 320 cycles, \
         ≈ 0.29 µs direct at 3.3 GHz; the separable grid basis (17 `exp` and products) is ≈ 75 \
         cycles. The weight pass is bound by its L1 traffic rather than the FMA ports: on this \
         host a plain C intrinsics loop of it (gcc -O3) takes 190–200 ns with rows 4 + 4 + 2 per \
         `φ` load and 181 ns with 5 + 5 (the NN law's stacked block; `_three_blocks` is the \
         4 + 4 + 2 layout), and the same C for the whole direct step 449 ns \
         (`crates/rbfnn/README.md`, *Floor*). The targets are ≤ 0.5 µs direct and ≤ 0.3 µs on \
         the grid path.\n"
    )?;
    writeln!(
        md,
        "## Closed loop\n\nThe paper scenario (model-based consistent law on the SEA plant, \
         1 kHz controller, RK4 with 10 substeps): **{closed_loop:.0} simulated seconds per \
         wall-clock second** (release build, one variant).\n"
    )?;
    Ok(md)
}

/// rbfnn against the C floor (`benches/csrc/floor.c`) of each instruction set measured
/// (`floor_<what>/<isa>/{rbfnn,c}`), as ratios of medians and of fastest samples within
/// this run; and the batch benchmarks in points per second.
fn render_floor(md: &mut String, measured: &[Measured]) -> Result<(), Error> {
    let find = |id: &str| measured.iter().find(|m| m.id == id);
    writeln!(
        md,
        "\n## Against the C floor\n\nThe same algorithms in plain C intrinsics \
         (`benches/csrc/floor.c`, gcc -O3, one function per instruction set, checked bit for \
         bit against rbfnn by `cargo test -p benches`), timed in the same run: the NN step on \
         the direct path (scattered centres, the stacked block of 10 rows) and the batch basis \
         of 4,096 points × 256 nodes on one core. Only the instruction sets this CPU has are \
         measured. Target: rbfnn ≤ 1.3× the floor.\n\n\
         | benchmark | instruction set | rbfnn median | C median | ratio (medians) | ratio (fastest samples) |\n\
         |---|---|---:|---:|---:|---:|"
    )?;
    for m in measured
        .iter()
        .filter(|m| m.id.starts_with("floor_") && m.id.ends_with("/rbfnn"))
    {
        let base = m.id.trim_end_matches("/rbfnn");
        let Some(c) = find(&format!("{base}/c")) else {
            continue;
        };
        let (what, isa) = base.split_once('/').unwrap_or((base, ""));
        let fastest = match (m.fastest_ns, c.fastest_ns) {
            (Some(r), Some(c)) => format!("{:.2}×", r / c),
            _ => "—".into(),
        };
        writeln!(
            md,
            "| `{what}` | {isa} | {} | {} | {:.2}× | {fastest} |",
            fmt_time(m.median_ns),
            fmt_time(c.median_ns),
            m.median_ns / c.median_ns
        )?;
    }
    writeln!(
        md,
        "\nBatch throughput (4,096 points per iteration, medians):\n"
    )?;
    for m in measured.iter().filter(|m| m.id.contains("batch_4096x256")) {
        writeln!(
            md,
            "- `{}`: {:.2} M points/s",
            m.id,
            4096.0 / m.median_ns * 1e3
        )?;
    }
    Ok(())
}

fn fmt_time(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}
