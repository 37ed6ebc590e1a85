//! Figures as SVG and PNG (`plotters`; text in the bundled DejaVu Sans, no system fonts
//! needed): the supplement's Figure 1, redrawn from two traces (with and without SEA): `x` and
//! `y` against the desired trajectory, the position error, and the interaction force; and any
//! stack of x–y panels ([`Panels`]), e.g. the effort trade-off of `cargo xtask validate`.

use std::io;
use std::ops::Range;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

pub use plotters::style::RGBColor;

use crate::output::{publish, write_atomic};
use crate::trace::TraceRow;

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`), subset to Latin-1,
/// Greek, combining marks, punctuation, arrows and mathematical operators by
/// `tools/subset_font.sh` (100 KB instead of 760 KB; other characters draw as a box).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");
/// Pixel width of a figure, and height per panel.
const WIDTH: u32 = 1000;
const PANEL_HEIGHT: u32 = 300;

/// Makes the bundled font the `sans-serif` family (once).
fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font; a failure would only lose the text.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One series of a panel: label, colour, points, drawn as a line or as markers.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Markers at the points (a scatter) instead of a line through them.
    pub markers: bool,
}

/// One panel: title, axis descriptions, series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// x-axis description, with its unit.
    pub x_desc: String,
    /// y-axis description, with its unit.
    pub y_desc: String,
    /// The series.
    pub series: Vec<Series>,
}

/// A figure: panels stacked vertically under a title.
#[derive(Debug, Clone, PartialEq)]
pub struct Panels {
    /// Caption above the figure.
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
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
    /// The four panels of Figure 1.
    pub fn panels(&self) -> Panels {
        let series = |rows: &[TraceRow<2>], f: &dyn Fn(&TraceRow<2>) -> f64| {
            rows.iter().map(|r| (r.t, f(r))).collect::<Vec<_>>()
        };
        let curve = |label: &str, colour, points| Series {
            label: label.to_owned(),
            colour,
            points,
            markers: false,
        };
        let (sea, rigid) = (self.sea, self.rigid);
        let time = || "t (s)".to_owned();
        let axis = |i: usize, name: &str| Panel {
            title: format!("end-effector {name} against desired"),
            x_desc: time(),
            y_desc: format!("{name} (m)"),
            series: vec![
                curve("desired", BLACK, series(sea, &|r| r.x_d[i])),
                curve("with SEA", BLUE, series(sea, &|r| r.x[i])),
                curve("without SEA", RED, series(rigid, &|r| r.x[i])),
            ],
        };
        let error = |rows: &[TraceRow<2>], i: usize| series(rows, &|r| r.x[i] - r.x_d[i]);
        let panels = vec![
            axis(0, "x"),
            axis(1, "y"),
            Panel {
                title: "position error e = x - x_d".to_owned(),
                x_desc: time(),
                y_desc: "error (m)".to_owned(),
                series: vec![
                    curve("e_x with SEA", BLUE, error(sea, 0)),
                    curve("e_y with SEA", CYAN, error(sea, 1)),
                    curve("e_x without SEA", RED, error(rigid, 0)),
                    curve("e_y without SEA", MAGENTA, error(rigid, 1)),
                ],
            },
            Panel {
                title: "interaction force |τ_f|".to_owned(),
                x_desc: time(),
                y_desc: "force (N)".to_owned(),
                series: vec![
                    curve("with SEA", BLUE, series(sea, &|r| r.force.norm())),
                    curve("without SEA", RED, series(rigid, &|r| r.force.norm())),
                ],
            },
        ];
        Panels {
            title: self.title.clone(),
            panels,
        }
    }

    /// Writes `<stem>.svg` and `<stem>.png` into `dir`, each atomically.
    pub fn write(&self, dir: &Path, stem: &str) -> io::Result<()> {
        self.panels().write(dir, stem)
    }
}

impl Panels {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(&self.title, ("sans-serif", 26)).map_err(err)?;
        let panels = &self.panels;
        for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
            let (x, y) = bounds(&panel.series);
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x, y)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(panel.x_desc.as_str())
                .y_desc(panel.y_desc.as_str())
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 16))
                .draw()
                .map_err(err)?;
            for c in &panel.series {
                let colour = c.colour;
                let points = c
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite());
                let drawn = if c.markers {
                    chart.draw_series(points.map(|p| Circle::new(p, 5, colour.filled())))
                } else {
                    chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))
                };
                let markers = c.markers;
                drawn.map_err(err)?.label(c.label.as_str()).legend(
                    move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                        if markers {
                            Circle::new((x + 12, y), 5, colour.filled()).into_dyn()
                        } else {
                            PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                                .into_dyn()
                        }
                    },
                );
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
        let size = (WIDTH, PANEL_HEIGHT * self.panels.len().max(1) as u32);
        let mut svg = String::new();
        self.draw(&SVGBackend::with_string(&mut svg, size).into_drawing_area())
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
        self.draw(&BitMapBackend::new(tmp.path(), size).into_drawing_area())
            .map_err(to_io)?;
        publish(tmp, &dir.join(format!("{stem}.png")))
    }
}

/// The x and y ranges over all finite points, with margins ([`padded`]), never empty.
fn bounds(series: &[Series]) -> (Range<f64>, Range<f64>) {
    let points = series
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x, mut y) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for &(px, py) in points {
        x = (x.0.min(px), x.1.max(px));
        y = (y.0.min(py), y.1.max(py));
    }
    (padded(x, 0.05), padded(y, 0.4))
}

/// `lo..hi` widened by 5 % below and `top` above (room for the legend; at least 1e-6), or
/// `0..1` when empty.
fn padded((lo, hi): (f64, f64), top: f64) -> Range<f64> {
    let (lo, hi) = if lo > hi { (0.0, 1.0) } else { (lo, hi) };
    let span = (hi - lo).max(1e-6);
    lo - 0.05 * span..hi + top * span
}

#[cfg(test)]
mod font_tests {
    use ab_glyph::{Font, FontRef};

    /// The subset font has a glyph for every character its ranges promise (the figures' text
    /// uses Latin letters, digits, Greek, `·`, `×`, `²`, `…`, `−`, `‖`, dots above), and none
    /// outside them.
    #[test]
    fn subset_font_covers_its_ranges() {
        let font = FontRef::try_from_slice(super::FONT).expect("a valid TrueType font");
        let promised = (' '..='~')
            .chain('À'..='ÿ')
            .chain('Α'..='Ω')
            .filter(|&c| c != '\u{3a2}') // no capital final sigma in Unicode
            .chain('α'..='ω')
            .chain("ϑφ·×²³µ°±…−‖≤≥≈∞∂∇√∑∫→←\u{307}\u{308}ₓ⁻¹".chars());
        for c in promised {
            assert_ne!(
                font.glyph_id(c).0,
                0,
                "no glyph for {c:?} (U+{:04X})",
                c as u32
            );
        }
        assert_eq!(font.glyph_id('中').0, 0, "a character outside the subset");
    }
}
