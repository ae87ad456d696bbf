//! The pitching game: the cognition loop reaching 9/9, determinism, config errors, model
//! round trip, the comparisons.

use praxis_env::tasks::pitch::PitchWorld;
use praxis_learn::pitch::{
    self, HitRule, NetworkKind, PitchConfig, PitchError, System1, board_targets, read_targets,
    test_targets, train,
};

/// A small, noise-free configuration that trains in seconds.
fn tiny(seed: u64) -> PitchConfig {
    PitchConfig {
        seed,
        noise_angle_deg: 0.0,
        noise_velocity: 0.0,
        finetune_epochs: 20_000,
        accept_distance: 0.05,
        pso_iterations: 10,
        ..PitchConfig::default()
    }
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("praxis-pitch-{name}-{}", std::process::id()))
}

#[test]
fn the_cognition_loop_reaches_nine_of_nine_with_a_tiny_budget() {
    let cfg = tiny(0);
    let mut world = PitchWorld::new(cfg.world()).unwrap();
    let t = train(&cfg, &mut world, &mut |_| {}).unwrap();
    assert!(
        t.completed,
        "every training target within {}",
        cfg.accept_distance
    );
    assert_eq!(t.data.len(), 5, "one experience per training board");
    assert!(t.pitches > 5 && t.pitches < 3000, "pitches {}", t.pitches);
    assert_eq!(t.pitches, world.pitches());
    let r = test_targets(
        "final",
        &t.system1,
        &mut world,
        &board_targets(),
        HitRule::Board,
    )
    .unwrap();
    assert_eq!(
        r.hits(),
        9,
        "{:?}",
        r.pitches.iter().map(|p| p.landed).collect::<Vec<_>>()
    );
    // Every System 2 episode logs its fitness per iteration, and a solved one ends higher
    // than it started (Fig 12).
    let solved: Vec<_> = t
        .episodes
        .iter()
        .filter(|(_, e)| e.solution.is_some())
        .collect();
    assert!(!solved.is_empty());
    let mut searched = 0;
    for (_, e) in solved {
        // The swarm's mean fitness of an iteration never exceeds the best one found so far …
        assert_eq!(e.best_fitness.len(), e.mean_fitness.len());
        assert!(
            e.best_fitness
                .iter()
                .zip(&e.mean_fitness)
                .all(|(b, m)| m <= b),
            "{:?} {:?}",
            e.best_fitness,
            e.mean_fitness
        );
        // … and an episode that needed the search ended strictly better than it started.
        if e.best_fitness.len() > 1 {
            assert!(
                e.best_fitness.last() > e.best_fitness.first(),
                "{:?}",
                e.best_fitness
            );
            searched += 1;
        }
    }
    assert!(searched > 0, "some System 2 episode searched");
}

/// `hindsight`: System 2's misses that land on the square join System 1's data as the
/// parameters for where they landed — each one reproduces its landing, none crowds
/// another, and there are more of them than the accepted corrections alone.
#[test]
fn hindsight_keeps_system2s_misses_as_examples_of_where_they_landed() {
    let cfg = PitchConfig {
        hindsight: true,
        max_rounds: 1,
        ..tiny(0)
    };
    let mut world = PitchWorld::new(cfg.world()).unwrap();
    let t = train(&cfg, &mut world, &mut |_| {}).unwrap();
    let plain = {
        let cfg = PitchConfig {
            hindsight: false,
            ..cfg.clone()
        };
        let mut world = PitchWorld::new(cfg.world()).unwrap();
        train(&cfg, &mut world, &mut |_| {}).unwrap().data.len()
    };
    assert!(t.data.len() > plain, "{} vs {plain} examples", t.data.len());
    for (i, e) in t.data.iter().enumerate() {
        // The world is noise-free here: the same parameters land in the same place.
        let o = world.pitch_normalized(&e.params).unwrap();
        assert!(o.on_square);
        let d = (o.square[0] - e.landed[0]).hypot(o.square[1] - e.landed[1]);
        assert!(d < 1e-9, "example {i} lands {d} from where it was recorded");
        for f in &t.data[..i] {
            let gap = (f.landed[0] - e.landed[0]).hypot(f.landed[1] - e.landed[1]);
            assert!(gap > 2.0 * cfg.accept_distance, "examples {i} crowd: {gap}");
        }
    }
}

