//! Box plots of several series at several categories (e.g. two methods at checkpoint epochs).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{COLORS, Figure, extent, format_tick, render};
use crate::ReportError;

/// The samples of every series at one category.
#[derive(Debug, Clone)]
pub struct BoxGroup {
    /// The category's label (on the x axis).
    pub label: String,
    /// One sample set per series, in the order of the series names.
    pub samples: Vec<Vec<f64>>,
}

struct BoxPlot<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [&'a str],
    groups: &'a [BoxGroup],
}

/// Quartiles by linear interpolation of the sorted samples.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    sorted[i] + f * (next - sorted[i])
}

/// Draw Tukey box plots: box from the first to the third quartile, median line, whiskers
/// to the furthest samples within 1.5 IQR, samples beyond them as circles (outliers).
pub fn box_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[&str],
    groups: &[BoxGroup],
) -> Result<(), ReportError> {
    render(
        path,
        (800, 500),
        &BoxPlot {
            title,
            x_label,
            y_label,
            series,
            groups,
        },
    )
}

impl Figure for BoxPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (y0, y1) = extent(
            self.groups
                .iter()
                .flat_map(|g| g.samples.iter().flatten().copied()),
        );
        let pad = 0.05 * (y1 - y0);
        let n = self.groups.len().max(1) as f64;
        let labels: Vec<String> = self.groups.iter().map(|g| g.label.clone()).collect();
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..n - 0.5, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .y_max_light_lines(1)
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .x_labels(self.groups.len().max(1))
            .x_label_formatter(&|v| {
                let i = v.round();
                if (v - i).abs() < 1e-6 && i >= 0.0 {
                    labels.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(|e| e.to_string())?;
        let k = self.series.len().max(1) as f64;
        let width = 0.7 / k;
        for (s, name) in self.series.iter().enumerate() {
            let c = COLORS[s % COLORS.len()];
            let mut first = true;
            for (g, group) in self.groups.iter().enumerate() {
                let Some(samples) = group.samples.get(s) else {
                    continue;
                };
                let mut v: Vec<f64> = samples.iter().copied().filter(|x| x.is_finite()).collect();
                if v.is_empty() {
                    continue;
                }
                v.sort_by(f64::total_cmp);
                let (q1, med, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
                let iqr = q3 - q1;
                let (lo_fence, hi_fence) = (q1 - 1.5 * iqr, q3 + 1.5 * iqr);
                let lo = v
                    .iter()
                    .copied()
                    .find(|&x| x >= lo_fence)
                    .unwrap_or(q1)
                    .min(q1);
                let hi = v
                    .iter()
                    .rev()
                    .copied()
                    .find(|&x| x <= hi_fence)
                    .unwrap_or(q3)
                    .max(q3);
                let xc = g as f64 - 0.35 + width * (s as f64 + 0.5);
                let (xl, xr) = (xc - width * 0.4, xc + width * 0.4);
                let boxed = chart
                    .draw_series([Rectangle::new([(xl, q1), (xr, q3)], c.mix(0.25).filled())])
                    .map_err(|e| e.to_string())?;
                if first {
                    boxed.label(name.to_string()).legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 15, y + 5)], c.mix(0.5).filled())
                    });
                    first = false;
                }
                let lines = [
                    vec![(xl, q1), (xr, q1), (xr, q3), (xl, q3), (xl, q1)],
                    vec![(xl, med), (xr, med)],
                    vec![(xc, q3), (xc, hi)],
                    vec![(xc, q1), (xc, lo)],
                    vec![(xc - width * 0.2, hi), (xc + width * 0.2, hi)],
                    vec![(xc - width * 0.2, lo), (xc + width * 0.2, lo)],
                ];
                chart
                    .draw_series(
                        lines
                            .into_iter()
                            .map(|l| PathElement::new(l, c.stroke_width(2))),
                    )
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(
                        v.iter()
                            .filter(|&&x| x < lo || x > hi)
                            .map(|&x| Circle::new((xc, x), 4, c.stroke_width(1))),
                    )
                    .map_err(|e| e.to_string())?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    }
}
