//! The supplement's Figure 1, redrawn from two traces (with and without SEA): `x` and `y`
//! against the desired trajectory, the position error, and the interaction force, as SVG and
//! PNG (`plotters`; text in the bundled DejaVu Sans, no system fonts needed).

use std::io;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::output::{publish, write_atomic};
use crate::trace::TraceRow;

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Pixel size of a figure.
const SIZE: (u32, u32) = (1000, 1200);

/// Makes the bundled font the `sans-serif` family (once).
fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font; a failure would only lose the text.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One curve: label, colour, points.
struct Curve {
    label: String,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
}

/// One panel: title, y-axis description, curves, optional horizontal line (value, label).
struct Panel {
    title: String,
    y_desc: &'static str,
    curves: Vec<Curve>,
}

/// `(sea, rigid)`: the two traces of Figure 1, each labelled.
pub struct Figure<'a> {
    /// Caption above the figure.
    pub title: String,
    /// Trace with SEA.
    pub sea: &'a [TraceRow<2>],
    /// Trace without SEA (rigid actuator).
    pub rigid: &'a [TraceRow<2>],
}

impl Figure<'_> {
    fn panels(&self) -> Vec<Panel> {
        let series = |rows: &[TraceRow<2>], f: &dyn Fn(&TraceRow<2>) -> f64| {
            rows.iter().map(|r| (r.t, f(r))).collect::<Vec<_>>()
        };
        let curve = |label: &str, colour, points| Curve {
            label: label.to_owned(),
            colour,
            points,
        };
        let (sea, rigid) = (self.sea, self.rigid);
        let axis = |i: usize, name: &str| Panel {
            title: format!("end-effector {name} against desired"),
            y_desc: if i == 0 { "x (m)" } else { "y (m)" },
            curves: vec![
                curve("desired", BLACK, series(sea, &|r| r.x_d[i])),
                curve("with SEA", BLUE, series(sea, &|r| r.x[i])),
                curve("without SEA", RED, series(rigid, &|r| r.x[i])),
            ],
        };
        let error = |rows: &[TraceRow<2>], i: usize| series(rows, &|r| r.x[i] - r.x_d[i]);
        vec![
            axis(0, "x"),
            axis(1, "y"),
            Panel {
                title: "position error e = x - x_d".to_owned(),
                y_desc: "error (m)",
                curves: vec![
                    curve("e_x with SEA", BLUE, error(sea, 0)),
                    curve("e_y with SEA", CYAN, error(sea, 1)),
                    curve("e_x without SEA", RED, error(rigid, 0)),
                    curve("e_y without SEA", MAGENTA, error(rigid, 1)),
                ],
            },
            Panel {
                title: "interaction force |τ_f|".to_owned(),
                y_desc: "force (N)",
                curves: vec![
                    curve("with SEA", BLUE, series(sea, &|r| r.force.norm())),
                    curve("without SEA", RED, series(rigid, &|r| r.force.norm())),
                ],
            },
        ]
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(&self.title, ("sans-serif", 26)).map_err(err)?;
        let panels = self.panels();
        for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(&panels) {
            let (t_max, lo, hi) = bounds(&panel.curves);
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..t_max, lo..hi)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .y_desc(panel.y_desc)
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 16))
                .draw()
                .map_err(err)?;
            for c in &panel.curves {
                let colour = c.colour;
                chart
                    .draw_series(LineSeries::new(
                        c.points.iter().copied(),
                        colour.stroke_width(2),
                    ))
                    .map_err(err)?
                    .label(c.label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font(("sans-serif", 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)
    }

    /// Writes `<stem>.svg` and `<stem>.png` into `dir`, each atomically.
    pub fn write(&self, dir: &Path, stem: &str) -> io::Result<()> {
        register();
        let to_io = |e: String| io::Error::other(format!("plotting {stem}: {e}"));
        let mut svg = String::new();
        self.draw(&SVGBackend::with_string(&mut svg, SIZE).into_drawing_area())
            .map_err(to_io)?;
        write_atomic(&dir.join(format!("{stem}.svg")), |w| {
            io::Write::write_all(w, svg.as_bytes())
        })?;
        // The PNG encoder writes to a path (and picks the format by its extension): render into
        // a temporary `.png` beside the target, then rename it over the target.
        let tmp = tempfile::Builder::new()
            .prefix(".sea-sim-")
            .suffix(".png")
            .tempfile_in(dir)?;
        self.draw(&BitMapBackend::new(tmp.path(), SIZE).into_drawing_area())
            .map_err(to_io)?;
        publish(tmp, &dir.join(format!("{stem}.png")))
    }
}

/// `(t_max, y_lo, y_hi)` over all curves, with a 5 % margin and a non-empty range.
fn bounds(curves: &[Curve]) -> (f64, f64, f64) {
    let points = curves.iter().flat_map(|c| c.points.iter());
    let (mut t_max, mut lo, mut hi) = (0.0_f64, f64::INFINITY, f64::NEG_INFINITY);
    for &(t, y) in points.filter(|(t, y)| t.is_finite() && y.is_finite()) {
        t_max = t_max.max(t);
        lo = lo.min(y);
        hi = hi.max(y);
    }
    if lo > hi {
        (lo, hi) = (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-6);
    (t_max.max(1e-3), lo - pad, hi + pad)
}
