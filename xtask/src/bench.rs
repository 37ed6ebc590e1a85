//! `cargo xtask bench`: criterion benchmarks and the closed-loop speed, written to
//! `docs/performance.md` as ratios against baselines measured in the same run.
//!
//! Two criterion programs run, one after the other: `rbf` (the network, its C floor, the
//! batch path and the pulp weight pass, then each rbfnn / C pair timed interleaved) and
//! `controller_step` (the whole control step, then its NN benchmarks timed interleaved with
//! the network's step); each writes its interleaved timings as JSON to the file
//! `BENCH_PAIRED_OUT` names (`benches::paired`). Every benchmark the report's sections need
//! is looked up by its id; a missing one is an error that names it ([`require`],
//! [`read_paired`]), never an empty row.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde_json::Value;

use crate::Error;
use crate::sim::{self, SeaSim};

mod python;

/// The criterion programs of `benches/benches/`, in the order they run.
const PROGRAMS: [&str; 2] = ["rbf", "controller_step"];

/// Points per iteration of the batch benchmarks (`batch_4096x256`, `floor_batch_…`).
const BATCH_POINTS: f64 = 4096.0;

/// The target of every ratio to a same-run reference (the network for the whole step, the C
/// floor for the network).
const TARGET_RATIO: f64 = 1.3;

/// The batch path's throughput target, M points/s on one core.
const TARGET_BATCH: f64 = 3.0;

/// One benchmark: its criterion id, median (ns), and the per-iteration time of its fastest
/// sample (ns).
#[derive(Debug, Clone)]
struct Measured {
    id: String,
    median_ns: f64,
    fastest_ns: Option<f64>,
}

/// The host every figure was measured on: `/proc/cpuinfo`'s model name and the instruction
/// sets of the C floor it has.
#[derive(Debug, Clone)]
struct Host {
    cpu: String,
    cores: usize,
    avx2: bool,
    avx512f: bool,
}

impl Host {
    fn read() -> Self {
        let flags = cpuinfo("flags").unwrap_or_default();
        let has = |f: &str| flags.split_whitespace().any(|x| x == f);
        Self {
            cpu: cpuinfo("model name").unwrap_or_else(|| "unknown CPU".into()),
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            avx2: has("avx2") && has("fma"),
            avx512f: has("avx512f"),
        }
    }

    /// The C floor's instruction sets this host has, by their benchmark-id names, widest
    /// first (as `benches::floor::Floor::available`). None off x86-64.
    fn floor_isas(&self) -> Vec<&'static str> {
        if !cfg!(target_arch = "x86_64") {
            return Vec::new();
        }
        [("avx512", self.avx512f), ("avx2", self.avx2)]
            .into_iter()
            .filter_map(|(name, has)| has.then_some(name))
            .collect()
    }

    /// `AMD EPYC, 2 cores (avx2: yes, avx512f: no)`.
    fn describe(&self) -> String {
        let yes = |b: bool| if b { "yes" } else { "no" };
        format!(
            "{}, {} cores (avx2: {}, avx512f: {})",
            self.cpu,
            self.cores,
            yes(self.avx2),
            yes(self.avx512f)
        )
    }
}

/// The 1-minute load average before and after one criterion program.
#[derive(Debug, Clone, Copy)]
struct Load {
    before: Option<f64>,
    after: Option<f64>,
}

impl Load {
    fn describe(self) -> String {
        let f = |l: Option<f64>| l.map_or_else(|| "?".into(), |l| format!("{l:.2}"));
        format!("load average {} → {}", f(self.before), f(self.after))
    }
}