/// `hindsight_branch`: a miss joins System 1's data only where its parameters lie within
/// that distance of System 1's own answer for the place it landed — none at a branch of
/// (nearly) zero, System 1's and System 2's misses at a branch that admits everything.
#[test]
fn hindsight_branch_keeps_only_the_misses_on_system1s_branch() {
    let run = |branch: f64| {
        let cfg = PitchConfig {
            hindsight: true,
            hindsight_branch: branch,
            max_rounds: 1,
            ..tiny(0)
        };
        let mut world = PitchWorld::new(cfg.world()).unwrap();
        let t = train(&cfg, &mut world, &mut |_| {}).unwrap();
        let accepted = t.log.iter().filter(|r| r.accepted).count();
        (t.data.len(), accepted)
    };
    let (narrow, accepted) = run(1e-12);
    assert_eq!(
        narrow, accepted,
        "only the accepted pitches at a zero branch"
    );
    let (wide, accepted) = run(1.0);
    assert!(wide > accepted, "{wide} examples vs {accepted} accepted");
    let bad = PitchConfig {
        hindsight_branch: -0.1,
        ..tiny(0)
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("hindsight_branch"), "{e}");
}

/// `explore_pitches`: after every refit System 1 pitches at that many targets anywhere on
/// the square (logged as System 1's, counted), and those on its branch join its data;
/// without hindsight's branch test the setting is refused, naming it.
#[test]
fn exploration_pitches_are_counted_and_teach_system1() {
    let cfg = PitchConfig {
        hindsight: true,
        hindsight_branch: 0.1,
        max_rounds: 1,
        finetune_epochs: 2000,
        ..tiny(1)
    };
    let explored = PitchConfig {
        explore_pitches: 6,
        ..cfg.clone()
    };
    let run = |cfg: &PitchConfig| {
        let mut world = PitchWorld::new(cfg.world()).unwrap();
        let t = train(cfg, &mut world, &mut |_| {}).unwrap();
        assert_eq!(t.pitches, world.pitches());
        assert_eq!(t.pitches as usize, t.log.len(), "every pitch logged");
        t
    };
    let (plain, more) = (run(&cfg), run(&explored));
    let off_target = |t: &pitch::Training| {
        // System 1's pitches at targets that are not training boards' centres.
        let centres = board_targets();
        t.log
            .iter()
            .filter(|r| r.stage == pitch::Stage::System1 && !centres.contains(&r.target))
            .count()
    };
    assert_eq!(off_target(&plain), 0);
    let refits = more.episodes.len();
    assert!(refits > 0, "some System 2 episode, so some refit");
    assert_eq!(
        off_target(&more),
        6 * refits,
        "six exploration pitches per refit"
    );
    assert_eq!(run(&explored).log, more.log, "deterministic per seed");
    let bad = PitchConfig {
        explore_pitches: 4,
        hindsight_branch: 0.0,
        ..cfg
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("explore_pitches"), "{e}");
}

