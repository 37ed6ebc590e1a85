//! The effort figures of `cargo xtask validate`: peak actuator command against accuracy (the
//! trade-off) and against the wall stiffness, for the accuracy-first and the bounded-effort
//! design of the consistent model law on the SEA plant (`docs/math.md` §3.5).

use std::path::Path;

use sea_sim::plot::{Panel, Panels, RGBColor, Series};

use crate::Error;
use crate::validate::{Row, row_num};

/// The sweeps the figures draw.
pub struct EffortRuns<'a> {
    /// Linear command filter over `ω_n × τ_c` (the accuracy-first design's family).
    pub linear: &'a [Row],
    /// Time-optimal filter over acceleration limit × `D_d`.
    pub bounded: &'a [Row],
    /// The accuracy-first design over wall stiffnesses.
    pub walls: &'a [Row],
    /// The bounded-effort design over wall stiffnesses.
    pub bounded_walls: &'a [Row],
}

/// Colours of successive series.
const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// `(x, log10(scale · y))` of each bounded run in `rows` (`log10 x` with `log_x`): effort and
/// accuracy span decades.
fn points(rows: &[&Row], x: &str, log_x: bool, y: &str, y_scale: f64) -> Vec<(f64, f64)> {
    rows.iter()
        .filter_map(|r| {
            let x = row_num(r, x)?;
            let x = if log_x { x.log10() } else { x };
            Some((x, (row_num(r, y)? * y_scale).log10()))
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
    let mut families: Vec<(String, Vec<&Row>)> = vec![(
        "linear filter, D_d = 4 (ω_n × τ_c)".into(),
        runs.linear.iter().collect(),
    )];
    let mut dampings: Vec<&String> = runs
        .bounded
        .iter()
        .filter_map(|r| r.get("damping"))
        .collect();
    let num = |d: &String| d.parse::<f64>().unwrap_or(f64::NAN);
    dampings.sort_by(|a, b| num(a).total_cmp(&num(b)));
    dampings.dedup();
    for d in dampings {
        let rows = runs
            .bounded
            .iter()
            .filter(|r| r.get("damping") == Some(d))
            .collect();
        families.push((format!("time-optimal filter, D_d = {d} (limits)"), rows));
    }
    let tradeoff_panel = |title: &str, y: &str, y_desc: &str, scale: f64| Panel {
        title: title.into(),
        x_desc: "log10 peak |τ| (N)".into(),
        y_desc: y_desc.into(),
        series: families
            .iter()
            .enumerate()
            .map(|(i, (label, rows))| {
                series(
                    label.clone(),
                    i,
                    points(rows, "max_command", true, y, scale),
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
                "impedance_residual_rel",
                "log10 residual (%)",
                1e2,
            ),
            tradeoff_panel(
                "free-space RMS tracking error",
                "tracking_rms_free_m",
                "log10 RMS error (mm)",
                1e3,
            ),
        ],
    }
    .write(dir, "effort-tradeoff")?;
    let designs = [
        ("accuracy-first (linear, ω_n = 500, D_d = 4)", runs.walls),
        (
            "bounded effort (time-optimal 320 m/s², onset K_1 schedule, D_d = 6)",
            runs.bounded_walls,
        ),
    ];
    let wall_panel = |title: &str, y: &str, y_desc: &str, scale: f64| Panel {
        title: title.into(),
        x_desc: "wall stiffness k_w (N/m)".into(),
        y_desc: y_desc.into(),
        series: designs
            .iter()
            .enumerate()
            .map(|(i, (label, rows))| {
                let rows: Vec<&Row> = rows.iter().collect();
                series(
                    (*label).into(),
                    i + 1,
                    points(&rows, "wall_stiffness", false, y, scale),
                    true,
                )
            })
            .collect(),
    };
    Panels {
        title: "Wall-stiffness sweep: model law, SEA plant (missing point = diverged)".into(),
        panels: vec![
            wall_panel(
                "impedance residual in contact",
                "impedance_residual_rel",
                "log10 residual (%)",
                1e2,
            ),
            wall_panel(
                "peak actuator command",
                "max_command",
                "log10 peak |τ| (N)",
                1.0,
            ),
        ],
    }
    .write(dir, "wall-sweep")?;
    Ok(
        "\n![Effort against accuracy](figures/effort-tradeoff.svg)\n\n\
        ![Wall-stiffness sweep](figures/wall-sweep.svg)\n"
            .into(),
    )
}