/// Runs the benchmarks and writes the report; with `python_only`, only its Python section
/// ([`python`]), the rest of the report kept.
pub fn run(root: &Path, quick: bool, python_only: bool) -> Result<(), Error> {
    if python_only {
        return python::update_report(root, quick, &Host::read().describe());
    }
    // Criterion's folder keeps every benchmark ever run there; the report must show this
    // run's only, so it starts empty.
    let criterion = sim::target_dir(root).join("criterion");
    if criterion.exists() {
        fs::remove_dir_all(&criterion)?;
    }
    let host = Host::read();
    // Build both programs first, so that the load averages are of the benchmarks alone.
    cargo_bench(root, &["--no-run"], Path::new(""))?;
    let paired_out = PROGRAMS.map(|p| sim::target_dir(root).join(format!("paired-{p}.json")));
    for path in &paired_out {
        if path.exists() {
            fs::remove_file(path)?;
        }
    }
    let mut loads = Vec::new();
    for (program, paired_out) in PROGRAMS.into_iter().zip(&paired_out) {
        let before = load_average();
        let mut args = vec!["--bench", program, "--"];
        if quick {
            args.extend(["--warm-up-time", "1", "--measurement-time", "2"]);
        }
        cargo_bench(root, &args, paired_out)?;
        loads.push(Load {
            before,
            after: load_average(),
        });
    }
    let measured = collect(&criterion)?;
    // Every id the sections read, before the closed loop is timed: fail early and loudly.
    require(&measured, &required_ids(&host))?;
    let paired = read_paired(&paired_out, &paired_ids(&host))?;
    let report = Report {
        host: &host,
        measured: &measured,
        paired: &paired,
        load_rbf: loads[0],
        load_step: loads[1],
    };
    let closed_loop = closed_loop_speed(root)?;
    let mut md = report.render(closed_loop)?;
    md.push('\n');
    md.push_str(&python::section(root, quick, &host.describe())?);
    fs::write(root.join("docs/performance.md"), md)?;
    println!("wrote docs/performance.md");
    Ok(())
}

/// `cargo bench -p benches <args>` (with `--no-run`, of both programs), the interleaved
/// timings into `paired_out`.
fn cargo_bench(root: &Path, args: &[&str], paired_out: &Path) -> Result<(), Error> {
    let mut cmd = Command::new(env!("CARGO"));
    cmd.current_dir(root)
        .args(["bench", "-p", "benches"])
        .env("BENCH_PAIRED_OUT", paired_out);
    if args.first() == Some(&"--no-run") {
        for program in PROGRAMS {
            cmd.args(["--bench", program]);
        }
    }
    cmd.args(args);
    if !cmd.status()?.success() {
        return Err(format!("cargo bench {} failed", args.join(" ")).into());
    }
    Ok(())
}

/// Every `new/estimates.json` under criterion's folder, as (id, median), with the fastest
/// sample of `new/sample.json` beside it. The id is `new/benchmark.json`'s `full_id`
/// (criterion flattens `/` in folder names).
fn collect(dir: &Path) -> Result<Vec<Measured>, Error> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d)? {
            let path = entry?.path();
            if !path.is_dir() {
                continue;
            }
            if path.file_name().is_some_and(|n| n == "new") {
                let (estimates, benchmark) =
                    (path.join("estimates.json"), path.join("benchmark.json"));
                if !(estimates.exists() && benchmark.exists()) {
                    continue;
                }
                let v: Value = serde_json::from_str(&fs::read_to_string(&estimates)?)?;
                let b: Value = serde_json::from_str(&fs::read_to_string(&benchmark)?)?;
                let id = b["full_id"]
                    .as_str()
                    .ok_or_else(|| format!("{}: no full_id", benchmark.display()))?;
                let median = v["median"]["point_estimate"]
                    .as_f64()
                    .ok_or_else(|| format!("{}: no median", estimates.display()))?;
                out.push(Measured {
                    id: id.to_string(),
                    median_ns: median,
                    fastest_ns: fastest_sample(&path.join("sample.json")),
                });
            } else if path.file_name().is_none_or(|n| n != "report") {
                stack.push(path);
            }
        }
    }
    out.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(out)
}

/// The ids the report reads on `host`: the whole step, the batch path, the pulp pass, and the
/// C floor of every instruction set the host has.
fn required_ids(host: &Host) -> Vec<String> {
    let mut ids: Vec<String> = [
        STEP_NN_SEA,
        STEP_NN_RIGID,
        STEP_MODEL_SEA,
        STEP_MODEL_RIGID,
        STEP_NETWORK,
        STEP_STAGED,
        BATCH_RBFNN,
        PASS_RBFNN,
        PASS_PULP,
    ]
    .map(String::from)
    .into();
    for isa in host.floor_isas() {
        for what in [FLOOR_STEP, FLOOR_BATCH] {
            for side in ["rbfnn", "c"] {
                ids.push(format!("{what}/{isa}/{side}"));
            }
        }
    }
    ids
}

