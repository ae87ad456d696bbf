//! # praxis-report
//!
//! What a run leaves behind: a run folder with its resolved config and metrics
//! ([`RunDir`], files written atomically) — the one config codec of every learner
//! ([`config_codec`]: `config.txt` as TOML through serde) and typed CSV records
//! ([`write_records`] / [`read_records`]: a serde struct per row, read back by name) — and
//! plots a person can open — line plots with
//! optional error bars ([`line_plot`], [`error_bar_plot`]), tagged scatter plots
//! ([`scatter_plot`]), box plots ([`box_plot`]) and a
//! target-square hit map ([`hit_map`]) — as SVG or PNG by the file's extension (PNG text is
//! drawn with the embedded DejaVu Sans font, so no system fonts are needed).
#![warn(missing_docs)]

use std::path::{Path, PathBuf};

pub use self::csv_table::{
    NumberRow, append_records, header_of, read_number_rows, read_records, read_records_torn_tail,
    write_records,
};
pub use self::plot::{
    BoxGroup, ErrorSeries, HitMap, HitMark, ScatterSeries, Series, box_plot, error_bar_plot,
    hit_map, line_plot, scatter_plot,
};
pub use self::run_dir::{
    CONFIG_FILE, ChangedSetting, MANIFEST_FILE, RunDir, RunMode, STATUS_FILE, changed_settings,
    check_start, holds_run, remove_run, resume_config, timestamp,
};

