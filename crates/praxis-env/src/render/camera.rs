/// A pinhole camera looking from `eye` at `target`, z up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Camera position (m).
    pub eye: [f64; 3],
    /// The point looked at (m).
    pub target: [f64; 3],
    /// Vertical field of view (degrees).
    pub fov_y_deg: f64,
    /// Image width (pixels).
    pub width: usize,
    /// Image height (pixels).
    pub height: usize,
}

impl Default for Camera {
    /// A three-quarter view of the Panda's workspace, 320 × 240.
    fn default() -> Self {
        Camera {
            eye: [1.35, 0.95, 0.85],
            target: [0.1, 0.0, 0.35],
            fov_y_deg: 45.0,
            width: 320,
            height: 240,
        }
    }
}