/// One benchmark timed interleaved with its reference (`benches::paired`: an NN benchmark
/// with the network's step, rbfnn with the C floor): the median over rounds of the round's
/// time ratio, and each side's fastest round (ns per call).
#[derive(Debug, Clone)]
struct Paired {
    id: String,
    median_ratio: f64,
    fastest_ns: f64,
    over_fastest_ns: f64,
    rounds: u64,
    calls_per_round: u64,
}

impl Paired {
    /// Whether the interleaved ratio is at most [`TARGET_RATIO`], in words
    /// ([`Ratio::verdict`] of the one ratio).
    fn verdict(&self) -> &'static str {
        Ratio {
            median: self.median_ratio,
            fastest: None,
        }
        .verdict(TARGET_RATIO)
    }
}

/// The interleaved timings of the files `paths`, each of `ids` required.
fn read_paired(paths: &[PathBuf], ids: &[String]) -> Result<Vec<Paired>, Error> {
    let mut out = Vec::new();
    for path in paths {
        let text = fs::read_to_string(path).map_err(|e| {
            format!(
                "the interleaved timings {} are missing: {e}",
                path.display()
            )
        })?;
        let v: Value = serde_json::from_str(&text)?;
        let field = |p: &Value, key: &str| {
            p[key]
                .as_f64()
                .ok_or_else(|| format!("{}: `{key}` missing", path.display()))
        };
        for p in v
            .as_array()
            .ok_or_else(|| format!("{}: the interleaved timings are not a list", path.display()))?
        {
            out.push(Paired {
                id: p["id"].as_str().unwrap_or_default().to_string(),
                median_ratio: field(p, "median_ratio")?,
                fastest_ns: field(p, "fastest_ns")?,
                over_fastest_ns: field(p, "over_fastest_ns")?,
                rounds: p["rounds"].as_u64().unwrap_or(0),
                calls_per_round: p["calls_per_round"].as_u64().unwrap_or(0),
            });
        }
    }
    let missing: Vec<&str> = ids
        .iter()
        .filter(|id| !out.iter().any(|p| &p.id == *id))
        .map(String::as_str)
        .collect();
    if missing.is_empty() {
        Ok(out)
    } else {
        Err(format!("interleaved timing(s) missing: {}", missing.join(", ")).into())
    }
}

/// The NN benchmarks timed interleaved with the network's step.
const PAIRED_IDS: [&str; 3] = [STEP_NN_SEA, STEP_NN_RIGID, STEP_STAGED];

/// The interleaved timings the report reads on `host`: [`PAIRED_IDS`], and rbfnn against the
/// C floor (`floor_<what>/<isa>/rbfnn`) on every instruction set of the floor it has.
fn paired_ids(host: &Host) -> Vec<String> {
    let mut ids: Vec<String> = PAIRED_IDS.map(String::from).into();
    for isa in host.floor_isas() {
        for what in [FLOOR_STEP, FLOOR_BATCH] {
            ids.push(format!("{what}/{isa}/rbfnn"));
        }
    }
    ids
}

/// `Err` naming every id of `ids` that `measured` lacks.
fn require(measured: &[Measured], ids: &[String]) -> Result<(), Error> {
    let missing: Vec<&str> = ids
        .iter()
        .filter(|id| !measured.iter().any(|m| &m.id == *id))
        .map(String::as_str)
        .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "benchmark(s) missing from this run's criterion output (renamed or not run?): {}",
            missing.join(", ")
        )
        .into())
    }
}

const STEP_NN_SEA: &str = "controller_step/nn_sea";
const STEP_NN_RIGID: &str = "controller_step/nn_rigid";
const STEP_MODEL_SEA: &str = "controller_step/model_sea";
const STEP_MODEL_RIGID: &str = "controller_step/model_rigid";
const STEP_NETWORK: &str = "controller_step/network_predict_adapt";
const STEP_STAGED: &str = "controller_step/nn_staged_compensation";
const BATCH_RBFNN: &str = "batch_4096x256/rbfnn_into_1_core";
const PASS_RBFNN: &str = "weight_pass_10x256/rbfnn";
const PASS_PULP: &str = "weight_pass_10x256/pulp";
const FLOOR_STEP: &str = "floor_step_scattered";
const FLOOR_BATCH: &str = "floor_batch_4096x256_1_core";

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

