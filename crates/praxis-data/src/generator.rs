//! The parallel dataset generator of thesis §3.1.4.1 (Fig 3.1): producers draw samples,
//! one consumer writes them.
//!
//! The `samples` draws are split into chunks of `chunk` draws; chunk `k` is drawn from its
//! own ChaCha8 stream `(seed, k)`. Workers take the next chunk index from a shared counter,
//! draw it (uniform joint values of the enabled DoFs within their limits, the others at
//! rest; FK; collision check; optionally the energy simulation) and send it over a bounded
//! channel. The writer — the calling thread — puts chunks back in index order and appends
//! them to the HDF5 file, so the file's contents depend on the seed and the chunk size,
//! never on the worker count or the scheduling.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use praxis_robot::{CollisionChecker, Contact, DofMask, KinematicTree, RobotModel};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::{DataError, DatasetMeta, DatasetWriter, EnergyConfig, EnergySim};

/// What a generator run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateReport {
    /// Joint vectors drawn.
    pub drawn: u64,
    /// Samples written.
    pub kept: u64,
    /// Samples pruned because a link reached below the floor.
    pub pruned_floor: u64,
    /// Samples pruned because two links collided.
    pub pruned_self_collision: u64,
    /// Energy moves that had not settled by `max_seconds` (kept; energy up to then).
    pub unsettled: u64,
    /// Wall time (s).
    pub seconds: f64,
}

impl GenerateReport {
    /// Fraction of drawn samples pruned.
    pub fn pruned_fraction(&self) -> f64 {
        (self.pruned_floor + self.pruned_self_collision) as f64 / self.drawn.max(1) as f64
    }

    /// Drawn samples per second.
    pub fn samples_per_second(&self) -> f64 {
        self.drawn as f64 / self.seconds.max(1e-9)
    }
}

/// Builds a [`Generator`].
#[derive(Debug, Clone)]
pub struct GeneratorBuilder {
    model: RobotModel,
    dof: Vec<String>,
    samples: u64,
    workers: usize,
    seed: u64,
    chunk: Option<usize>,
    energy: Option<EnergyConfig>,
}

/// Draws per chunk of a plain dataset unless set.
pub const DEFAULT_CHUNK: usize = 4096;
/// Draws per chunk when every draw is simulated for its energy (small, so the slow work
/// spreads over the workers).
pub const DEFAULT_ENERGY_CHUNK: usize = 64;

impl GeneratorBuilder {
    /// A generator for `model`: all joints, 10⁶ samples, one worker per core, seed 0,
    /// chunks of [`DEFAULT_CHUNK`] draws ([`DEFAULT_ENERGY_CHUNK`] with energy), no energy.
    pub fn new(model: &RobotModel) -> Self {
        GeneratorBuilder {
            dof: (0..model.dof())
                .map(|i| model.actuated_joint(i).name.clone())
                .collect(),
            model: model.clone(),
            samples: 1_000_000,
            workers: std::thread::available_parallelism().map_or(1, |n| n.get()),
            seed: 0,
            chunk: None,
            energy: None,
        }
    }

    /// The enabled joints (names or aliases); the others stay at the rest pose.
    pub fn dof<S: AsRef<str>>(mut self, names: &[S]) -> Self {
        self.dof = names.iter().map(|s| s.as_ref().to_owned()).collect();
        self
    }

    /// Joint vectors to draw (pruned ones included).
    pub fn samples(mut self, n: u64) -> Self {
        self.samples = n;
        self
    }

    /// Producer threads.
    pub fn workers(mut self, n: usize) -> Self {
        self.workers = n;
        self
    }

    /// The seed every chunk's stream derives from.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Draws per chunk (part of what the file's contents depend on).
    pub fn chunk(mut self, rows: usize) -> Self {
        self.chunk = Some(rows);
        self
    }

    /// Compute each sample's energy with this simulation (`None`: no energy column).
    pub fn energy(mut self, config: Option<EnergyConfig>) -> Self {
        self.energy = config;
        self
    }

