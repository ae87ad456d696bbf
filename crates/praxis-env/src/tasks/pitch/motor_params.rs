//! The four motor parameters of a pitch (paper Fig 3) and their ranges.

/// The four motor parameters of the paper: velocity, angle 1, angle 2, angle 3, mapped onto
/// the bundled pitcher (see the module documentation for the mapping).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorParams {
    /// "Velocity": the shoulder's swing speed (rad/s).
    pub velocity: f64,
    /// "Angle 1": the waist turning angle w (rad, positive to the robot's left).
    pub waist: f64,
    /// "Angle 2": the shoulder angle at which the ball is released (rad from vertical,
    /// positive forward).
    pub release: f64,
    /// "Angle 3": the elbow angle held during the swing (rad, negative: forearm trailing).
    pub elbow: f64,
}

impl MotorParams {
    /// `[velocity, waist, release, elbow]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.velocity, self.waist, self.release, self.elbow]
    }

    /// From `[velocity, waist, release, elbow]`.
    pub fn from_array(a: [f64; 4]) -> MotorParams {
        MotorParams {
            velocity: a[0],
            waist: a[1],
            release: a[2],
            elbow: a[3],
        }
    }
}

/// The range of each motor parameter: what System 1's outputs in [0, 1] and System 2's
/// search box span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorRanges {
    /// Lower ends, `[velocity, waist, release, elbow]`.
    pub low: [f64; 4],
    /// Upper ends.
    pub high: [f64; 4],
}

impl Default for MotorRanges {
    /// Velocity 4–16 rad/s, waist ±30°, release −60°…+40°, elbow −80°…0°.
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        MotorRanges {
            low: [4.0, -30.0 * deg, -60.0 * deg, -80.0 * deg],
            high: [16.0, 30.0 * deg, 40.0 * deg, 0.0],
        }
    }
}

impl MotorRanges {
    /// The Panda's (`tasks::pitch::panda_pitcher`): swing velocity 2–5 rad/s (beyond the
    /// URDF's 2.175 rad/s: the motors are force-limited only, as PyBullet's), waist ±30°,
    /// release at a shoulder angle of −1.45…−0.9 rad, elbow −1.2…−0.2 rad at the wind-up.
    pub fn panda() -> MotorRanges {
        let deg = std::f64::consts::PI / 180.0;
        MotorRanges {
            low: [2.0, -30.0 * deg, -1.45, -1.2],
            high: [5.0, 30.0 * deg, -0.9, -0.2],
        }
    }

    /// Parameter names in order (for CSV headers and configs).
    pub const NAMES: [&'static str; 4] = ["velocity", "waist", "release", "elbow"];

    /// Scale to [0, 1] (values outside the range map outside [0, 1]).
    pub fn normalize(&self, p: &MotorParams) -> [f64; 4] {
        let a = p.to_array();
        std::array::from_fn(|i| (a[i] - self.low[i]) / (self.high[i] - self.low[i]))
    }

    /// From [0, 1] to motor units, clamping to the range.
    pub fn denormalize(&self, x: &[f64; 4]) -> MotorParams {
        MotorParams::from_array(std::array::from_fn(|i| {
            self.low[i] + x[i].clamp(0.0, 1.0) * (self.high[i] - self.low[i])
        }))
    }

    /// Whether every range is finite and non-empty.
    pub fn is_valid(&self) -> bool {
        (0..4).all(|i| {
            self.low[i].is_finite() && self.high[i].is_finite() && self.low[i] < self.high[i]
        })
    }
}