/// The closed-loop timing: simulated seconds per wall-clock second, and the load average when
/// the run started.
#[derive(Debug, Clone, Copy)]
struct ClosedLoop {
    speed: f64,
    load: Option<f64>,
}

/// Simulated seconds per wall-clock second of the paper scenario, model-consistent-sea (1 kHz
/// controller, release build).
fn closed_loop_speed(root: &Path) -> Result<ClosedLoop, Error> {
    let sim = SeaSim::build(root, "bench")?;
    let paper = sim::paper_scenario(root)?;
    let duration = paper["simulation"]["duration"].as_float().unwrap_or(40.0);
    let path = sim.write_scenario("paper", &paper)?;
    let load = load_average();
    let start = Instant::now();
    let summary = sim.run("paper", &path, &["model-consistent-sea"])?;
    let wall = summary
        .num("model-consistent-sea", "wall_time_s")
        .unwrap_or_else(|| start.elapsed().as_secs_f64());
    Ok(ClosedLoop {
        speed: duration / wall,
        load,
    })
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

/// A ratio `a / b` of two benchmarks: of the medians and of the fastest samples.
#[derive(Debug, Clone, Copy)]
struct Ratio {
    median: f64,
    fastest: Option<f64>,
}

impl Ratio {
    fn of(a: &Measured, b: &Measured) -> Self {
        Self {
            median: a.median_ns / b.median_ns,
            fastest: a.fastest_ns.zip(b.fastest_ns).map(|(a, b)| a / b),
        }
    }

    /// `1.52× (fastest samples 1.48×)`.
    fn describe(self) -> String {
        match self.fastest {
            Some(f) => format!("{:.2}× (fastest samples {f:.2}×)", self.median),
            None => format!("{:.2}×", self.median),
        }
    }

    /// Whether both ratios are at most `target`, in words.
    fn verdict(self, target: f64) -> &'static str {
        let within = |r: f64| r <= target;
        match (within(self.median), self.fastest.map(within)) {
            (true, Some(true) | None) => "met",
            (false, Some(true)) => "met by the fastest samples only",
            (true, Some(false)) => "met by the medians only",
            (false, _) => "**not met**",
        }
    }
}

/// What the report is made of.
struct Report<'a> {
    host: &'a Host,
    measured: &'a [Measured],
    paired: &'a [Paired],
    load_rbf: Load,
    load_step: Load,
}

