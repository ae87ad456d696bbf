//! The pitching game played by the Panda: the ball held by friction, thrown, and measured
//! as the humanoid's pitches are (`PitchWorldConfig::panda`, `PandaPitch-v0`).

use praxis_env::tasks::pitch::{MotorParams, PitchWorld, PitchWorldConfig, Pitcher};

/// The Panda's world without actuator noise.
fn quiet() -> PitchWorldConfig {
    PitchWorldConfig {
        noise_angle: 0.0,
        noise_velocity: 0.0,
        ..PitchWorldConfig::panda()
    }
}

/// A fast pitch in the middle of the ranges that reaches the square's plane.
fn reaching() -> MotorParams {
    MotorParams {
        velocity: 4.5,
        waist: 0.0,
        release: -1.2,
        elbow: -0.3,
    }
}

#[test]
fn the_ball_flies_from_the_release_as_a_hand_computed_ballistic_flight() {
    let mut world = PitchWorld::new(quiet()).unwrap();
    for params in [
        reaching(),
        MotorParams {
            waist: 0.2,
            ..reaching()
        },
        MotorParams {
            velocity: 3.5,
            release: -1.3,
            ..reaching()
        },
    ] {
        let o = world.pitch(&params).unwrap();
        let c = o
            .crossing
            .unwrap_or_else(|| panic!("{params:?} fell short: {:?}", o.trajectory.last()));
        // Drag off: x0 + vx t = plane, z = z0 + vz t − g t²/2.
        let [x0, y0, z0] = o.release_point;
        let [vx, vy, vz] = o.release_velocity;
        let t = (world.config().square.distance - x0) / vx;
        let expected = [x0 + vx * t, y0 + vy * t, z0 + vz * t - 0.5 * 9.81 * t * t];
        let miss = ((c[1] - expected[1]).powi(2) + (c[2] - expected[2]).powi(2)).sqrt();
        assert!(
            miss < 0.01,
            "{params:?}: crossed at {c:?}, the ballistic flight says {expected:?} ({miss} m)"
        );
        assert!((o.flight_time - t).abs() < 0.01, "{} vs {t}", o.flight_time);
        // The waist turns the throw to the robot's left.
        if params.waist > 0.0 {
            assert!(c[1] > 0.1, "{c:?}");
        }
    }
}

#[test]
fn pitches_are_deterministic_per_seed_and_noise_scatters_them() {
    let noisy = |seed| {
        PitchWorld::new(PitchWorldConfig {
            seed,
            ..PitchWorldConfig::panda()
        })
        .unwrap()
    };
    let (mut a, mut b, mut c) = (noisy(3), noisy(3), noisy(4));
    for _ in 0..3 {
        let (oa, ob, oc) = (
            a.pitch(&reaching()).unwrap(),
            b.pitch(&reaching()).unwrap(),
            c.pitch(&reaching()).unwrap(),
        );
        assert_eq!(oa, ob);
        assert_ne!(oa.square, oc.square);
    }
    assert_eq!(a.pitches(), 3);
}

#[test]
fn a_slow_pitch_falls_short_and_bad_input_is_refused() {
    let mut world = PitchWorld::new(quiet()).unwrap();
    let short = world
        .pitch(&MotorParams {
            velocity: 2.0,
            release: -1.45,
            ..reaching()
        })
        .unwrap();
    assert!(
        short.crossing.is_none() && short.landing.is_some(),
        "{short:?}"
    );
    assert!(!short.on_square);
    // Unfolded below the square: further down than its bottom edge.
    assert!(short.square[1] > 1.0, "{:?}", short.square);
    assert!(
        world
            .pitch(&MotorParams {
                velocity: f64::NAN,
                ..reaching()
            })
            .is_err()
    );
    assert_eq!(world.config().pitcher, Pitcher::Panda);
    // A reset shows the Panda wound up with the ball in its hand.
    world.rest();
    let (model, frames) = world.robot_frames().unwrap();
    assert_eq!(frames.len(), model.links().len());
    let hand = world.seat_position().unwrap();
    assert!(hand[2] > 0.4, "{hand:?}");
}

#[test]
fn panda_pitch_v0_is_the_env_of_the_pandas_world() {
    use praxis_env::{Env, ResetOptions, make};
    let pairs = |v: &[(&str, &str)]| -> Vec<(String, String)> {
        v.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    };
    let mut env = make("PandaPitch-v0", &pairs(&[("boards", "1,3,5,7,9")])).unwrap();
    assert_eq!(env.id(), "PandaPitch-v0");
    assert_eq!(env.action_space().dim(), 4);
    let run = |env: &mut Box<dyn Env>| {
        env.reset(Some(11), &ResetOptions::default()).unwrap();
        let s = env.step(&[0.5, 0.0, 0.1, 0.6]).unwrap();
        assert!(s.terminated);
        (s.reward, s.info.get_vector("landing").unwrap().to_vec())
    };
    let first = run(&mut env);
    assert_eq!(first, run(&mut env), "the same seed repeats exactly");
    // The same action pitches differently on the humanoid.
    let mut humanoid = make("Pitch-v0", &pairs(&[("boards", "1,3,5,7,9")])).unwrap();
    assert_ne!(first, run(&mut humanoid));
    let Err(e) = make("PandaPitch-v0", &pairs(&[("boards", "0")])) else {
        panic!("boards=0 accepted")
    };
    assert!(e.to_string().contains("PandaPitch-v0"), "{e}");
}
