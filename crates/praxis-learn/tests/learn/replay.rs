//! The replay buffer and HER's relabelling, checked by hand on episodes whose goals are
//! known: which goals a relabelled transition can get, its reward, what overwriting an
//! old episode removes, and bad settings.

use praxis_env::{BoxSpace, DictSpace, GoalEnv, Info};
use praxis_learn::replay::{GoalLayout, ReplayBuffer, ReplayError, sample_her};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A goal env of one-number goals: reward 0 within 0.05 of the goal, else −1; its flat
/// observation is (observation, achieved, desired).
struct LineGoal(DictSpace);

impl LineGoal {
    fn new() -> LineGoal {
        let b = || BoxSpace::uniform(1, -10.0, 10.0);
        LineGoal(DictSpace::new(vec![
            ("observation".into(), b()),
            ("achieved_goal".into(), b()),
            ("desired_goal".into(), b()),
        ]))
    }
}

impl GoalEnv for LineGoal {
    fn observation_dict(&self) -> &DictSpace {
        &self.0
    }
    fn compute_reward(&self, achieved: &[f64], desired: &[f64], _: &Info) -> f64 {
        if (achieved[0] - desired[0]).abs() < 0.05 {
            0.0
        } else {
            -1.0
        }
    }
    fn compute_terminated(&self, achieved: &[f64], desired: &[f64], i: &Info) -> bool {
        self.compute_reward(achieved, desired, i) == 0.0
    }
}

/// One env's episode of `achieved.len()` steps towards goal `desired`: step t moves the
/// achieved goal from `achieved[t-1]` (0 at t = 0) to `achieved[t]`, action t; the last
/// step truncates.
fn add_episode(buf: &mut ReplayBuffer, achieved: &[f64], desired: f64) {
    let mut before = 0.0;
    for (t, &a) in achieved.iter().enumerate() {
        let last = t + 1 == achieved.len();
        buf.add(
            &[t as f64, before, desired],
            &[t as f64],
            &[-1.0],
            &[t as f64 + 1.0, a, desired],
            &[false],
            &[last],
        )
        .unwrap();
        before = a;
    }
}

#[test]
fn a_uniform_sample_returns_the_stored_transitions() {
    let mut buf = ReplayBuffer::new(10, 1, 3, 1).unwrap();
    add_episode(&mut buf, &[0.1, 0.2, 0.3], 1.0);
    assert_eq!(buf.len(), 3);
    let b = buf.sample(50, &mut ChaCha8Rng::seed_from_u64(0)).unwrap();
    for i in 0..50 {
        let t = b.actions[i];
        assert_eq!(b.obs[3 * i], t, "observation and action of the same step");
        assert_eq!(b.next_obs[3 * i], t + 1.0);
        assert_eq!((b.rewards[i], b.terminated[i]), (-1.0, 0.0));
    }
}

#[test]
fn her_relabels_with_a_later_achieved_goal_of_the_same_episode() {
    let env = LineGoal::new();
    let layout = GoalLayout::of(&env).unwrap();
    assert_eq!(
        (layout.achieved.clone(), layout.desired.clone()),
        (1..2, 2..3)
    );
    let mut buf = ReplayBuffer::new(20, 1, 3, 1).unwrap();
    let achieved = [0.1_f32, 0.2, 0.3, 0.4];
    add_episode(&mut buf, &achieved.map(f64::from), 1.0);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // k = 10⁶: a ratio of 1 − 1/(k + 1), every transition relabelled.
    let b = sample_her(&buf, &env, &layout, 1_000_000, 400, &mut rng).unwrap();
    let mut seen = [[false; 4]; 4];
    for i in 0..400 {
        let t = b.actions[i] as usize;
        let goal = b.obs[3 * i + 2];
        assert_eq!(
            goal,
            b.next_obs[3 * i + 2],
            "obs and next_obs get the same goal"
        );
        let future = achieved
            .iter()
            .position(|&g| g == goal)
            .expect("an achieved goal");
        assert!(future >= t, "step {t} relabelled with step {future}'s goal");
        seen[t][future] = true;
        // The reward of the next achieved goal (achieved[t]) for that goal.
        let expected = if future == t { 0.0 } else { -1.0 };
        assert_eq!(b.rewards[i], expected, "step {t}, goal of step {future}");
    }
    // Every future step is drawn (uniform from the step itself to the episode's end).
    for (t, futures) in seen.iter().enumerate() {
        assert!(
            futures[t..].iter().all(|&s| s),
            "step {t}: not every later goal drawn"
        );
    }
    // k = 0: nothing relabelled, the stored goal and reward.
    let b = sample_her(&buf, &env, &layout, 0, 50, &mut rng).unwrap();
    assert!(b.obs.chunks(3).all(|o| o[2] == 1.0) && b.rewards.iter().all(|&r| r == -1.0));
}

