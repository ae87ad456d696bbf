//! The pitching world (seed 000) and Pitch-v0.

mod common;

use praxis_env::{Env, EnvError, ResetOptions, make};

use common::*;

use praxis_env::tasks::pitch::{
    MotorParams, PitchWorld, PitchWorldConfig, SquareCameras, TargetSquare, fitness, waist_agrees,
};

fn quiet() -> PitchWorldConfig {
    PitchWorldConfig {
        noise_angle: 0.0,
        noise_velocity: 0.0,
        ..PitchWorldConfig::default()
    }
}

#[test]
fn fitness_ranks_an_accurate_small_turn_above_a_miss() {
    let deg = |d: f64| d.to_radians();
    // An accurate pitch at a side column (8° turn) beats a straight pitch a board off.
    assert!(fitness(0.01, deg(8.0)) > fitness(0.33, 0.0));
    assert!(fitness(0.01, deg(8.0)) > fitness(0.33, deg(-3.0)));
    // Among equally accurate pitches the smaller turn wins, either direction.
    assert!(fitness(0.01, deg(2.0)) > fitness(0.01, deg(8.0)));
    assert_eq!(fitness(0.01, deg(5.0)), fitness(0.01, deg(-5.0)));
    // Closer is better at the same turn.
    assert!(fitness(0.0, deg(8.0)) > fitness(0.015, deg(8.0)));
    // With w in radians the waist term would win instead (the reason for revolutions).
    let radians = |d: f64, w: f64| 1.0 / (0.1 + d) + 200.0 / (1.0 + w.abs());
    assert!(radians(0.01, deg(8.0)) < radians(0.33, 0.0));
}

#[test]
fn waist_direction_rule() {
    assert!(waist_agrees(1.0 / 6.0, 0.1)); // left target, turned left
    assert!(!waist_agrees(1.0 / 6.0, -0.1));
    assert!(waist_agrees(5.0 / 6.0, -0.1));
    assert!(!waist_agrees(5.0 / 6.0, 0.1));
    assert!(waist_agrees(0.5, 0.1) && waist_agrees(0.5, -0.1));
}

#[test]
fn boards_are_numbered_left_to_right_top_to_bottom() {
    assert_eq!(TargetSquare::board_center(1), Some([1.0 / 6.0, 1.0 / 6.0]));
    assert_eq!(TargetSquare::board_center(6), Some([5.0 / 6.0, 0.5]));
    assert_eq!(TargetSquare::board_center(0), None);
    for k in 1..=9 {
        let c = TargetSquare::board_center(k).unwrap();
        assert_eq!(TargetSquare::board_at(c), Some(k));
    }
    assert_eq!(TargetSquare::board_at([1.2, 0.5]), None);
    let sq = TargetSquare::default();
    let p = sq.to_world([0.25, 0.75]);
    assert!((p[0] - 1.40).abs() < 1e-12);
    let back = sq.to_square(p[1], p[2]);
    assert!((back[0] - 0.25).abs() < 1e-12 && (back[1] - 0.75).abs() < 1e-12);
    // Left of the square as seen from the robot is +y.
    assert!(sq.to_world([0.0, 0.5])[1] > sq.to_world([1.0, 0.5])[1]);
}

#[test]
fn cameras_read_within_their_pixel_resolution() {
    let sq = TargetSquare::default();
    let cams = SquareCameras::default();
    for uv in [[0.5, 0.5], [0.1, 0.9], [0.9, 0.05], [-0.2, 1.3]] {
        let r = cams.read(&sq, sq.to_world(uv)).unwrap();
        // One pixel is at most 0.6 m × 2.15 m / 400 px / 0.6 m ≈ 0.009 of the square.
        assert!(
            (r.square[0] - uv[0]).abs() < 0.01,
            "{uv:?} -> {:?}",
            r.square
        );
        assert!(
            (r.square[1] - uv[1]).abs() < 0.01,
            "{uv:?} -> {:?}",
            r.square
        );
    }
    let centre = cams.read(&sq, sq.to_world([0.5, 0.5])).unwrap();
    assert_eq!(centre.top[0], 160);
    assert_eq!(centre.side[1], 120);
    // A lob above the top camera (1.2 m over the square's top edge) cannot be imaged:
    // no reading, instead of a pinhole projection through a near-zero depth.
    let high = sq.to_world([0.5, -4.0]);
    assert!(high[2] > sq.top() + cams.top_clearance);
    assert!(cams.read(&sq, high).is_none());
}

