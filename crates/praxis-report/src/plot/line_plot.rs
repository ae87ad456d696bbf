//! Line plots, optionally with error bars.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{COLORS, Figure, extent, format_tick, legend_position, render, unit, xy_frame};
use crate::ReportError;

/// One line of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// One line with an error bar (± one standard deviation, say) at each point.
#[derive(Debug, Clone)]
pub struct ErrorSeries {
    /// Legend label.
    pub label: String,
    /// Points (x, y, error).
    pub points: Vec<(f64, f64, f64)>,
    /// Draw an error bar at every `bar_every`-th point (1: all).
    pub bar_every: usize,
}

struct LinePlot<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: Vec<ErrorSeries>,
    log_y: bool,
}

/// Draw line series (log-scaled y when `log_y`, all y > 0 and they span a decade or more);
/// SVG or PNG by extension.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> Result<(), ReportError> {
    let series = series
        .iter()
        .map(|s| ErrorSeries {
            label: s.label.clone(),
            points: s.points.iter().map(|&(x, y)| (x, y, 0.0)).collect(),
            bar_every: 0,
        })
        .collect();
    let fig = LinePlot {
        title,
        x_label,
        y_label,
        series,
        log_y,
    };
    render(path, (800, 500), &fig)
}

/// Draw lines with error bars (the bars span y ± error); SVG or PNG by extension.
pub fn error_bar_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[ErrorSeries],
    log_y: bool,
) -> Result<(), ReportError> {
    let fig = LinePlot {
        title,
        x_label,
        y_label,
        series: series.to_vec(),
        log_y,
    };
    render(path, (800, 500), &fig)
}

impl Figure for LinePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        };
        let (x0, x1) = extent(pts().map(|p| p.0));
        let (mut y0, mut y1) = extent(pts().flat_map(|p| [p.1 - p.2.abs(), p.1 + p.2.abs()]));
        // A log axis within one decade gets no tick labels: draw those linearly.
        let log = self.log_y && y0 > 0.0 && y1 / y0 >= 10.0;
        if !log {
            let pad = 0.03 * (y1 - y0);
            (y0, y1) = (y0 - pad, y1 + pad);
        }
        // The legend goes where the lines pass least (each segment sampled along its length).
        let legend = legend_position(self.series.iter().flat_map(|s| {
            let at = |p: &(f64, f64, f64)| (unit(p.0, x0, x1, false), unit(p.1, y0, y1, log));
            s.points
                .windows(2)
                .filter(|w| w.iter().all(|p| p.0.is_finite() && p.1.is_finite()))
                .flat_map(move |w| {
                    let (a, b) = (at(&w[0]), at(&w[1]));
                    (0..=16).map(move |k| {
                        let t = k as f64 / 16.0;
                        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                    })
                })
                .chain(
                    s.points
                        .iter()
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .map(at),
                )
                .collect::<Vec<_>>()
        }));
        let mut builder = xy_frame(root, self.title);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart.map_err(|e| e.to_string())?;
                xy_axes!(chart, self.x_label, self.y_label);
                for (i, s) in self.series.iter().enumerate() {
                    let c = COLORS[i % COLORS.len()];
                    let ok = |y: f64| y.is_finite() && (!log || y > 0.0);
                    chart
                        .draw_series(LineSeries::new(
                            s.points
                                .iter()
                                .filter(|p| p.0.is_finite() && ok(p.1))
                                .map(|p| (p.0, p.1)),
                            c.stroke_width(2),
                        ))
                        .map_err(|e| e.to_string())?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                        });
                    if s.bar_every > 0 {
                        let bars = s
                            .points
                            .iter()
                            .step_by(s.bar_every)
                            .filter(|p| p.0.is_finite() && ok(p.1) && p.2.is_finite())
                            .map(|&(x, y, e)| {
                                let lo = if log {
                                    (y - e.abs()).max(y * 1e-3)
                                } else {
                                    y - e.abs()
                                };
                                PathElement::new(vec![(x, lo), (x, y + e.abs())], c.stroke_width(1))
                            });
                        chart.draw_series(bars).map_err(|e| e.to_string())?;
                    }
                }
                boxed_legend!(chart, legend.clone());
            }};
        }
        if log {
            draw!(builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()));
        } else {
            draw!(builder.build_cartesian_2d(x0..x1, y0..y1));
        }
        Ok(())
    }
}
