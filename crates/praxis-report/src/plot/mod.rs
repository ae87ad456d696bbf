//! Plots, drawn once for any plotters backend and written as SVG or PNG by the file's
//! extension.

/// Draw the mesh of an x–y chart (`$chart`, any coordinate kind) with the axis labels and
/// short tick labels; the line and scatter plots share it.
macro_rules! xy_axes {
    ($chart:expr, $x_label:expr, $y_label:expr) => {
        $chart
            .configure_mesh()
            .x_desc($x_label)
            .y_desc($y_label)
            .x_label_formatter(&|v| format_tick(*v))
            .y_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(|e| e.to_string())?
    };
}

/// Draw the legend of `$chart` at `$position`, boxed on a translucent white.
macro_rules! boxed_legend {
    ($chart:expr, $position:expr) => {
        $chart
            .configure_series_labels()
            .position($position)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?
    };
}

pub use self::box_plot::{BoxGroup, box_plot};
pub use self::hit_map::{HitMap, HitMark, hit_map};
pub use self::line_plot::{ErrorSeries, Series, error_bar_plot, line_plot};
pub use self::scatter_plot::{ScatterSeries, scatter_plot};

mod box_plot;
mod hit_map;
mod line_plot;
mod scatter_plot;

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{ReportError, write_atomic};

/// The frame of an x–y chart: its caption, margins and label areas.
pub(crate) fn xy_frame<'a, 'b, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(root);
    builder
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70);
    builder
}

/// Something drawable on any backend.
pub(crate) trait Figure {
    /// Draw on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// The series colours, in order: ten that stay apart (a plot of every learner has eight).
pub(crate) const COLORS: [RGBColor; 10] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(0, 0, 0),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(23, 190, 207),
];

static FONTS: Once = Once::new();

fn register_fonts() {
    FONTS.call_once(|| {
        // The embedded DejaVu Sans is a valid TrueType font; registration cannot fail on it.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Draw `figure` into `path`: PNG when the extension is `png`, SVG otherwise.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    figure: &impl Figure,
) -> Result<(), ReportError> {
    let plot_err = |why: String| ReportError::Plot {
        path: path.to_owned(),
        why,
    };
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    // Text is laid out with the embedded font on every backend.
    register_fonts();
    if png {
        let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            root.fill(&WHITE).map_err(|e| plot_err(e.to_string()))?;
            figure.draw(&root).map_err(plot_err)?;
            root.present().map_err(|e| plot_err(e.to_string()))?;
        }
        let mut bytes = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut bytes, size.0, size.1);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().map_err(|e| plot_err(e.to_string()))?;
            w.write_image_data(&rgb)
                .map_err(|e| plot_err(e.to_string()))?;
        }
        write_atomic(path, &bytes)
    } else {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE).map_err(|e| plot_err(e.to_string()))?;
            figure.draw(&root).map_err(plot_err)?;
            root.present().map_err(|e| plot_err(e.to_string()))?;
        }
        write_atomic(path, svg.as_bytes())
    }
}

/// The range of finite values, widened when empty or flat.
pub(crate) fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi <= lo {
        return (lo - 0.5, hi + 0.5);
    }
    (lo, hi)
}

/// A tick label with at most 4 significant digits (no `0.30000000000000004`).
pub(crate) fn format_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{:.*}", (3 - a.log10().floor() as i32).max(0) as usize, v);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        format!("{v:.2e}")
    }
}

/// The legend's corner or edge that covers the fewest of `points` (each in the unit square
/// of the plotting area, y up): the legend box spans about a third of the width and half of
/// the height.
pub(crate) fn legend_position(points: impl Iterator<Item = (f64, f64)>) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    // (position, x range, y range) of the box each position draws.
    let boxes = [
        (UpperRight, (0.65, 1.0), (0.5, 1.0)),
        (UpperLeft, (0.0, 0.35), (0.5, 1.0)),
        (LowerRight, (0.65, 1.0), (0.0, 0.5)),
        (LowerLeft, (0.0, 0.35), (0.0, 0.5)),
        (MiddleRight, (0.65, 1.0), (0.25, 0.75)),
        (MiddleLeft, (0.0, 0.35), (0.25, 0.75)),
        (UpperMiddle, (0.33, 0.67), (0.5, 1.0)),
        (LowerMiddle, (0.33, 0.67), (0.0, 0.5)),
    ];
    let mut counts = [0usize; 8];
    for (x, y) in points {
        for (k, (_, xr, yr)) in boxes.iter().enumerate() {
            if (xr.0..=xr.1).contains(&x) && (yr.0..=yr.1).contains(&y) {
                counts[k] += 1;
            }
        }
    }
    // The first of the least covered, in the order above (upper right when all are empty).
    let best = (0..boxes.len()).min_by_key(|&k| counts[k]).unwrap_or(0);
    boxes[best].0.clone()
}

/// Where `v` lies along the axis `lo..hi` (0 to 1), on a log scale when `log`.
pub(crate) fn unit(v: f64, lo: f64, hi: f64, log: bool) -> f64 {
    if log {
        (v.max(f64::MIN_POSITIVE).ln() - lo.ln()) / (hi.ln() - lo.ln())
    } else {
        (v - lo) / (hi - lo)
    }
}
