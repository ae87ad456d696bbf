//! A released ball followed until it crosses the square's plane or reaches the floor: the
//! one flight loop of both pitchers (the humanoid's in rapier, the Panda's in its object
//! world), each supplying its own physics step.

use crate::EnvError;

/// Where a released ball went.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BallFlight {
    /// The ball's positions, every physics step, from the ones it was started with to the
    /// last (interpolated onto the plane where it crossed it).
    pub trajectory: Vec<[f64; 3]>,
    /// Time from the release to the last point (s).
    pub flight_time: f64,
    /// Where it crossed the plane, if it did.
    pub crossing: Option<[f64; 3]>,
    /// Where it reached the floor, if it fell short.
    pub landing: Option<[f64; 3]>,
    /// The last point before the flight stopped being followed.
    pub last: [f64; 3],
}

/// Follow a flight: `trajectory` holds the points so far (its last the ball now, at time
/// `t0` after the release); each call of `step` advances the physics by `dt` and returns
/// the ball's centre. Stops at the crossing of the plane `x = plane_x` (interpolated
/// within the step), when the centre is at most `floor` high, or after `max_steps`.
pub(super) fn follow(
    mut trajectory: Vec<[f64; 3]>,
    t0: f64,
    plane_x: f64,
    floor: f64,
    dt: f64,
    max_steps: usize,
    mut step: impl FnMut() -> Result<[f64; 3], EnvError>,
) -> Result<BallFlight, EnvError> {
    let mut prev = trajectory.last().copied().unwrap_or([f64::NAN; 3]);
    let mut t = t0;
    let (mut crossing, mut landing) = (None, None);
    for _ in 0..max_steps {
        let b = step()?;
        if !b.iter().all(|v| v.is_finite()) {
            return Err(EnvError::Sim(praxis_sim::SimError::InvalidParameter {
                field: "ball state",
                value: f64::NAN,
                why: "the ball's flight became non-finite",
            }));
        }
        if prev[0] < plane_x && b[0] >= plane_x {
            let a = (plane_x - prev[0]) / (b[0] - prev[0]);
            let c: [f64; 3] = std::array::from_fn(|i| prev[i] + a * (b[i] - prev[i]));
            t += a * dt;
            trajectory.push(c);
            crossing = Some(c);
            break;
        }
        t += dt;
        trajectory.push(b);
        if b[2] <= floor {
            landing = Some(b);
            break;
        }
        prev = b;
    }
    Ok(BallFlight {
        trajectory,
        flight_time: t,
        crossing,
        landing,
        last: prev,
    })
}
