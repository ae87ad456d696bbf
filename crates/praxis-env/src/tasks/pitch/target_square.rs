//! The 3×3 target square: a steel frame with nine numbered boards, in front of the robot.

/// The target square, a vertical plane `x = distance` facing the robot (which looks along +x).
///
/// Square coordinates `(u, v)` are the paper's normalised image coordinates: `u` runs
/// left-to-right and `v` top-to-bottom as seen from the robot, the square spans [0, 1]², and
/// boards are numbered 1–9 left-to-right, top-to-bottom (Fig 13), centres at 1/6, 1/2, 5/6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetSquare {
    /// Distance of the square's plane from the robot's waist axis (m; paper: 1.40).
    pub distance: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
    /// Height of the bottom edge above the floor (m).
    pub bottom: f64,
    /// Lateral (y) position of the square's centre (m); the default puts it on the line the
    /// throwing arm swings in with the waist straight.
    pub lateral: f64,
}

impl Default for TargetSquare {
    /// 1.40 m away, 0.60 m × 0.60 m (boards of 20 cm), bottom edge at 0.35 m, centred on the
    /// throwing arm's plane (y = −0.15 m).
    fn default() -> Self {
        TargetSquare {
            distance: 1.40,
            width: 0.60,
            height: 0.60,
            bottom: 0.35,
            lateral: -0.15,
        }
    }
}

impl TargetSquare {
    /// Height of the top edge (m).
    pub fn top(&self) -> f64 {
        self.bottom + self.height
    }

    /// y of the left edge as seen from the robot (m).
    pub fn left(&self) -> f64 {
        self.lateral + self.width / 2.0
    }

    /// Square coordinates of a point of the plane given by its lateral position `y` and
    /// height `z`.
    pub fn to_square(&self, y: f64, z: f64) -> [f64; 2] {
        [
            (self.left() - y) / self.width,
            (self.top() - z) / self.height,
        ]
    }

    /// The world point of square coordinates `(u, v)`.
    pub fn to_world(&self, uv: [f64; 2]) -> [f64; 3] {
        [
            self.distance,
            self.left() - uv[0] * self.width,
            self.top() - uv[1] * self.height,
        ]
    }

    /// Whether `(u, v)` is on the square.
    pub fn contains(uv: [f64; 2]) -> bool {
        (0.0..=1.0).contains(&uv[0]) && (0.0..=1.0).contains(&uv[1])
    }

    /// Centre of board `k` (1–9) in square coordinates, or `None` for another number.
    pub fn board_center(k: u8) -> Option<[f64; 2]> {
        if !(1..=9).contains(&k) {
            return None;
        }
        let (col, row) = ((k - 1) % 3, (k - 1) / 3);
        Some([(f64::from(col) + 0.5) / 3.0, (f64::from(row) + 0.5) / 3.0])
    }

    /// The board a point of the square lies on (1–9), or `None` off the square.
    pub fn board_at(uv: [f64; 2]) -> Option<u8> {
        if !Self::contains(uv) {
            return None;
        }
        let col = ((uv[0] * 3.0).floor() as u8).min(2);
        let row = ((uv[1] * 3.0).floor() as u8).min(2);
        Some(row * 3 + col + 1)
    }

    /// Whether the configuration is usable (positive sizes, finite).
    pub fn is_valid(&self) -> bool {
        [
            self.distance,
            self.width,
            self.height,
            self.bottom,
            self.lateral,
        ]
        .iter()
        .all(|v| v.is_finite())
            && self.distance > 0.0
            && self.width > 0.0
            && self.height > 0.0
            && self.bottom >= 0.0
    }
}