#[test]
fn her_samples_only_complete_episodes_and_drops_overwritten_ones_whole() {
    let env = LineGoal::new();
    let layout = GoalLayout::of(&env).unwrap();
    let mut buf = ReplayBuffer::new(4, 1, 3, 1).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    // A running episode is not sampled yet.
    buf.add(
        &[0.0, 0.0, 1.0],
        &[0.0],
        &[-1.0],
        &[1.0, 0.5, 1.0],
        &[false],
        &[false],
    )
    .unwrap();
    assert!(matches!(
        sample_her(&buf, &env, &layout, 4, 8, &mut rng),
        Err(ReplayError::Empty)
    ));
    buf.add(
        &[1.0, 0.5, 1.0],
        &[1.0],
        &[-1.0],
        &[2.0, 0.6, 1.0],
        &[false],
        &[true],
    )
    .unwrap();
    // Episode B (3 steps) wraps round: its third step overwrites episode A's first, and A
    // goes whole; B's own transitions are then the only ones HER draws.
    add_episode(&mut buf, &[2.0, 2.1, 2.2], 5.0);
    let b = sample_her(&buf, &env, &layout, 4, 200, &mut rng).unwrap();
    assert!(
        b.obs.chunks(3).all(|o| o[2] == 5.0 || o[2] >= 2.0),
        "a goal of episode A was drawn"
    );
    assert!(
        b.obs.chunks(3).all(|o| o[1] != 0.5),
        "a transition of episode A was drawn"
    );
}

#[test]
fn bad_settings_and_shapes_are_named() {
    let e = ReplayBuffer::new(1, 2, 3, 1).unwrap_err().to_string();
    assert!(e.contains("buffer_size"), "{e}");
    let mut buf = ReplayBuffer::new(8, 2, 3, 1).unwrap();
    let e = buf
        .add(
            &[0.0; 6],
            &[0.0; 2],
            &[0.0; 2],
            &[0.0; 5],
            &[false; 2],
            &[false; 2],
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("next_obs") && e.contains("expected 6"), "{e}");
    assert!(matches!(
        buf.sample(4, &mut ChaCha8Rng::seed_from_u64(0)),
        Err(ReplayError::Empty)
    ));
}

#[test]
fn a_saved_buffer_reads_back_equal_and_samples_the_same() {
    let env = LineGoal::new();
    let layout = GoalLayout::of(&env).unwrap();
    let mut buf = ReplayBuffer::new(8, 1, 3, 1).unwrap();
    add_episode(&mut buf, &[0.1, 0.2, 0.3], 1.0);
    add_episode(&mut buf, &[0.5, 0.6, 0.7, 0.8], 2.0);
    // Past the capacity: the first episode is overwritten and removed, the ring wrapped.
    add_episode(&mut buf, &[0.9, 1.0], 3.0);
    let bytes = buf.to_safetensors().unwrap();
    let back = ReplayBuffer::from_safetensors(&bytes, 8, 1, 3, 1).unwrap();
    assert_eq!(back, buf);
    let sample = |b: &ReplayBuffer| {
        sample_her(b, &env, &layout, 4, 32, &mut ChaCha8Rng::seed_from_u64(3)).unwrap()
    };
    assert_eq!(sample(&back), sample(&buf));
    // Readable as plain safetensors: the filled rows of each array.
    let t = safetensors::SafeTensors::deserialize(&bytes).unwrap();
    assert_eq!(t.tensor("obs").unwrap().shape(), &[8, 3]);
    // Another layout, or a damaged file, is refused with a reason.
    let e = ReplayBuffer::from_safetensors(&bytes, 16, 1, 3, 1).unwrap_err();
    assert!(e.to_string().contains("rows"), "{e}");
    let e = ReplayBuffer::from_safetensors(&bytes[..bytes.len() / 2], 8, 1, 3, 1).unwrap_err();
    assert!(matches!(e, ReplayError::BadFile(_)), "{e}");
    // A partly filled buffer saves only its rows.
    let mut small = ReplayBuffer::new(100, 1, 3, 1).unwrap();
    add_episode(&mut small, &[0.1, 0.2], 1.0);
    let t2 = small.to_safetensors().unwrap();
    let back = ReplayBuffer::from_safetensors(&t2, 100, 1, 3, 1).unwrap();
    assert_eq!(back, small);
    let t2 = safetensors::SafeTensors::deserialize(&t2).unwrap();
    assert_eq!(t2.tensor("rewards").unwrap().shape(), &[2]);
}