/// `practice_pitches`: after training System 1 alone pitches at uniform targets, logged
/// as practice and counted; a round short of `practice_hit_rate` teaches System 1 its own
/// pitches and refits it, up to `practice_rounds`; a round that meets the rate ends it;
/// the settings are checked, naming them.
#[test]
fn practice_rounds_are_counted_and_stop_at_the_hit_rate() {
    let cfg = PitchConfig {
        hindsight: true,
        hindsight_branch: 0.1,
        max_rounds: 1,
        finetune_epochs: 2000,
        practice_pitches: 8,
        practice_rounds: 3,
        practice_hit_rate: 1.0,
        ..tiny(1)
    };
    let run = |cfg: &PitchConfig| {
        let mut world = PitchWorld::new(cfg.world()).unwrap();
        let t = train(cfg, &mut world, &mut |_| {}).unwrap();
        assert_eq!(t.pitches, world.pitches(), "practice pitches count");
        assert_eq!(t.pitches as usize, t.log.len(), "every pitch logged");
        let practised = t
            .log
            .iter()
            .filter(|r| r.stage == pitch::Stage::Practice)
            .count();
        assert_eq!(practised, 8 * t.practice.rounds, "{:?}", t.practice);
        t
    };
    // Every pitch within the hit radius is more than this System 1 does: all rounds run.
    let strict = run(&cfg);
    assert_eq!(strict.practice.rounds, 3, "{:?}", strict.practice);
    assert!(!strict.practice.passed && strict.practice.last_hits < 8);
    // The first two rounds' pitches that landed on the square taught System 1.
    let taught = strict
        .log
        .iter()
        .filter(|r| r.stage == pitch::Stage::Practice && r.on_square)
        .take(16)
        .filter(|r| {
            strict
                .data
                .iter()
                .any(|e| e.landed == r.landed && e.params == r.params)
        })
        .count();
    assert!(taught > 0, "no practice pitch in System 1's data");
    assert_eq!(run(&cfg).log, strict.log, "deterministic per seed");
    // A rate that one hit meets, in a radius that this System 1 meets, ends practice
    // after its first round.
    let easy = run(&PitchConfig {
        practice_hit_rate: 0.01,
        hit_radius: 0.6,
        ..cfg.clone()
    });
    assert_eq!(easy.practice.rounds, 1, "{:?}", easy.practice);
    assert!(easy.practice.passed && easy.practice.last_hits >= 1);
    for (bad, key) in [
        (
            PitchConfig {
                hindsight_branch: 0.0,
                ..cfg.clone()
            },
            "practice_pitches",
        ),
        (
            PitchConfig {
                practice_hit_rate: 0.0,
                ..cfg.clone()
            },
            "practice_hit_rate",
        ),
        (
            PitchConfig {
                practice_hit_rate: 1.5,
                ..cfg.clone()
            },
            "practice_hit_rate",
        ),
    ] {
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
    }
}

/// The Panda's defaults are the paper's loop with the options that make it learn the
/// Panda's map; the humanoid's are the paper's.
#[test]
fn each_pitcher_has_its_defaults() {
    use praxis_env::tasks::pitch::Pitcher;
    assert_eq!(
        PitchConfig::defaults_for(Pitcher::Humanoid),
        PitchConfig::default()
    );
    let panda = PitchConfig::defaults_for(Pitcher::Panda);
    panda.validate().unwrap();
    assert_eq!(panda.pitcher, Pitcher::Panda);
    assert!(panda.hindsight && panda.hindsight_branch > 0.0);
    assert!(panda.explore_pitches > 0 && panda.practice_pitches > 0);
    // Everything else is the paper's.
    let paper = PitchConfig {
        pitcher: Pitcher::Panda,
        hidden: panda.hidden.clone(),
        hindsight: true,
        hindsight_branch: panda.hindsight_branch,
        explore_pitches: panda.explore_pitches,
        practice_pitches: panda.practice_pitches,
        practice_rounds: panda.practice_rounds,
        practice_hit_rate: panda.practice_hit_rate,
        ..PitchConfig::default()
    };
    assert_eq!(panda, paper);
}

#[test]
fn training_is_deterministic_for_a_seed() {
    let mut cfg = tiny(3);
    cfg.max_rounds = 1;
    let run = || {
        let mut world = PitchWorld::new(cfg.world()).unwrap();
        let t = train(&cfg, &mut world, &mut |_| {}).unwrap();
        (t.log, t.system1.predict([0.3, 0.6]))
    };
    assert_eq!(run(), run());
}

#[test]
fn bad_configs_are_clear_errors() {
    let neg = PitchConfig {
        finetune_learning_rate: -0.5,
        ..PitchConfig::default()
    };
    let e = neg.validate().unwrap_err().to_string();
    assert!(
        e.contains("finetune_learning_rate") && e.contains("-0.5"),
        "{e}"
    );
    let empty = PitchConfig {
        training_targets: vec![],
        ..PitchConfig::default()
    };
    let e = empty.validate().unwrap_err().to_string();
    assert!(e.contains("training_targets") && e.contains("empty"), "{e}");
    let e = PitchConfig::parse("seed = 1\ntraining_targets = [1, 10]\n", "c.txt")
        .unwrap_err()
        .to_string();
    assert!(e.contains("1 to 9"), "{e}");
    let e = PitchConfig::parse("seed = 1\nparticles = \"three\"\n", "c.txt").unwrap_err();
    assert!(
        matches!(
            &e,
            PitchError::Report(praxis_report::ReportError::BadConfig { line: Some(2), .. })
        ) && e.to_string().contains("c.txt:2"),
        "{e}"
    );
    let e = PitchConfig::parse("speed = 3\n", "c.txt")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown field `speed`") && e.contains("c.txt:1"),
        "{e}"
    );
    let e = PitchConfig::parse("noise_velocity = nan\n", "c.txt")
        .unwrap_err()
        .to_string();
    assert!(e.contains("noise_velocity"), "{e}");
}