    /// Check the settings.
    pub fn build(self) -> Result<Generator, DataError> {
        let mask = DofMask::from_names(&self.model, &self.dof)?;
        if mask.count() == 0 {
            return Err(DataError::Config {
                field: "dof",
                why: "enable at least one joint".into(),
            });
        }
        if self.samples == 0 {
            return Err(DataError::Config {
                field: "samples",
                why: "must be at least 1".into(),
            });
        }
        if self.workers == 0 {
            return Err(DataError::Config {
                field: "workers",
                why: "must be at least 1".into(),
            });
        }
        let chunk = self.chunk.unwrap_or(if self.energy.is_some() {
            DEFAULT_ENERGY_CHUNK
        } else {
            DEFAULT_CHUNK
        });
        if chunk == 0 {
            return Err(DataError::Config {
                field: "chunk",
                why: "must be at least 1".into(),
            });
        }
        // Build the kinematic tools once here, so a model without collision shapes fails
        // before any thread starts.
        CollisionChecker::new(&self.model)?;
        if let Some(e) = self.energy {
            EnergySim::new(&self.model, mask.clone(), e)?;
        }
        Ok(Generator {
            model: self.model,
            dof: self.dof,
            mask,
            samples: self.samples,
            workers: self.workers,
            seed: self.seed,
            chunk,
            energy: self.energy,
        })
    }
}

/// The dataset generator; see the module documentation.
#[derive(Debug, Clone)]
pub struct Generator {
    model: RobotModel,
    dof: Vec<String>,
    mask: DofMask,
    samples: u64,
    workers: usize,
    seed: u64,
    chunk: usize,
    energy: Option<EnergyConfig>,
}

/// One chunk's kept samples and counts.
#[derive(Debug, Default)]
struct Chunk {
    drawn: u64,
    cartesian: Vec<[f64; 3]>,
    joints: Vec<f64>,
    energy: Vec<f64>,
    floor: u64,
    self_collision: u64,
    unsettled: u64,
}

/// What one worker owns.
struct Tools {
    kinematics: KinematicTree,
    checker: CollisionChecker,
    energy: Option<EnergySim>,
}

impl Generator {
    /// Number of chunks the draws are split into.
    pub fn chunks(&self) -> usize {
        self.samples.div_ceil(self.chunk as u64) as usize
    }

    /// Metadata of the file this generator writes (counts filled in by [`Generator::run`]).
    pub fn meta(&self) -> DatasetMeta {
        let source = self.model.source();
        let mut meta = DatasetMeta::new(
            &source
                .spec()
                .unwrap_or_else(|| self.model.name().to_owned()),
            &self.dof,
            &self.model.link(self.model.end_effector()).name,
            self.seed,
        );
        meta.urdf_sha256 = source.sha256().map(str::to_owned);
        meta.energy_definition = self.energy.map(|e| e.definition());
        meta
    }

    fn tools(&self) -> Result<Tools, DataError> {
        Ok(Tools {
            kinematics: KinematicTree::new(&self.model),
            checker: CollisionChecker::new(&self.model)?,
            energy: match self.energy {
                Some(e) => Some(EnergySim::new(&self.model, self.mask.clone(), e)?),
                None => None,
            },
        })
    }