#[test]
fn a_pitch_flies_through_rapier_and_is_measured() {
    let mut w = PitchWorld::new(quiet()).unwrap();
    let mid = [0.5, 0.5, 0.8, 0.5];
    let a = w.pitch_normalized(&mid).unwrap();
    let b = w.pitch_normalized(&mid).unwrap();
    assert_eq!(a, b, "noise-free pitches repeat exactly");
    assert_eq!(w.pitches(), 2);
    assert!(a.on_square && a.board.is_some(), "{:?}", a.square);
    let c = a.crossing.unwrap();
    assert!((c[0] - 1.40).abs() < 1e-9);
    assert!(a.flight_time > 0.1 && a.flight_time < 1.0);
    // Released forward and a little above the shoulder, at a few m/s.
    assert!(a.release_velocity[0] > 2.0 && a.release_point[2] > 0.76);
    // Turning the waist to the right moves the ball right (larger x on the square).
    let right = w.pitch_normalized(&[0.5, 0.3, 0.8, 0.5]).unwrap();
    assert!(right.square[0] > a.square[0] + 0.2, "{:?}", right.square);
    assert!(right.waist_angle < 0.0);
    // A faster swing lands higher (smaller y).
    let fast = w.pitch_normalized(&[0.6, 0.5, 0.8, 0.5]).unwrap();
    assert!(fast.square[1] < a.square[1]);
}

#[test]
fn air_drag_shortens_the_flight() {
    let p = MotorParams {
        velocity: 10.0,
        waist: 0.0,
        release: -0.2,
        elbow: -0.5,
    };
    let with = PitchWorld::new(quiet()).unwrap().pitch(&p).unwrap();
    let mut vacuum = quiet();
    vacuum.drag_coefficient = 0.0;
    let without = PitchWorld::new(vacuum).unwrap().pitch(&p).unwrap();
    assert_eq!(with.release_velocity, without.release_velocity);
    // Drag slows the ball: it reaches the plane later and lower.
    assert!(with.flight_time > without.flight_time);
    assert!(with.crossing.unwrap()[2] < without.crossing.unwrap()[2]);
}

#[test]
fn actuator_noise_scatters_pitches_reproducibly() {
    let run = |seed| {
        let cfg = PitchWorldConfig {
            seed,
            ..PitchWorldConfig::default()
        };
        let mut w = PitchWorld::new(cfg).unwrap();
        (0..3)
            .map(|_| w.pitch_normalized(&[0.5, 0.5, 0.8, 0.5]).unwrap().square)
            .collect::<Vec<_>>()
    };
    let a = run(1);
    assert_eq!(a, run(1));
    assert_ne!(a[0], a[1]);
    assert_ne!(a, run(2));
}

#[test]
fn short_balls_and_bad_input() {
    let mut w = PitchWorld::new(quiet()).unwrap();
    // Slowest swing, released early and high: lands on the floor before the square.
    let short = w.pitch_normalized(&[0.0, 0.5, 0.0, 0.5]).unwrap();
    assert!(!short.on_square && short.landing.is_some() && short.crossing.is_none());
    assert!(
        short.square[1] > 1.0,
        "below the square: {:?}",
        short.square
    );
    let e = w.pitch_normalized(&[f64::NAN, 0.5, 0.5, 0.5]).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
    let bad = PitchWorldConfig {
        ball_mass: -1.0,
        ..PitchWorldConfig::default()
    };
    let e = PitchWorld::new(bad).unwrap_err().to_string();
    assert!(e.contains("ball_mass"), "{e}");
}