pub mod config_codec;
mod csv_table;
mod plot;
mod run_dir;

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
    /// A CSV table that cannot be written or read back as the run wrote it.
    #[error("{path}{}: {why}", line.map_or(String::new(), |l| format!(":{l}")))]
    BadCsv {
        /// The file.
        path: PathBuf,
        /// The line, when known.
        line: Option<u64>,
        /// What is wrong.
        why: String,
    },
    /// A config that cannot be written or read.
    #[error("{file}{}: {why}", line.map_or(String::new(), |l| format!(":{l}")))]
    BadConfig {
        /// The file (or `--set`, `defaults`).
        file: String,
        /// The line, when known.
        line: Option<usize>,
        /// What is wrong.
        why: String,
    },
    /// A new run asked for a folder that holds one.
    #[error(
        "{path} already holds a run (config.txt): choose another --out, pass --overwrite to replace it, or --resume where the command has it"
    )]
    RunExists {
        /// The folder.
        path: PathBuf,
    },
    /// `--overwrite` on a folder that holds files its run did not write: nothing is removed.
    #[error(
        "{path}: --overwrite removes only the files its run wrote (files.txt), but the folder also holds {}; move them away or choose another --out",
        names.join(", ")
    )]
    ForeignFiles {
        /// The folder.
        path: PathBuf,
        /// The entries that are not the run's.
        names: Vec<String>,
    },
    /// A resume given settings that differ from the run's `config.txt`.
    #[error(
        "{path}: a resumed run keeps its own config.txt; {} cannot change on resume",
        changed.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
    )]
    ChangedOnResume {
        /// The run folder.
        path: PathBuf,
        /// The settings that differ.
        changed: Vec<ChangedSetting>,
    },
    /// A run folder whose run did not finish.
    #[error(
        "{path}: its run did not finish (status.txt: {status}); resume it, or rerun with --overwrite"
    )]
    Incomplete {
        /// The folder.
        path: PathBuf,
        /// What `status.txt` says.
        status: String,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::format_tick;

    #[test]
    fn ticks_are_short() {
        assert_eq!(format_tick(0.30000000000000004), "0.3");
        assert_eq!(format_tick(50000.0), "50000");
        assert_eq!(format_tick(0.125), "0.125");
        assert_eq!(format_tick(1e-5), "1.00e-5");
    }

    #[test]
    fn the_legend_goes_where_the_data_is_not() {
        use crate::plot::{legend_position, unit};
        use plotters::chart::SeriesLabelPosition as P;
        // Nothing drawn: the upper right.
        assert_eq!(legend_position(std::iter::empty()), P::UpperRight);
        // A cloud in the upper right and one in the middle right: the upper left.
        let right = (0..20).map(|k| (0.7 + 0.01 * k as f64, 0.4 + 0.03 * k as f64));
        assert_eq!(legend_position(right), P::UpperLeft);
        // Everything on the top half: a lower corner.
        let top = (0..50).map(|k| (k as f64 / 50.0, 0.9));
        assert_eq!(legend_position(top), P::LowerRight);
        assert!((unit(10.0, 1.0, 100.0, true) - 0.5).abs() < 1e-12);
        assert!((unit(25.0, 0.0, 100.0, false) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn plot_and_run_dir_write_real_files() {
        let dir = std::env::temp_dir().join(format!("praxis-report-{}", std::process::id()));
        let run = RunDir::open(&dir, RunMode::New).unwrap();
        #[derive(serde::Serialize)]
        struct Config {
            seed: u64,
            optimizer: &'static str,
        }
        run.write_config(&Config {
            seed: 3,
            optimizer: "es",
        })
        .unwrap();
        assert_eq!(
            std::fs::read_to_string(run.file("config.txt")).unwrap(),
            "seed = 3\noptimizer = \"es\"\n"
        );
        #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
        struct Row {
            a: usize,
            b: f64,
            ok: bool,
        }
        let rows = [
            Row {
                a: 1,
                b: 2.5,
                ok: true,
            },
            Row {
                a: 2,
                b: f64::NAN,
                ok: false,
            },
        ];
        run.write_records("m.csv", &rows).unwrap();
        assert_eq!(
            std::fs::read_to_string(run.file("m.csv")).unwrap(),
            "a,b,ok\n1,2.5,true\n2,NaN,false\n"
        );
        let back: Vec<Row> = read_records(&run.file("m.csv")).unwrap();
        assert_eq!((back[0].a, back[0].b, back[1].b.is_nan()), (1, 2.5, true));
        // A wrong header, a bad cell, a missing file: errors naming file, line, column.
        std::fs::write(run.file("bad.csv"), "a,c,ok\n1,2,true\n").unwrap();
        let e = read_records::<Row>(&run.file("bad.csv"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.csv:1") && e.contains("a,b,ok"), "{e}");
        std::fs::write(run.file("bad.csv"), "a,b,ok\n1,2,true\n1,x,true\n").unwrap();
        let e = read_records::<Row>(&run.file("bad.csv"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.csv:3") && e.contains("column b") && e.contains("'x'"),
            "{e}"
        );
        assert!(read_records::<Row>(&run.file("none.csv")).is_err());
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
        let e = ErrorSeries {
            label: "rmse".into(),
            points: (1..50)
                .map(|i| (i as f64, 1.0 / i as f64, 0.1 / i as f64))
                .collect(),
            bar_every: 5,
        };
        error_bar_plot(&run.file("e.png"), "curve", "epoch", "RMSE", &[e], false).unwrap();
        let groups: Vec<BoxGroup> = [200, 500]
            .iter()
            .map(|&ep| BoxGroup {
                label: ep.to_string(),
                samples: vec![vec![0.1, 0.2, 0.15, 0.9], vec![0.05, 0.07, 0.06, 0.08]],
            })
            .collect();
        box_plot(
            &run.file("b.png"),
            "boxes",
            "epoch",
            "RMSE",
            &["ANN", "DBN"],
            &groups,
        )
        .unwrap();
        let map = HitMap {
            title: "final test".into(),
            grid: 3,
            marks: vec![
                HitMark {
                    target: [1.0 / 6.0, 1.0 / 6.0],
                    landed: [0.2, 0.15],
                    hit: true,
                },
                HitMark {
                    target: [0.5, 0.5],
                    landed: [1.6, -0.4],
                    hit: false,
                },
            ],
        };
        hit_map(&run.file("h.png"), &map).unwrap();
        hit_map(&run.file("h.svg"), &map).unwrap();
        for f in ["e.png", "b.png", "h.png"] {
            let bytes = std::fs::read(run.file(f)).unwrap();
            assert!(
                bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 2000,
                "{f}"
            );
        }
        let svg = std::fs::read_to_string(run.file("p.svg")).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("<polyline") && svg.contains("loss"),
            "{}",
            &svg[..200.min(svg.len())]
        );
        // A scatter over three decades of x: a marker and a tag per point, a log x axis
        // (its ticks are powers of ten).
        let scatter = [ScatterSeries {
            label: "ppo".into(),
            points: vec![
                (0.5, 10.0, "1".into()),
                (40.0, 18.0, "2".into()),
                (460.0, 200.0, "7".into()),
            ],
        }];
        scatter_plot(&run.file("s.svg"), "pareto", "CPU s", "mm", &scatter).unwrap();
        scatter_plot(&run.file("s.png"), "pareto", "CPU s", "mm", &scatter).unwrap();
        let svg = std::fs::read_to_string(run.file("s.svg")).unwrap();
        assert_eq!(
            svg.matches("<circle").count(),
            4,
            "three points and the legend's"
        );
        // The SVG backend writes each text's content on a line of its own.
        let texts: Vec<&str> = svg.lines().map(str::trim).collect();
        assert!(texts.contains(&"7") && texts.contains(&"ppo"), "{svg}");
        assert!(texts.contains(&"1") && texts.contains(&"10"), "{svg}");
        assert!(!texts.contains(&"250"), "a linear x axis: {svg}");
    }
}
