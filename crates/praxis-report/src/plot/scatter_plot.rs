//! Scatter plots: one colour per series, each point a marker with a short tag beside it.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{COLORS, Figure, extent, format_tick, legend_position, render, unit, xy_frame};
use crate::ReportError;

/// One series of a scatter plot.
#[derive(Debug, Clone)]
pub struct ScatterSeries {
    /// Legend label.
    pub label: String,
    /// Points (x, y, tag): the tag is written beside the marker (empty: none).
    pub points: Vec<(f64, f64, String)>,
}

struct ScatterPlot<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [ScatterSeries],
}

/// Draw a scatter plot; each axis is log-scaled when all its values are positive and span
/// a decade or more (the Pareto view of cost against error spans several). SVG or PNG by
/// extension.
pub fn scatter_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[ScatterSeries],
) -> Result<(), ReportError> {
    let fig = ScatterPlot {
        title,
        x_label,
        y_label,
        series,
    };
    render(path, (800, 500), &fig)
}

/// The axis range, widened a little, and whether it is drawn log-scaled.
fn axis(values: impl Iterator<Item = f64> + Clone) -> (f64, f64, bool) {
    let (lo, hi) = extent(values.clone());
    let positive = values.filter(|v| v.is_finite()).all(|v| v > 0.0);
    if positive && lo > 0.0 && hi / lo >= 10.0 {
        (lo / 1.5, hi * 1.5, true)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad, false)
    }
}

impl Figure for ScatterPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        };
        let (x0, x1, log_x) = axis(pts().map(|p| p.0));
        let (y0, y1, log_y) = axis(pts().map(|p| p.1));
        let legend =
            legend_position(pts().map(|p| (unit(p.0, x0, x1, log_x), unit(p.1, y0, y1, log_y))));
        let mut builder = xy_frame(root, self.title);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart.map_err(|e| e.to_string())?;
                xy_axes!(chart, self.x_label, self.y_label);
                for (i, s) in self.series.iter().enumerate() {
                    let c = COLORS[i % COLORS.len()];
                    let marks = s
                        .points
                        .iter()
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .filter(|p| (!log_x || p.0 > 0.0) && (!log_y || p.1 > 0.0))
                        .map(|(x, y, tag)| {
                            EmptyElement::at((*x, *y))
                                + Circle::new((0, 0), 5, c.filled())
                                + Text::new(tag.clone(), (7, -14), ("sans-serif", 13).into_font())
                        });
                    chart
                        .draw_series(marks)
                        .map_err(|e| e.to_string())?
                        .label(s.label.clone())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
                }
                boxed_legend!(chart, legend.clone());
            }};
        }
        match (log_x, log_y) {
            (true, true) => {
                draw!(builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale()))
            }
            (true, false) => draw!(builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)),
            (false, true) => draw!(builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale())),
            (false, false) => draw!(builder.build_cartesian_2d(x0..x1, y0..y1)),
        }
        Ok(())
    }
}
