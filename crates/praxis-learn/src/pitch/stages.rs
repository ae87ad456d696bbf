//! The experiment's stages — training, the tests, the learning curves, each comparison —
//! and the checkpoint after each (`checkpoint/stages.bin`, postcard, with the trained
//! System 1 in `system1/`): a resumed run takes the finished stages and runs the rest.

use std::path::{Path, PathBuf};

use praxis_env::tasks::pitch::PitchWorld;
use praxis_report::RunDir;

use super::baselines::{self, BaselineResult};
use super::{
    HitRule, NetworkKind, PitchConfig, PitchError, System1, TestResult, Training, board_targets,
    grid_targets, random_targets, test_targets, train,
};
use crate::{TrainControl, checkpoint_dir};

/// The stages finished so far, as `checkpoint/` holds them (`stages.bin`, postcard, and
/// the trained System 1 in `system1/`): training, the tests, the learning curves, then
/// each comparison. A resumed run takes these and runs the rest.
#[derive(Default, serde::Serialize, serde::Deserialize)]
pub(super) struct Stages {
    pub(super) training: Option<TrainingStage>,
    pub(super) tests: Option<[TestResult; 3]>,
    /// Per network (ANN, DBN), per run, the RMSE after each epoch.
    pub(super) curves: Option<[Vec<Vec<f64>>; 2]>,
    pub(super) baselines: Vec<BaselineResult>,
    #[serde(skip)]
    pub(super) system1: Option<System1>,
}

/// What the cognition loop produced, but System 1 (saved as a model), and the world's
/// noise state after it (the tests continue it).
#[derive(serde::Serialize, serde::Deserialize)]
pub(super) struct TrainingStage {
    data: Vec<super::Experience>,
    log: Vec<super::PitchRecord>,
    episodes: Vec<(u8, super::System2Episode)>,
    pitches: u64,
    rounds: usize,
    completed: bool,
    practice: super::Practice,
    world: praxis_env::tasks::pitch::NoiseState,
}

impl Stages {
    /// How many stages are done: the checkpoint's step.
    fn done(&self) -> usize {
        usize::from(self.training.is_some())
            + usize::from(self.tests.is_some())
            + usize::from(self.curves.is_some())
            + self.baselines.len()
    }

    /// The stages of the checkpoint; none before the first one.
    pub(super) fn load(checkpoint: &Path) -> Result<Stages, PitchError> {
        let Some((dir, step)) = checkpoint_dir::latest(checkpoint)? else {
            return Ok(Stages::default());
        };
        let path = dir.join("stages.bin");
        let mut stages: Stages =
            postcard::from_bytes(&checkpoint_dir::read(&path)?).map_err(|e| {
                checkpoint_dir::CheckpointError {
                    path: path.clone(),
                    why: format!("not the stages of a pitching run ({e})"),
                }
            })?;
        if stages.done() != step {
            return Err(checkpoint_dir::CheckpointError {
                path,
                why: format!("{} stages against the manifest's {step}", stages.done()),
            }
            .into());
        }
        if stages.training.is_some() {
            stages.system1 = Some(System1::load(&dir.join("system1"))?.0);
        }
        Ok(stages)
    }

    fn commit(&self, cfg: &PitchConfig, checkpoint: &Path) -> Result<(), PitchError> {
        checkpoint_dir::commit(checkpoint, self.done(), |fresh| {
            let bytes = postcard::to_stdvec(self).map_err(|e| checkpoint_dir::CheckpointError {
                path: fresh.join("stages.bin"),
                why: e.to_string(),
            })?;
            praxis_report::write_atomic(&fresh.join("stages.bin"), &bytes)?;
            if let Some(s1) = &self.system1 {
                s1.save(cfg, &fresh.join("system1"))?;
            }
            Ok::<(), PitchError>(())
        })
    }
}

/// What ends every stage: the checkpoint, then a stop if one was asked for.
pub(super) struct StageEnd<'a> {
    pub(super) cfg: &'a PitchConfig,
    pub(super) checkpoint: PathBuf,
    pub(super) dir: &'a Path,
    pub(super) control: TrainControl<'a>,
}

impl StageEnd<'_> {
    /// Commit `stages`; [`PitchError::Interrupted`] once a stop was asked for.
    fn finish(&self, stages: &Stages) -> Result<(), PitchError> {
        stages.commit(self.cfg, &self.checkpoint)?;
        if self.control.stopping() {
            RunDir::mark_interrupted(self.dir)?;
            return Err(PitchError::Interrupted {
                out: self.dir.to_owned(),
            });
        }
        Ok(())
    }
}