    /// Draw chunk `k`; `None` once `stop` is set (checked at every sample: an energy
    /// move takes a simulated 4 s at most, so a stop is seen within milliseconds).
    fn draw_chunk(
        &self,
        k: usize,
        tools: &mut Tools,
        stop: &AtomicBool,
    ) -> Result<Option<Chunk>, DataError> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k as u64);
        let start = k as u64 * self.chunk as u64;
        let drawn = (self.samples - start).min(self.chunk as u64);
        let ee = self.model.end_effector();
        let mut q = self.model.rest_pose().to_vec();
        let mut frames = tools.kinematics.frames_buffer();
        let mut scratch = tools.checker.scratch();
        let mut out = Chunk {
            drawn,
            ..Chunk::default()
        };
        for _ in 0..drawn {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            self.mask.sample(&self.model, &mut rng, &mut q);
            match tools.checker.check_with(&q, &mut scratch)? {
                Some(Contact::Floor { .. }) => {
                    out.floor += 1;
                    continue;
                }
                Some(Contact::SelfCollision { .. }) => {
                    out.self_collision += 1;
                    continue;
                }
                None => {}
            }
            let p = tools
                .kinematics
                .forward_link(&q, ee, &mut frames)?
                .translation;
            let row = self.mask.reduce(&q);
            if let Some(sim) = tools.energy.as_mut() {
                let (e, settled) = sim.energy(&row)?;
                out.energy.push(e);
                out.unsettled += u64::from(!settled);
            }
            out.cartesian.push([p.x, p.y, p.z]);
            out.joints.extend_from_slice(&row);
        }
        Ok(Some(out))
    }

    /// Generate the dataset into `out` (HDF5, written under a temporary name and renamed
    /// when complete). `progress(drawn)` is called after each chunk is written.
    pub fn run(&self, out: &Path, progress: impl FnMut(u64)) -> Result<GenerateReport, DataError> {
        self.run_until(out, progress, &AtomicBool::new(false))
    }

    /// [`Generator::run`] that stops when `stop` is set (Ctrl-C): the workers finish their
    /// chunk, the temporary file is deleted and [`DataError::Interrupted`] is returned, so an
    /// interrupted run leaves neither a partial file nor a file under the final name.
    pub fn run_until(
        &self,
        out: &Path,
        mut progress: impl FnMut(u64),
        stop: &AtomicBool,
    ) -> Result<GenerateReport, DataError> {
        let started = Instant::now();
        let mut meta = self.meta();
        let mut writer = DatasetWriter::create(out, &meta, self.energy.is_some())?;
        let chunks = self.chunks();
        let next = AtomicUsize::new(0);
        let workers = self.workers.min(chunks).max(1);
        let (tx, rx) = mpsc::sync_channel::<Result<(usize, Chunk), DataError>>(2 * workers);
        let mut report = GenerateReport {
            drawn: 0,
            kept: 0,
            pruned_floor: 0,
            pruned_self_collision: 0,
            unsettled: 0,
            seconds: 0.0,
        };
        let written: Result<(), DataError> = std::thread::scope(|s| {
            for _ in 0..workers {
                let tx = tx.clone();
                let next = &next;
                s.spawn(move || {
                    let mut tools = match self.tools() {
                        Ok(t) => t,
                        Err(e) => {
                            let _ = tx.send(Err(e));
                            return;
                        }
                    };
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        if k >= chunks {
                            return;
                        }
                        let chunk = match self.draw_chunk(k, &mut tools, stop) {
                            Ok(Some(c)) => Ok((k, c)),
                            // Stopped: the writer sees the flag too.
                            Ok(None) => return,
                            Err(e) => Err(e),
                        };
                        let failed = chunk.is_err();
                        // A closed channel means the writer stopped: stop too.
                        if tx.send(chunk).is_err() || failed {
                            return;
                        }
                    }
                });
            }
            drop(tx);
            // The receiver is owned here and dropped before the scope joins the workers, so
            // a stop or an error unblocks any worker waiting to send (it sees the closed
            // channel and returns).
            let rx = rx;
            let mut pending = BTreeMap::new();
            let mut expected = 0usize;
            let mut received = || -> Result<(), DataError> {
                loop {
                    // The flag is looked at while waiting too: a stop is not held up by a
                    // slow chunk.
                    let message = rx.recv_timeout(std::time::Duration::from_millis(20));
                    if stop.load(Ordering::Relaxed) {
                        return Err(DataError::Interrupted {
                            path: out.to_owned(),
                        });
                    }
                    let message = match message {
                        Ok(m) => m,
                        Err(mpsc::RecvTimeoutError::Timeout) => continue,
                        Err(mpsc::RecvTimeoutError::Disconnected) => break,
                    };
                    let (k, chunk) = message?;
                    pending.insert(k, chunk);
                    while let Some(chunk) = pending.remove(&expected) {
                        writer.append(
                            &chunk.cartesian,
                            &chunk.joints,
                            self.energy.map(|_| chunk.energy.as_slice()),
                        )?;
                        report.drawn += chunk.drawn;
                        report.kept += chunk.cartesian.len() as u64;
                        report.pruned_floor += chunk.floor;
                        report.pruned_self_collision += chunk.self_collision;
                        report.unsettled += chunk.unsettled;
                        expected += 1;
                        progress(report.drawn);
                    }
                }
                if expected == chunks {
                    Ok(())
                } else {
                    Err(DataError::Worker)
                }
            };
            let result = received();
            drop(rx);
            result
        });
        written?;
        meta.drawn = report.drawn;
        meta.pruned_floor = report.pruned_floor;
        meta.pruned_self_collision = report.pruned_self_collision;
        writer.finish(&meta)?;
        report.seconds = started.elapsed().as_secs_f64();
        Ok(report)
    }
}
