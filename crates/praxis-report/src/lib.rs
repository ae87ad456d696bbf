//! # praxis-report
//!
//! What a run leaves behind: a run folder with its resolved config and metrics
//! ([`RunDir`], files written atomically), and line plots a person can open ([`line_plot`],
//! SVG).
#![warn(missing_docs)]

use std::path::{Path, PathBuf};

use plotters::prelude::*;

/// Errors of writing reports.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The plotting backend failed.
    #[error("{path}: cannot draw the plot: {why}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// What failed.
        why: String,
    },
}

/// Write `data` to `path` through a temporary file renamed into place.
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), ReportError> {
    let io = |source| ReportError::Io {
        path: path.to_owned(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    std::fs::write(&tmp, data).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// A run folder: `config.txt` (resolved `key = value` lines), `metrics.csv`, plots, models.
#[derive(Debug, Clone)]
pub struct RunDir {
    path: PathBuf,
}

impl RunDir {
    /// Create (or reuse) the folder.
    pub fn create(path: &Path) -> Result<RunDir, ReportError> {
        std::fs::create_dir_all(path).map_err(|source| ReportError::Io {
            path: path.to_owned(),
            source,
        })?;
        Ok(RunDir {
            path: path.to_owned(),
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A file in the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Write the resolved config as `key = value` lines.
    pub fn write_config(&self, entries: &[(&str, String)]) -> Result<(), ReportError> {
        let text: String = entries
            .iter()
            .map(|(k, v)| format!("{k} = {v}\n"))
            .collect();
        write_atomic(&self.file("config.txt"), text.as_bytes())
    }

    /// Write a CSV table (header + rows) atomically.
    pub fn write_csv(
        &self,
        name: &str,
        header: &[&str],
        rows: &[Vec<f64>],
    ) -> Result<(), ReportError> {
        let mut text = header.join(",");
        text.push('\n');
        for r in rows {
            let cells: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        write_atomic(&self.file(name), text.as_bytes())
    }
}

/// One line of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// Draw line series as an SVG (log-scaled y when `log_y` and all y > 0).
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> Result<(), ReportError> {
    let plot_err = |e: String| ReportError::Plot {
        path: path.to_owned(),
        why: e,
    };
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    let log = log_y && y0 > 0.0;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_err(e.to_string()))?;
        let colors = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK];
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart.map_err(|e| plot_err(e.to_string()))?;
                chart
                    .configure_mesh()
                    .x_desc(x_label)
                    .y_desc(y_label)
                    .x_label_formatter(&|v| format_tick(*v))
                    .y_label_formatter(&|v| format_tick(*v))
                    .draw()
                    .map_err(|e| plot_err(e.to_string()))?;
                for (i, s) in series.iter().enumerate() {
                    let c = colors[i % colors.len()];
                    chart
                        .draw_series(LineSeries::new(
                            s.points.iter().copied().filter(|p| {
                                p.0.is_finite() && p.1.is_finite() && (!log || p.1 > 0.0)
                            }),
                            c.stroke_width(2),
                        ))
                        .map_err(|e| plot_err(e.to_string()))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(|e| plot_err(e.to_string()))?;
            }};
        }
        if log {
            draw!(builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()));
        } else {
            draw!(builder.build_cartesian_2d(x0..x1, y0..y1));
        }
        root.present().map_err(|e| plot_err(e.to_string()))?;
    }
    write_atomic(path, svg.as_bytes())
}

/// A tick label with at most 4 significant digits (no `0.30000000000000004`).
fn format_tick(v: f64) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(format_tick(0.30000000000000004), "0.3");
        assert_eq!(format_tick(50000.0), "50000");
        assert_eq!(format_tick(0.125), "0.125");
        assert_eq!(format_tick(1e-5), "1.00e-5");
    }

    #[test]
    fn plot_and_run_dir_write_real_files() {
        let dir = std::env::temp_dir().join(format!("praxis-report-{}", std::process::id()));
        let run = RunDir::create(&dir).unwrap();
        run.write_config(&[("seed", "3".into()), ("optimizer", "es".into())])
            .unwrap();
        assert_eq!(
            std::fs::read_to_string(run.file("config.txt")).unwrap(),
            "seed = 3\noptimizer = es\n"
        );
        run.write_csv("m.csv", &["a", "b"], &[vec![1.0, 2.5], vec![2.0, 0.5]])
            .unwrap();
        assert_eq!(
            std::fs::read_to_string(run.file("m.csv")).unwrap(),
            "a,b\n1,2.5\n2,0.5\n"
        );
        let s = Series {
            label: "loss".into(),
            points: (1..50).map(|i| (i as f64, 1.0 / i as f64)).collect(),
        };
        line_plot(
            &run.file("p.svg"),
            "loss",
            "evaluations",
            "loss (m)",
            &[s],
            true,
        )
        .unwrap();
        let svg = std::fs::read_to_string(run.file("p.svg")).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("<polyline") && svg.contains("loss"),
            "{}",
            &svg[..200.min(svg.len())]
        );
    }
}