impl Stages {
    /// Training, the cognition loop: the checkpoint's (its world's noise state restored),
    /// or run now.
    pub(super) fn training(
        &mut self,
        end: &StageEnd,
        world: &mut PitchWorld,
        progress: &mut dyn FnMut(&str, u64),
    ) -> Result<Training, PitchError> {
        if let (Some(t), Some(s1)) = (&self.training, &self.system1) {
            world.set_noise_state(t.world.clone());
            return Ok(Training {
                system1: s1.clone(),
                data: t.data.clone(),
                log: t.log.clone(),
                episodes: t.episodes.clone(),
                pitches: t.pitches,
                rounds: t.rounds,
                completed: t.completed,
                practice: t.practice,
            });
        }
        let t = train(end.cfg, world, &mut |n| progress("training", n))?;
        self.training = Some(TrainingStage {
            data: t.data.clone(),
            log: t.log.clone(),
            episodes: t.episodes.clone(),
            pitches: t.pitches,
            rounds: t.rounds,
            completed: t.completed,
            practice: t.practice,
            world: world.noise_state(),
        });
        self.system1 = Some(t.system1.clone());
        end.finish(self)?;
        Ok(t)
    }

    /// The final test (the board, Fig 13), the 5 × 5 grid and the random points: System 1
    /// alone.
    pub(super) fn tests(
        &mut self,
        end: &StageEnd,
        world: &mut PitchWorld,
        system1: &System1,
    ) -> Result<[TestResult; 3], PitchError> {
        if let Some(t) = &self.tests {
            return Ok(t.clone());
        }
        let cfg = end.cfg;
        let radius = HitRule::Radius(cfg.hit_radius);
        let tests = [
            test_targets("final", system1, world, &board_targets(), HitRule::Board)?,
            test_targets("grid", system1, world, &grid_targets(5), radius)?,
            test_targets(
                "random",
                system1,
                world,
                &random_targets(cfg.random_points, cfg.seed ^ 0xF00D),
                radius,
            )?,
        ];
        self.tests = Some(tests.clone());
        end.finish(self)?;
        Ok(tests)
    }

    /// Fig 11's learning curves: ANN and DBN fitted `curve_runs` times on the experience
    /// System 1 was trained with (per network, per run, the RMSE after each epoch).
    pub(super) fn curves(
        &mut self,
        end: &StageEnd,
        training: &Training,
    ) -> Result<[Vec<Vec<f64>>; 2], PitchError> {
        if let Some(c) = &self.curves {
            return Ok(c.clone());
        }
        let cfg = end.cfg;
        let mut curves = [Vec::new(), Vec::new()];
        for r in 0..cfg.curve_runs {
            for (k, kind) in [NetworkKind::Ann, NetworkKind::Dbn].into_iter().enumerate() {
                let seed = cfg.seed.wrapping_add(1000 + r as u64);
                let (_, curve) = System1::fit(cfg, kind, &training.data, cfg.curve_epochs, seed);
                curves[k].push(curve);
            }
        }
        self.curves = Some(curves.clone());
        end.finish(self)?;
        Ok(curves)
    }

    /// Beyond the paper: the comparisons, each on a fresh world of the same seed, then PPO
    /// and SAC on `Pitch-v0` (their run folders `ppo_dir`, `sac_dir`) when `ppo_pitches`,
    /// `sac_pitches` > 0; each a stage.
    pub(super) fn baselines(
        &mut self,
        end: &StageEnd,
        ppo_dir: &Path,
        sac_dir: &Path,
        progress: &mut dyn FnMut(&str, u64),
    ) -> Result<Vec<BaselineResult>, PitchError> {
        let cfg = end.cfg;
        type Method = fn(&PitchConfig, &mut PitchWorld) -> Result<BaselineResult, PitchError>;
        let methods: [(&str, Method); 3] = [
            ("PSO alone", baselines::pso_alone),
            ("System 1 on random pitches", baselines::random_system1),
            ("ballistics + residual", baselines::ballistic_residual),
        ];
        for (k, (name, method)) in methods.into_iter().enumerate() {
            if k < self.baselines.len() {
                continue;
            }
            progress(name, 0);
            let mut w = PitchWorld::new(cfg.world())?;
            let result = method(cfg, &mut w)?;
            // The stage's own count once it is done (it runs on a world of its own).
            progress(name, result.pitches);
            self.baselines.push(result);
            end.finish(self)?;
        }
        type Learner =
            fn(&PitchConfig, &mut PitchWorld, &Path) -> Result<BaselineResult, PitchError>;
        let learners: [(&str, u64, &Path, Learner); 2] = [
            ("PPO", cfg.ppo_pitches, ppo_dir, baselines::ppo_pitch),
            ("SAC", cfg.sac_pitches, sac_dir, baselines::sac_pitch),
        ];
        for (algo, budget, dir, learner) in learners {
            let name = format!("{algo} on {}", cfg.pitcher.env_id());
            if budget == 0 || self.baselines.iter().any(|b| b.name == name) {
                continue;
            }
            progress(&name, 0);
            let mut w = PitchWorld::new(cfg.world())?;
            // A run cut short by the interruption starts again.
            if dir.exists() {
                std::fs::remove_dir_all(dir).map_err(|e| praxis_report::ReportError::Io {
                    path: dir.to_owned(),
                    source: e,
                })?;
            }
            let result = learner(cfg, &mut w, dir)?;
            progress(&name, result.pitches);
            self.baselines.push(result);
            end.finish(self)?;
        }
        Ok(self.baselines.clone())
    }
}