impl Report<'_> {
    /// The benchmark `id` ([`require`] has checked it is there; this names it otherwise).
    fn get(&self, id: &str) -> Result<&Measured, Error> {
        self.measured
            .iter()
            .find(|m| m.id == id)
            .ok_or_else(|| format!("benchmark `{id}` missing from this run").into())
    }

    /// `on <host>, <load>` for a section measured by the `rbf` or `controller_step` program.
    fn conditions(&self, load: Load) -> String {
        format!("on {}, {}", self.host.describe(), load.describe())
    }

    fn render(&self, closed_loop: ClosedLoop) -> Result<String, Error> {
        let mut md = String::new();
        writeln!(
            md,
            "# Performance\n\nGenerated by `cargo xtask bench` (do not edit by hand) on {}. \
             Two criterion programs ran one after the other: `benches/benches/rbf.rs` \
             ({}) and `benches/benches/controller_step.rs` ({}); every section names the \
             load it was measured under. Absolute times on a shared machine move from run to \
             run, so every figure is also given as a ratio to a reference measured in the same \
             program run; the fastest of criterion's samples (the least disturbed by other \
             work on the host) is given beside each median.\n",
            self.host.describe(),
            self.load_rbf.describe(),
            self.load_step.describe(),
        )?;
        self.render_step(&mut md)?;
        self.render_floor(&mut md)?;
        self.render_batch(&mut md)?;
        self.render_pulp(&mut md)?;
        self.render_all(&mut md)?;
        writeln!(
            md,
            "## Closed loop\n\nThe paper scenario (model-based consistent law on the SEA plant, \
             1 kHz controller, RK4 with 10 substeps): **{:.0} simulated seconds per \
             wall-clock second** (release build, one variant; measured after the benchmarks, \
             on {}, load average {} at its start).\n",
            closed_loop.speed,
            self.host.describe(),
            closed_loop
                .load
                .map_or_else(|| "?".into(), |l| format!("{l:.2}")),
        )?;
        Ok(md)
    }

    /// The interleaved timing of `id` ([`read_paired`] has checked it is there).
    fn paired(&self, id: &str) -> Result<&Paired, Error> {
        self.paired
            .iter()
            .find(|p| p.id == id)
            .ok_or_else(|| format!("interleaved timing `{id}` missing from this run").into())
    }

    /// The whole `ImpedanceController::step` against the network's fused step.
    fn render_step(&self, md: &mut String) -> Result<(), Error> {
        let network = self.get(STEP_NETWORK)?;
        writeln!(
            md,
            "## The whole control step\n\n`ImpedanceController::step` on the paper's SEA plant \
             (task-level SEA, consistent form) and on the rigid arm, with the model-based and \
             the NN compensation (`ControllerSpec::default()`: the paper's grid of 256 nodes, \
             10 stacked weight rows), against the network's own predict-and-adapt step \
             (`RbfNet::predict_adapt` with the law's adaptation law, signals and weights) \
             measured in the same run, {}. `nn_staged_compensation` is the NN compensation \
             as the controller stages it: `estimate_staged` (the basis, then one pass over the \
             weights that predicts and writes the updated weights into a shadow block, \
             changing nothing), then `adapt` at commit (the shadow swapped in); the \
             network's fused step predicts and adapts in place, in one pass. Target: the NN law's whole step ≤ {TARGET_RATIO}× the network's step.\n",
            self.conditions(self.load_step),
        )?;
        let first = self.paired(STEP_NN_SEA)?;
        writeln!(
            md,
            "**Interleaved** ({} rounds of {} calls of each, alternating which goes first; \
             the ratio is the median over rounds of the two rounds' times, so a change of \
             load between benchmarks cancels):\n\n\
             | benchmark | / network step (median of round ratios) | fastest round | network's fastest round | target |\n\
             |---|---:|---:|---:|---|",
            first.rounds, first.calls_per_round,
        )?;
        for id in PAIRED_IDS {
            let p = self.paired(id)?;
            let target = if id == STEP_STAGED {
                "—"
            } else {
                p.verdict()
            };
            writeln!(
                md,
                "| `{id}` | **{:.2}×** | {} | {} | {target} |",
                p.median_ratio,
                fmt_time(p.fastest_ns),
                fmt_time(p.over_fastest_ns),
            )?;
        }
        writeln!(
            md,
            "\n**Criterion** (one benchmark after another; ratios of a median to the \
             network's median, and of the fastest samples):\n\n\
             | benchmark | median | fastest sample | / network step |\n\
             |---|---:|---:|---:|"
        )?;
        for id in [
            STEP_NETWORK,
            STEP_STAGED,
            STEP_NN_SEA,
            STEP_NN_RIGID,
            STEP_MODEL_SEA,
            STEP_MODEL_RIGID,
        ] {
            let m = self.get(id)?;
            writeln!(
                md,
                "| `{id}` | {} | {} | {} |",
                fmt_time(m.median_ns),
                m.fastest_ns.map_or_else(|| "—".into(), fmt_time),
                Ratio::of(m, network).describe()
            )?;
        }
        writeln!(md)?;
        for (plant, id) in [("SEA plant", STEP_NN_SEA), ("rigid arm", STEP_NN_RIGID)] {
            let r = Ratio::of(self.get(id)?, network);
            writeln!(
                md,
                "- NN law on the {plant}: whole step / network step = **{:.2}×** \
                 interleaved, {} by criterion; target ≤ {TARGET_RATIO}×: {} (interleaved), \
                 {} (criterion).",
                self.paired(id)?.median_ratio,
                r.describe(),
                self.paired(id)?.verdict(),
                r.verdict(TARGET_RATIO)
            )?;
        }
        let (nn_sea, staged) = (self.paired(STEP_NN_SEA)?, self.paired(STEP_STAGED)?);
        writeln!(
            md,
            "- Of the NN law's SEA step, the staged compensation is {:.2}× the network's step \
             (interleaved); the rest of the step (checks, signals, the law, the commit) is \
             the difference, ≈ {:.2}× the network's step.\n",
            staged.median_ratio,
            nn_sea.median_ratio - staged.median_ratio,
        )?;
        Ok(())
    }

    /// rbfnn against the C floor (`benches/csrc/floor.c`) of each instruction set the host
    /// has (`floor_<what>/<isa>/{rbfnn,c}`).
    fn render_floor(&self, md: &mut String) -> Result<(), Error> {
        writeln!(
            md,
            "## The network against its C floor\n\nThe same algorithms in plain C intrinsics \
             (`benches/csrc/floor.c`, built by the cc crate with -O3, one function per \
             instruction set, checked bit for bit against rbfnn by `cargo test -p benches`), \
             timed in the same run {}: the NN step on the direct path (256 scattered centres, \
             the stacked block of 10 rows) and the batch basis of 4,096 points × 256 nodes on \
             one core. Every instruction set of the floor this CPU has is measured. The ratio \
             the target is judged on is the interleaved one (rounds of each side alternating, \
             as for the whole step: the median of the round ratios); criterion's medians, \
             measured one after the other, are beside it. Target: rbfnn ≤ {TARGET_RATIO}× \
             the floor.\n",
            self.conditions(self.load_rbf),
        )?;
        let isas = self.host.floor_isas();
        if isas.is_empty() {
            writeln!(
                md,
                "This host has neither AVX2 + FMA nor AVX-512F: no C floor was measured.\n"
            )?;
            return Ok(());
        }
        writeln!(
            md,
            "| benchmark | instruction set | rbfnn / C interleaved (rounds × calls) | rbfnn median | C median | rbfnn / C by criterion | target |\n\
             |---|---|---:|---:|---:|---:|---|"
        )?;
        for isa in &isas {
            for what in [FLOOR_STEP, FLOOR_BATCH] {
                let rust = self.get(&format!("{what}/{isa}/rbfnn"))?;
                let c = self.get(&format!("{what}/{isa}/c"))?;
                let p = self.paired(&format!("{what}/{isa}/rbfnn"))?;
                writeln!(
                    md,
                    "| `{what}` | {isa} | **{:.2}×** ({} × {}) | {} | {} | {} | {} |",
                    p.median_ratio,
                    p.rounds,
                    p.calls_per_round,
                    fmt_time(rust.median_ns),
                    fmt_time(c.median_ns),
                    Ratio::of(rust, c).describe(),
                    p.verdict(),
                )?;
            }
        }
        if !isas.contains(&"avx512") {
            writeln!(
                md,
                "\nThis CPU has no AVX-512F: the AVX-512 path was not measured in this run."
            )?;
        }
        writeln!(md)?;
        Ok(())
    }

    /// `RbfNet::basis_batch_into` in M points/s, against the C floor's batch.
    fn render_batch(&self, md: &mut String) -> Result<(), Error> {
        let rate = |m: &Measured| BATCH_POINTS / m.median_ns * 1e3;
        let rbfnn = self.get(BATCH_RBFNN)?;
        writeln!(
            md,
            "## The batch path\n\n`RbfNet::basis_batch_into` of 4,096 points × 256 nodes \
             (scattered centres, D = 9) into the caller's matrix on one core, {}: **{:.2} M \
             points/s** (median; {} per batch). Target: ≥ {TARGET_BATCH} M points/s ({}), \
             within {TARGET_RATIO}× of the same-run C floor.\n",
            self.conditions(self.load_rbf),
            rate(rbfnn),
            fmt_time(rbfnn.median_ns),
            if rate(rbfnn) >= TARGET_BATCH {
                "met"
            } else {
                "**not met**"
            },
        )?;
        for isa in self.host.floor_isas() {
            let rust = self.get(&format!("{FLOOR_BATCH}/{isa}/rbfnn"))?;
            let c = self.get(&format!("{FLOOR_BATCH}/{isa}/c"))?;
            let p = self.paired(&format!("{FLOOR_BATCH}/{isa}/rbfnn"))?;
            writeln!(
                md,
                "- {isa}: rbfnn {:.2} M points/s, C floor {:.2} M points/s (criterion medians); \
                 rbfnn takes **{:.2}×** the C time interleaved ({} by criterion; fastest \
                 rounds {:.2} and {:.2} M points/s).",
                rate(rust),
                rate(c),
                p.median_ratio,
                Ratio::of(rust, c).describe(),
                BATCH_POINTS / p.fastest_ns * 1e3,
                BATCH_POINTS / p.over_fastest_ns * 1e3,
            )?;
        }
        writeln!(md)?;
        Ok(())
    }

    /// The pulp weight pass against rbfnn's hand-written one, and which holds the speed.
    fn render_pulp(&self, md: &mut String) -> Result<(), Error> {
        let (rbfnn, pulp) = (self.get(PASS_RBFNN)?, self.get(PASS_PULP)?);
        let r = Ratio::of(pulp, rbfnn);
        // Within 5 % either way is a tie: below what these runs resolve on a shared host.
        let verdict = if r.median <= 1.05 {
            if r.median < 0.95 {
                "pulp is faster than the hand-written kernel"
            } else {
                "pulp holds the speed of the hand-written kernel (within 5 %)"
            }
        } else {
            "the hand-written kernel holds the speed; pulp does not"
        };
        writeln!(
            md,
            "## pulp against the hand-written kernels\n\nThe weight pass of the NN step (10 \
             rows × 256 nodes: predictions with the weights on entry, then the update, rows in \
             groups of four sharing each load of `φ`), written once over pulp's `WithSimd` \
             (`benches/src/pulp_pass.rs`) and by rbfnn's per-instruction-set kernels \
             (`WeightBlock::predict_adapt`, which also checks its arguments and keeps the \
             block's scale), {}: rbfnn {}, pulp {}; pulp / rbfnn = {}. **Measured: {verdict}.** \
             (The pulp pass skips rbfnn's checks and scale bookkeeping, so the comparison \
             favours pulp.)\n",
            self.conditions(self.load_rbf),
            fmt_time(rbfnn.median_ns),
            fmt_time(pulp.median_ns),
            r.describe(),
        )?;
        Ok(())
    }

    /// Every benchmark of the run, each next to the straightforward baseline of its group
    /// (`…/naive…`, where the group has one).
    fn render_all(&self, md: &mut String) -> Result<(), Error> {
        writeln!(
            md,
            "## Every benchmark of the run\n\nMedians from criterion; where a group has one, \
             the speed-up over its straightforward baseline (nalgebra `DMatrix`, scalar `exp`, \
             an allocation per call) measured in the same run.\n\n\
             | benchmark | median | speed-up over the baseline of its group | fastest sample |\n\
             |---|---:|---:|---:|"
        )?;
        for m in self.measured {
            let group = m.id.split('/').next().unwrap_or("");
            let baseline = self
                .measured
                .iter()
                .find(|b| b.id.split('/').next() == Some(group) && b.id.contains("naive"))
                .map(|b| b.median_ns);
            let ratio = baseline.map_or_else(|| "—".into(), |b| format!("{:.1}×", b / m.median_ns));
            writeln!(
                md,
                "| `{}` | {} | {ratio} | {} |",
                m.id,
                fmt_time(m.median_ns),
                m.fastest_ns.map_or_else(|| "—".into(), fmt_time)
            )?;
        }
        writeln!(md)?;
        Ok(())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn m(id: &str, median_ns: f64) -> Measured {
        Measured {
            id: id.into(),
            median_ns,
            fastest_ns: Some(median_ns * 0.9),
        }
    }

    fn host(avx2: bool, avx512f: bool) -> Host {
        Host {
            cpu: "test CPU".into(),
            cores: 2,
            avx2,
            avx512f,
        }
    }

    /// A run holding every required id passes; one without the NN step (as after renaming
    /// its benchmark) fails with an error naming exactly that id.
    #[test]
    fn a_missing_benchmark_is_an_error_naming_it() {
        let ids = required_ids(&host(true, false));
        let all: Vec<Measured> = ids.iter().map(|id| m(id, 100.0)).collect();
        assert!(require(&all, &ids).is_ok());
        let renamed: Vec<Measured> = all
            .iter()
            .map(|x| match x.id.as_str() {
                STEP_NN_SEA => m("controller_step/nn_sea_renamed", 100.0),
                _ => x.clone(),
            })
            .collect();
        let err = require(&renamed, &ids).unwrap_err().to_string();
        assert!(err.contains(STEP_NN_SEA), "{err}");
        assert!(!err.contains(STEP_NN_RIGID), "{err}");
    }

    /// The interleaved timings, from the two programs' files: all read back; without one,
    /// the error names it; a missing file is an error too.
    #[test]
    fn a_missing_interleaved_timing_is_an_error_naming_it() {
        let entry = |id: &str| {
            format!(
                "{{\"id\":\"{id}\",\"over\":\"reference\",\"rounds\":3,\
                 \"calls_per_round\":10,\"median_ratio\":1.5,\"fastest_ns\":3.0,\
                 \"over_fastest_ns\":2.0}}"
            )
        };
        let ids = paired_ids(&host(true, false));
        let dir = std::env::temp_dir();
        let paths = ["rbf", "step"]
            .map(|p| dir.join(format!("xtask-paired-{p}-{}.json", std::process::id())));
        let (floors, steps): (Vec<&String>, Vec<&String>) =
            ids.iter().partition(|id| id.starts_with("floor_"));
        let list = |ids: &[&String]| {
            let all: Vec<String> = ids.iter().map(|id| entry(id)).collect();
            format!("[{}]", all.join(","))
        };
        fs::write(&paths[0], list(&floors)).unwrap();
        fs::write(&paths[1], list(&steps)).unwrap();
        let read = read_paired(&paths, &ids).unwrap();
        assert_eq!(read.len(), ids.len());
        assert_eq!(read[0].median_ratio, 1.5);
        fs::write(&paths[1], list(&steps[..2])).unwrap();
        let err = read_paired(&paths, &ids).unwrap_err().to_string();
        assert!(
            err.contains(STEP_STAGED) && !err.contains(STEP_NN_SEA),
            "{err}"
        );
        fs::write(&paths[0], list(&floors[1..])).unwrap();
        let err = read_paired(&paths, &ids).unwrap_err().to_string();
        assert!(
            err.contains(floors[0].as_str()) && !err.contains(floors[1].as_str()),
            "{err}"
        );
        for path in &paths {
            fs::remove_file(path).unwrap();
        }
        assert!(read_paired(&paths, &ids).is_err());
    }

    /// The floor ids follow the host's instruction sets: AVX2 only asks for avx2, an
    /// AVX-512 host for both, a host with neither for none.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_floor_ids_follow_the_hosts_instruction_sets() {
        let floor = |h: &Host| {
            required_ids(h)
                .into_iter()
                .filter(|id| id.starts_with("floor_"))
                .collect::<Vec<_>>()
        };
        assert_eq!(floor(&host(false, false)).len(), 0);
        let avx2 = floor(&host(true, false));
        assert_eq!(avx2.len(), 4);
        assert!(avx2.iter().all(|id| id.contains("/avx2/")));
        assert_eq!(floor(&host(true, true)).len(), 8);
        assert_eq!(paired_ids(&host(false, false)).len(), PAIRED_IDS.len());
        assert_eq!(paired_ids(&host(true, true)).len(), PAIRED_IDS.len() + 4);
    }

    /// The verdict of a ratio against its target: 1.2× meets 1.3×, 1.5× does not, and a
    /// median over the target with a fastest sample under it is said to be so.
    #[test]
    fn ratios_and_verdicts() {
        let (a, b) = (m("a", 120.0), m("b", 100.0));
        let r = Ratio::of(&a, &b);
        assert!((r.median - 1.2).abs() < 1e-12);
        assert_eq!(r.verdict(1.3), "met");
        assert_eq!(Ratio::of(&m("a", 150.0), &b).verdict(1.3), "**not met**");
        let mixed = Ratio {
            median: 1.4,
            fastest: Some(1.25),
        };
        assert_eq!(mixed.verdict(1.3), "met by the fastest samples only");
    }
}