#[test]
fn config_text_round_trips() {
    let cfg = PitchConfig {
        seed: 7,
        hidden: vec![4, 3],
        training_targets: vec![1, 5, 9],
        baselines: false,
        ..PitchConfig::default()
    };
    assert_eq!(
        PitchConfig::parse(&cfg.to_text().unwrap(), "x").unwrap(),
        cfg
    );
}

#[test]
fn system1_saves_and_loads() {
    let cfg = tiny(1);
    let data: Vec<_> = board_targets()
        .iter()
        .map(|&t| pitch::Experience {
            landed: t,
            params: [t[0], t[1], 0.5, 1.0 - t[0]],
        })
        .collect();
    let (s1, _) = System1::fit(&cfg, NetworkKind::Dbn, &data, 200, 1);
    let dir = temp("model");
    s1.save(&cfg, &dir).unwrap();
    let (back, back_cfg) = System1::load(&dir).unwrap();
    assert_eq!(back_cfg, cfg);
    for t in board_targets() {
        assert_eq!(back.predict(t), s1.predict(t));
    }
    let e = System1::load(&temp("missing")).unwrap_err().to_string();
    assert!(e.contains("pitch_config.txt"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn targets_files_are_checked() {
    let path = temp("targets.csv");
    std::fs::write(&path, "x,y\n0.5,0.5\n0.2,oops\n").unwrap();
    let e = read_targets(&path).unwrap_err().to_string();
    assert!(e.contains(":3:") && e.contains("oops"), "{e}");
    std::fs::write(&path, "x,y\n0.5,0.5\n0.1, 0.9\n").unwrap();
    assert_eq!(read_targets(&path).unwrap(), vec![[0.5, 0.5], [0.1, 0.9]]);
    std::fs::write(&path, "x,y\n").unwrap();
    assert!(read_targets(&path).is_err());
    // Without a header every row is a target (none dropped); three columns are refused.
    std::fs::write(&path, "0.5,0.5\n0.1,0.9\n").unwrap();
    assert_eq!(read_targets(&path).unwrap(), vec![[0.5, 0.5], [0.1, 0.9]]);
    std::fs::write(&path, "x,y\n0.5,0.5,0.3\n").unwrap();
    let e = read_targets(&path).unwrap_err().to_string();
    assert!(e.contains(":2:"), "{e}");
    let _ = std::fs::remove_file(path);
}

#[test]
fn ballistics_with_a_residual_reaches_nine_of_nine() {
    let cfg = tiny(0);
    let mut world = PitchWorld::new(cfg.world()).unwrap();
    let r = pitch::baselines::ballistic_residual(&cfg, &mut world).unwrap();
    assert!(r.reached, "{r:?}");
    assert_eq!(r.pitches, world.pitches());
}

/// Training pitches of the README's headline result (the figure the README,
/// docs/pitching.md and the Results table print).
const HEADLINE_TRAINING_PITCHES: u64 = 3328;
/// Its hits on the 5×5 grid and on the random points (of 100), as documented.
const HEADLINE_GRID_HITS: usize = 25;
const HEADLINE_RANDOM_HITS: usize = 96;

/// The README's headline result: `praxis pitch` on its bundled defaults (noise on,
/// acceptance 0.015, seed 0) — the documented figures: 3328 training pitches, 9/9 boards,
/// 25/25 and 96/100 on the denser grids. About 3 minutes in the test profile on 2 cores: ignored by `cargo test`,
/// run by `.ci/run` with `cargo test -- --ignored`.
#[test]
#[ignore = "the full experiment: ~3 min (run by .ci/run)"]
fn readme_headline_pitching_result() {
    let dir = temp("headline");
    let _ = std::fs::remove_dir_all(&dir);
    let defaults = PitchConfig::default();
    assert_eq!((defaults.seed, defaults.accept_distance), (0, 0.015));
    // The RL comparisons run last, on worlds of their own, and change no figure asserted
    // here (their own tests: ppo.rs, `the_sac_comparison_counts_…`): left out for time.
    let cfg = PitchConfig {
        ppo_pitches: 0,
        sac_pitches: 0,
        ..defaults
    };
    let s = pitch::run_experiment(&cfg, &dir, &mut |_, _| {}).unwrap();
    assert_eq!(s.final_hits, 9, "final test: hits {}/9", s.final_hits);
    assert!(s.completed);
    assert_eq!(s.training_pitches, HEADLINE_TRAINING_PITCHES);
    assert_eq!(s.grid_hits, HEADLINE_GRID_HITS);
    assert_eq!((s.random_hits, s.random_total), (HEADLINE_RANDOM_HITS, 100));
    let _ = std::fs::remove_dir_all(&dir);
}

/// the experiment checkpoints after every stage; stopped after training (with
/// actuator noise, so the tests depend on the world's noise state carried over) and
/// resumed, it writes exactly the uninterrupted run's tests, curves and model.
#[test]
fn an_interrupted_experiment_resumes_to_the_uninterrupted_result() {
    use praxis_learn::TrainControl;
    use std::sync::atomic::{AtomicBool, Ordering};
    let cfg = PitchConfig {
        noise_angle_deg: 0.02,
        noise_velocity: 0.0005,
        random_points: 10,
        curve_runs: 1,
        curve_epochs: 30,
        baselines: false,
        ..tiny(4)
    };
    let whole = temp("resume-whole");
    let _ = std::fs::remove_dir_all(&whole);
    pitch::run_experiment(&cfg, &whole, &mut |_, _| {}).unwrap();
    let out = temp("resume-stopped");
    let _ = std::fs::remove_dir_all(&out);
    let stop = AtomicBool::new(false);
    let control = TrainControl {
        mode: praxis_learn::RunMode::New,
        stop: Some(&stop),
    };
    let e = pitch::run_experiment_with(&cfg, &out, control, &mut |stage, _| {
        if stage == "training" {
            stop.store(true, Ordering::SeqCst);
        }
    })
    .unwrap_err();
    assert!(matches!(e, PitchError::Interrupted { .. }), "{e}");
    let status = || std::fs::read_to_string(out.join("status.txt")).unwrap();
    assert_eq!(status().trim(), "interrupted");
    assert!(
        !out.join("final_test.csv").exists(),
        "the tests did not run"
    );
    let resume = TrainControl {
        mode: praxis_learn::RunMode::Resume,
        stop: None,
    };
    let mut stages = Vec::new();
    pitch::run_experiment_with(&cfg, &out, resume, &mut |stage, _| {
        stages.push(stage.to_string())
    })
    .unwrap();
    assert!(!stages.iter().any(|s| s == "training"), "{stages:?}");
    assert_eq!(status().trim(), "complete");
    for f in [
        "training_pitches.csv",
        "final_test.csv",
        "grid_test.csv",
        "random_test.csv",
        "learning_curves.csv",
        "metrics.csv",
        "model/weights.safetensors",
    ] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(out.join(f)).unwrap(),
            "{f} differs from the uninterrupted run's"
        );
    }
}

/// `curve_runs = 0` runs no learning curves: no curve file, and the summary says so
/// instead of a table of means over no runs ("-0.0000 ± -0.0000").
#[test]
fn no_curve_runs_write_no_curves() {
    let cfg = PitchConfig {
        random_points: 5,
        curve_runs: 0,
        baselines: false,
        finetune_epochs: 500,
        max_rounds: 2,
        ..tiny(2)
    };
    let dir = temp("no-curves");
    let _ = std::fs::remove_dir_all(&dir);
    pitch::run_experiment(&cfg, &dir, &mut |_, _| {}).unwrap();
    assert!(!dir.join("learning_curves.csv").exists());
    let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(
        summary.contains("Fig 11: not run (`curve_runs = 0`)"),
        "{summary}"
    );
    assert!(!summary.contains("-0.0000"), "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each comparison beyond the paper reports its own pitch count when it is done (the
/// progress line said "0 pitches" for every one).
#[test]
fn the_baselines_report_their_pitches_to_the_progress() {
    let cfg = PitchConfig {
        random_points: 5,
        curve_runs: 0,
        baselines: true,
        ppo_pitches: 0,
        sac_pitches: 0,
        finetune_epochs: 200,
        max_rounds: 2,
        pso_iterations: 5,
        ..tiny(2)
    };
    let dir = temp("baseline-progress");
    let _ = std::fs::remove_dir_all(&dir);
    let mut seen: Vec<(String, u64)> = Vec::new();
    let s = pitch::run_experiment(&cfg, &dir, &mut |stage, n| seen.push((stage.to_owned(), n)))
        .unwrap();
    assert_eq!(s.baselines.len(), 3);
    // Per comparison: its start (0 so far), then its count.
    let tail: Vec<u64> = seen[seen.len() - 6..].iter().map(|(_, n)| *n).collect();
    let counts: Vec<u64> = s.baselines.iter().map(|b| b.pitches).collect();
    assert_eq!(tail, [0, counts[0], 0, counts[1], 0, counts[2]], "{seen:?}");
    assert!(counts.iter().all(|&n| n > 0), "{counts:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `pitcher = "panda"` selects the Panda's world (its motor ranges, its square centre), is
/// written to and read back from `config.txt`, and an unknown pitcher is an error naming it.
#[test]
fn the_pitcher_is_a_setting() {
    use praxis_env::tasks::pitch::{MotorRanges, Pitcher};
    let panda = PitchConfig {
        pitcher: Pitcher::Panda,
        ..PitchConfig::default()
    };
    let text = panda.to_text().unwrap();
    assert!(text.contains("pitcher = \"panda\""), "{text}");
    assert_eq!(PitchConfig::parse(&text, "c.txt").unwrap(), panda);
    let world = panda.world();
    assert_eq!(world.pitcher, Pitcher::Panda);
    assert_eq!(world.ranges, MotorRanges::panda());
    assert_eq!(world.square.distance, 1.40);
    assert_eq!(world.noise_velocity, panda.noise_velocity);
    assert_eq!(PitchConfig::default().world().pitcher, Pitcher::Humanoid);
    // The ballistic baseline models the humanoid's joints: on the Panda it says it did
    // not run rather than pitch with the wrong model.
    let mut w = PitchWorld::new(world).unwrap();
    let b = praxis_learn::pitch::baselines::ballistic_residual(&panda, &mut w).unwrap();
    assert_eq!((b.pitches, w.pitches()), (0, 0));
    assert!(b.note.contains("not run"), "{}", b.note);
    let e = PitchConfig::parse("pitcher = \"robot\"\n", "c.txt")
        .unwrap_err()
        .to_string();
    assert!(e.contains("pitcher") || e.contains("robot"), "{e}");
}

/// SAC on `Pitch-v0`, the comparison's learner: its training pitches (two chunks, the
/// second resumed from the first's checkpoint) and every nine-board test's pitches are
/// counted, and its run folder keeps the deterministic policy.
#[test]
fn the_sac_comparison_counts_its_training_and_test_pitches() {
    let cfg = PitchConfig {
        sac_pitches: 512,
        ..tiny(3)
    };
    let dir = temp("sac");
    let _ = std::fs::remove_dir_all(&dir);
    let mut world = PitchWorld::new(cfg.world()).unwrap();
    let r = pitch::baselines::sac_pitch_every(&cfg, &mut world, &dir, 256).unwrap();
    assert_eq!(r.name, "SAC on Pitch-v0");
    // 512 SAC pitches (on its own env), then nine test pitches per chunk in `world`.
    let tests = if r.reached { world.pitches() / 9 } else { 2 };
    assert_eq!(world.pitches(), 9 * tests, "{}", r.note);
    assert_eq!(r.pitches, 512 + world.pitches(), "{}", r.note);
    assert!(r.note.contains("512 SAC pitches"), "{}", r.note);
    assert!(praxis_learn::offpolicy::OffPolicyPolicy::is_at(&dir));
    let _ = std::fs::remove_dir_all(&dir);
}
