//! Plots, drawn once for any plotters backend and written as SVG or PNG by the file's
//! extension.

pub use self::box_plot::{BoxGroup, box_plot};
pub use self::hit_map::{HitMap, HitMark, hit_map};
pub use self::line_plot::{ErrorSeries, Series, error_bar_plot, line_plot};

mod box_plot;
mod hit_map;
mod line_plot;

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{ReportError, write_atomic};

/// Something drawable on any backend.
pub(crate) trait Figure {
    /// Draw on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// The series colours, in order.
pub(crate) const COLORS: [RGBColor; 6] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(0, 0, 0),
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
