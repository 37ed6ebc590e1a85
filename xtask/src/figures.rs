//! The effort figures of `cargo xtask validate`: peak actuator command against accuracy (the
//! trade-off) and against the wall stiffness, for the accuracy-first and the bounded-effort
//! design of the consistent model law on the SEA plant (`docs/math.md` §3.5).

use std::path::Path;

use sea_sim::plot::{Panel, Panels, RGBColor, Series};

use sea_sim::scenario::VariantSummary;

use crate::Error;
use crate::experiment::{Outcome, Run};

/// The sweeps the figures draw.
pub struct EffortRuns<'a> {
    /// Linear command filter over `ω_n × τ_c` (the accuracy-first design's family).
    pub linear: &'a Outcome,
    /// Time-optimal filter over acceleration limit × `D_d`.
    pub bounded: &'a Outcome,
    /// The accuracy-first design over wall stiffnesses.
    pub walls: &'a Outcome,
    /// The bounded-effort design over wall stiffnesses.
    pub bounded_walls: &'a Outcome,
}

/// A figure's coordinate: a sweep parameter or a metric of a stable run.
#[derive(Clone, Copy)]
enum Axis {
    Param(&'static str),
    Metric(fn(&VariantSummary) -> Option<f64>),
}

impl Axis {
    fn of(self, o: &Outcome, r: &Run) -> Option<f64> {
        match self {
            Axis::Param(name) => o.param(r, name),
            Axis::Metric(f) => r.summary.stable.then(|| f(&r.summary)).flatten(),
        }
    }
}

const PEAK: Axis = Axis::Metric(|s| Some(s.metrics.max_command));
const RESIDUAL: Axis = Axis::Metric(|s| s.metrics.impedance_residual_rel);
const FREE: Axis = Axis::Metric(|s| s.metrics.tracking_rms_free_m);

/// Colours of successive series.
const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// `(x, log10(scale · y))` of each stable run in `runs` (`log10 x` with `log_x`): effort and
/// accuracy span decades.
fn points(
    o: &Outcome,
    runs: &[&Run],
    x: Axis,
    log_x: bool,
    y: Axis,
    y_scale: f64,
) -> Vec<(f64, f64)> {
    runs.iter()
        .filter_map(|r| {
            let x = x.of(o, r)?;
            let x = if log_x { x.log10() } else { x };
            Some((x, (y.of(o, r)? * y_scale).log10()))
        })
        .collect()
}

fn series(label: String, colour: usize, points: Vec<(f64, f64)>, markers: bool) -> Series {
    Series {
        label,
        colour: PALETTE[colour % PALETTE.len()],
        points,
        markers,
    }
}

/// Writes `effort-tradeoff` and `wall-sweep` (SVG and PNG) into `dir`; returns the markdown
/// that shows them.
pub fn effort(dir: &Path, runs: &EffortRuns) -> Result<String, Error> {
    std::fs::create_dir_all(dir)?;
    let mut families: Vec<(String, &Outcome, Vec<&Run>)> = vec![(
        "linear filter, D_d = 4 (ω_n × τ_c)".into(),
        runs.linear,
        runs.linear.runs.iter().collect(),
    )];
    let b = runs.bounded;
    let mut dampings: Vec<f64> = b
        .runs
        .iter()
        .filter_map(|r| b.param(r, "damping"))
        .collect();
    dampings.sort_by(f64::total_cmp);
    dampings.dedup();
    for d in dampings {
        let rows = b
            .runs
            .iter()
            .filter(|r| b.param(r, "damping") == Some(d))
            .collect();
        families.push((format!("time-optimal filter, D_d = {d} (limits)"), b, rows));
    }
    let tradeoff_panel = |title: &str, y: Axis, y_desc: &str, scale: f64| Panel {
        title: title.into(),
        x_desc: "log10 peak |τ| (N)".into(),
        y_desc: y_desc.into(),
        series: families
            .iter()
            .enumerate()
            .map(|(i, (label, o, rows))| {
                series(
                    label.clone(),
                    i,
                    points(o, rows, PEAK, true, y, scale),
                    true,
                )
            })
            .collect(),
    };
    Panels {
        title: "Effort against accuracy: model law, SEA plant, 500 N/m wall".into(),
        panels: vec![
            tradeoff_panel(
                "impedance residual in contact",
                RESIDUAL,
                "log10 residual (%)",
                1e2,
            ),
            tradeoff_panel(
                "free-space RMS tracking error",
                FREE,
                "log10 RMS error (mm)",
                1e3,
            ),
        ],
    }
    .write(dir, "effort-tradeoff")?;
    let designs = [
        ("accuracy-first (linear, ω_n = 1020, D_d = 4)", runs.walls),
        (
            "bounded effort (time-optimal 320 m/s², onset K_1 schedule, D_d = 6)",
            runs.bounded_walls,
        ),
    ];
    let wall_panel = |title: &str, y: Axis, y_desc: &str, scale: f64| Panel {
        title: title.into(),
        x_desc: "wall stiffness k_w (N/m)".into(),
        y_desc: y_desc.into(),
        series: designs
            .iter()
            .enumerate()
            .map(|(i, (label, o))| {
                let rows: Vec<&Run> = o.runs.iter().collect();
                let x = Axis::Param("wall_stiffness");
                series(
                    (*label).into(),
                    i + 1,
                    points(o, &rows, x, false, y, scale),
                    true,
                )
            })
            .collect(),
    };
    Panels {
        title: "Wall-stiffness sweep: model law, SEA plant (missing point = unstable)".into(),
        panels: vec![
            wall_panel(
                "impedance residual in contact",
                RESIDUAL,
                "log10 residual (%)",
                1e2,
            ),
            wall_panel("peak actuator command", PEAK, "log10 peak |τ| (N)", 1.0),
        ],
    }
    .write(dir, "wall-sweep")?;
    Ok(
        "\n![Effort against accuracy](figures/effort-tradeoff.svg)\n\n\
        ![Wall-stiffness sweep](figures/wall-sweep.svg)\n"
            .into(),
    )
}
