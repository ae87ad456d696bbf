//! A hit map of the pitching game's square (Fig 13 of seed 000): the 3×3 boards, the
//! targets and where the balls landed.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, render};
use crate::ReportError;

/// One pitch on the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HitMark {
    /// The target, in square coordinates (u right, v down, the square is [0, 1]²).
    pub target: [f64; 2],
    /// Where the ball landed.
    pub landed: [f64; 2],
    /// Whether it counts as a hit.
    pub hit: bool,
}

/// What the map shows.
#[derive(Debug, Clone)]
pub struct HitMap {
    /// Title.
    pub title: String,
    /// Boards per side (3: numbered 1–9 left-to-right, top-to-bottom).
    pub grid: usize,
    /// The pitches.
    pub marks: Vec<HitMark>,
}

/// Draw the hit map (SVG or PNG by extension). Points beyond the margin are drawn on it.
pub fn hit_map(path: &Path, map: &HitMap) -> Result<(), ReportError> {
    render(path, (640, 640), map)
}

const MARGIN: f64 = 0.25;

impl Figure for HitMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (lo, hi) = (-MARGIN, 1.0 + MARGIN);
        // Plot y is 1 − v, so the square's top is up.
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(lo..hi, lo..hi)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (square widths, left to right)")
            .y_desc("y (square heights, top to bottom)")
            .x_label_formatter(&|v| format!("{v:.1}"))
            .y_label_formatter(&|v| format!("{:.1}", 1.0 - v))
            .draw()
            .map_err(|e| e.to_string())?;
        let steel = RGBColor(90, 90, 100);
        let n = self.grid.max(1);
        chart
            .draw_series([Rectangle::new(
                [(0.0, 0.0), (1.0, 1.0)],
                RGBColor(245, 240, 225).filled(),
            )])
            .map_err(|e| e.to_string())?;
        let mut lines = Vec::new();
        for i in 0..=n {
            let t = i as f64 / n as f64;
            lines.push(vec![(t, 0.0), (t, 1.0)]);
            lines.push(vec![(0.0, t), (1.0, t)]);
        }
        chart
            .draw_series(
                lines
                    .into_iter()
                    .map(|l| PathElement::new(l, steel.stroke_width(3))),
            )
            .map_err(|e| e.to_string())?;
        let labels = (0..n * n).map(|k| {
            let (col, row) = (k % n, k / n);
            let x = (col as f64 + 0.08) / n as f64;
            let y = 1.0 - (row as f64 + 0.08) / n as f64;
            Text::new(
                format!("{}", k + 1),
                (x, y),
                ("sans-serif", 18).into_font().color(&steel),
            )
        });
        chart.draw_series(labels).map_err(|e| e.to_string())?;
        let clip = |p: [f64; 2]| (p[0].clamp(lo, hi), (1.0 - p[1]).clamp(lo, hi));
        let (green, red) = (RGBColor(20, 150, 40), RGBColor(210, 30, 30));
        chart
            .draw_series(self.marks.iter().map(|m| {
                PathElement::new(
                    vec![clip(m.target), clip(m.landed)],
                    BLACK.mix(0.4).stroke_width(1),
                )
            }))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(self.marks.iter().map(|m| {
                let (x, y) = clip(m.target);
                Cross::new((x, y), 6, BLUE.stroke_width(2))
            }))
            .map_err(|e| e.to_string())?
            .label("target")
            .legend(|(x, y)| Cross::new((x + 8, y), 5, BLUE.stroke_width(2)));
        chart
            .draw_series(
                self.marks
                    .iter()
                    .filter(|m| m.hit)
                    .map(|m| Circle::new(clip(m.landed), 6, green.filled())),
            )
            .map_err(|e| e.to_string())?
            .label("ball (hit)")
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, green.filled()));
        chart
            .draw_series(
                self.marks
                    .iter()
                    .filter(|m| !m.hit)
                    .map(|m| Circle::new(clip(m.landed), 6, red.filled())),
            )
            .map_err(|e| e.to_string())?
            .label("ball (miss)")
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, red.filled()));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    }
}