/// `Pitch-v0`: spaces, one pitch per episode, seeding, Eq 9 and its info.
#[test]
fn pitch_env_contract() {
    use praxis_env::tasks::pitch::{TargetSquare, fitness};
    let mut env = make("Pitch-v0", &pairs(&["boards=1,3,5,7,9"])).unwrap();
    assert_eq!(env.observation_space().low(), &[0.0, 0.0]);
    assert_eq!(env.observation_space().high(), &[1.0, 1.0]);
    assert_eq!(env.action_space().dim(), 4);
    let run = |env: &mut Box<dyn Env>, seed| {
        let mut out = Vec::new();
        let (obs, _) = env.reset(Some(seed), &ResetOptions::default()).unwrap();
        for k in 0..3 {
            let obs = if k == 0 {
                obs.clone()
            } else {
                env.reset(None, &ResetOptions::default()).unwrap().0
            };
            let board = TargetSquare::board_at([obs[0], obs[1]]).unwrap();
            assert!([1, 3, 5, 7, 9].contains(&board), "{obs:?}");
            let s = env.step(&[0.0, 0.0, 0.6, 0.0]).unwrap();
            assert!(s.terminated && !s.truncated);
            assert_eq!(s.obs, obs);
            let d = s.info.get_number("distance").unwrap();
            let w = s.info.get_number("waist_angle").unwrap();
            assert_eq!(s.reward, fitness(d, w));
            let landing = s.info.get_vector("landing").unwrap();
            let dd = ((landing[0] - obs[0]).powi(2) + (landing[1] - obs[1]).powi(2)).sqrt();
            assert!((dd - d).abs() < 1e-12);
            let hit = s.info.get_number("board").unwrap();
            assert_eq!(s.info.get_flag("is_success"), Some(hit == f64::from(board)),);
            assert!(matches!(
                env.step(&[0.0; 4]),
                Err(EnvError::NeedsReset { .. })
            ));
            out.push((obs, s.reward));
        }
        out
    };
    let a = run(&mut env, 3);
    assert_eq!(a, run(&mut env, 3), "the same seed repeats exactly");
    let mut other = make("Pitch-v0", &[]).unwrap();
    let Err(e) = make("Pitch-v0", &pairs(&["boards=0,10"])) else {
        panic!("boards=0,10 accepted")
    };
    assert!(e.to_string().contains("boards"), "{e}");
    let (obs, _) = other
        .reset(
            Some(0),
            &ResetOptions {
                target: Some([0.1, 0.2, 0.0]),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(obs, vec![0.1, 0.2]);
}

/// `Pitch-v0` renders: the start shows the pitcher with the ball in hand and the target
/// board green; the throw adds the flight and its landing point (red). Without a render
/// mode it draws nothing, and a pitch is the same with or without rendering.
#[test]
fn pitch_renders_its_target_the_throw_and_the_landing() {
    let mut env = make(
        "Pitch-v0",
        &pairs(&["render_mode=rgb_array", "width=320", "height=240"]),
    )
    .unwrap();
    let mut plain = make("Pitch-v0", &[]).unwrap();
    assert!(
        env.metadata()
            .render_modes
            .contains(&praxis_env::RenderMode::RgbArray)
    );
    let count = |img: &praxis_env::RgbImage, f: &dyn Fn(i32, i32, i32) -> bool| {
        img.data
            .chunks_exact(3)
            .filter(|p| f(p[0] as i32, p[1] as i32, p[2] as i32))
            .count()
    };
    let green = |r: i32, g: i32, b: i32| g > r + 40 && g > b + 40;
    let red = |r: i32, g: i32, b: i32| r > g + 90 && r > b + 90 && g < b + 40;
    let yellow = |r: i32, g: i32, b: i32| r > b + 50 && g > b + 50;
    env.reset(Some(4), &ResetOptions::default()).unwrap();
    plain.reset(Some(4), &ResetOptions::default()).unwrap();
    let start = env.render().unwrap().unwrap();
    assert_eq!((start.width, start.height), (320, 240));
    assert!(count(&start, &green) > 20, "the target board");
    assert!(count(&start, &yellow) > 0, "the ball in the hand");
    assert_eq!(count(&start, &red), 0, "no landing yet");
    let a = [0.1, 0.0, 0.2, -0.3];
    let s = env.step(&a).unwrap();
    assert_eq!(s, plain.step(&a).unwrap(), "rendering changes no pitch");
    let thrown = env.render().unwrap().unwrap();
    // This pitch hits board 2 (not the target): orange, the landing on it red.
    assert_eq!(s.info.get_number("board"), Some(2.0), "{:?}", s.info);
    let orange = |r: i32, g: i32, b: i32| r > b + 100 && g > b + 40 && r > g + 40;
    assert_eq!(count(&start, &orange), 0);
    assert!(count(&thrown, &orange) > 50, "the board hit");
    assert!(count(&thrown, &red) > 3, "the landing point");
    assert!(
        count(&thrown, &yellow) > count(&start, &yellow),
        "the flight"
    );
    assert!(plain.render().unwrap().is_none());
}
