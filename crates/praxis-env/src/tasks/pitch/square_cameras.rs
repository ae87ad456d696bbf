//! The paper's two cameras (§III.D, Fig 4): a top view gives the ball's horizontal position
//! on the square, a side view its height, each in 320 × 240 pixels.

use super::TargetSquare;

/// Pixel positions of the ball where it crossed the square's plane, in both views.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraReading {
    /// (column, row) in the top view.
    pub top: [i64; 2],
    /// (column, row) in the side view.
    pub side: [i64; 2],
    /// The square coordinates recovered from the two readings.
    pub square: [f64; 2],
}

/// Two pinhole cameras fixed to the square's frame: the top camera 1.2 m above the top edge
/// looking straight down, the side camera 1.5 m to the robot's left of the square's centre
/// looking at it edge-on. Each reading is rounded to whole pixels (the measurement's
/// resolution, about 3 mm here); the ball's lateral position and height are then
/// triangulated from the two views (each view's depth depends on the other's coordinate)
/// and normalised so that the square is [0, 1]² — what the paper obtains from the square's
/// pixel boundaries. Points outside a frame are extrapolated with the same pinhole model;
/// a point at or behind a camera (a lob higher than the top camera, say) cannot be imaged
/// and gives no reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquareCameras {
    /// Image width (pixels; paper: 320).
    pub width: usize,
    /// Image height (pixels; paper: 240).
    pub height: usize,
    /// Focal length (pixels).
    pub focal: f64,
    /// Height of the top camera above the square's top edge (m).
    pub top_clearance: f64,
    /// Distance of the side camera from the square's centre (m).
    pub side_distance: f64,
}

impl Default for SquareCameras {
    fn default() -> Self {
        SquareCameras {
            width: 320,
            height: 240,
            focal: 400.0,
            top_clearance: 1.2,
            side_distance: 1.5,
        }
    }
}

/// Nearest depth (m) at which a camera still images a point.
const MIN_DEPTH: f64 = 0.05;

impl SquareCameras {
    fn centre(&self) -> (f64, f64) {
        (self.width as f64 / 2.0, self.height as f64 / 2.0)
    }

    /// Read the ball at world point `p` (on the square's plane) with both cameras; `None`
    /// when it is at or behind one of them.
    pub fn read(&self, square: &TargetSquare, p: [f64; 3]) -> Option<CameraReading> {
        let (cx, cy) = self.centre();
        let cam_top_z = square.top() + self.top_clearance;
        let cam_side_y = square.lateral + self.side_distance;
        let cam_side_z = square.bottom + square.height / 2.0;
        let (depth_top, depth_side) = (cam_top_z - p[2], cam_side_y - p[1]);
        if depth_top < MIN_DEPTH || depth_side < MIN_DEPTH {
            return None;
        }
        // Top view: columns run along the robot's right (−y), rows along +x.
        let top = [
            (cx + self.focal * (square.lateral - p[1]) / depth_top).round() as i64,
            (cy + self.focal * (p[0] - square.distance) / depth_top).round() as i64,
        ];
        // Side view: columns along +x, rows downward.
        let side = [
            (cx + self.focal * (p[0] - square.distance) / depth_side).round() as i64,
            (cy + self.focal * (cam_side_z - p[2]) / depth_side).round() as i64,
        ];
        // Triangulate: start from the square's centre, alternate the two views.
        let (mut y, mut z) = (square.lateral, cam_side_z);
        for _ in 0..6 {
            z = cam_side_z - (side[1] as f64 - cy) * (cam_side_y - y) / self.focal;
            y = square.lateral - (top[0] as f64 - cx) * (cam_top_z - z) / self.focal;
        }
        Some(CameraReading {
            top,
            side,
            square: square.to_square(y, z),
        })
    }
}
