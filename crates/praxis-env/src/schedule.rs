//! How a [`VectorEnv`](crate::VectorEnv) spreads a step over threads: always across its
//! worker threads, always on the calling thread, or whichever of the two the machine's
//! load makes faster, measured as it runs ([`Schedule::Adaptive`], the default).

/// How a vector env steps its environments. The results never depend on it (each
/// environment's step depends only on its own state); only the time does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Schedule {
    /// The environments split across the worker threads, every step.
    Parallel,
    /// Every environment on the calling thread, one after the other.
    Serial,
    /// Each step timed, and the faster of the two kept: on a quiet machine the worker
    /// threads, but where another process (or PyTorch's own threads) holds the cores, the
    /// calling thread alone, which then does not wait for a worker that is not running.
    /// The slower one runs again for a few steps every 64, so the choice follows the load
    /// as it comes and goes.
    #[default]
    Adaptive,
}

impl Schedule {
    /// Every schedule, the default first.
    pub const ALL: [Schedule; 3] = [Schedule::Adaptive, Schedule::Parallel, Schedule::Serial];

    /// The schedule of a name: `adaptive`, `parallel` or `serial` (see [`Schedule::name`]).
    pub fn parse(name: &str) -> Option<Schedule> {
        Schedule::ALL.into_iter().find(|s| s.name() == name)
    }

    /// Its name, as [`Schedule::parse`] reads it.
    pub fn name(self) -> &'static str {
        match self {
            Schedule::Parallel => "parallel",
            Schedule::Serial => "serial",
            Schedule::Adaptive => "adaptive",
        }
    }
}

/// The measurements behind [`Schedule::Adaptive`]: a running mean of the seconds a step
/// took each way, and where the current run of steps stands. The slower way is measured
/// in bursts of [`Adaptive::BURST`] steps whose first is not counted: a way that has not
/// run for a while starts cold (worker threads asleep, caches of the other way), and a
/// single cold step would make it look slower than it is.
#[derive(Debug, Clone, Default)]
pub(crate) struct Adaptive {
    /// Mean seconds of a step on the worker threads (`None`: not measured yet).
    parallel: Option<f64>,
    /// Mean seconds of a step on the calling thread.
    serial: Option<f64>,
    /// Steps since the last burst of the slower way ended.
    since_burst: u64,
    /// The burst under way: its way and the steps it has taken.
    burst: Option<(bool, u64)>,
}

impl Adaptive {
    /// Every this many steps the way that is slower by the current means runs a burst, so
    /// that a change of load shows in its mean.
    pub(crate) const RETRY: u64 = 64;
    /// Steps of a burst (the first one not counted).
    pub(crate) const BURST: u64 = 4;
    /// The weight of the newest counted measurement in a mean: a memory of about ten
    /// steps, because under load a step on the workers is fast most of the time and
    /// thousands of microseconds slow now and then (a worker waiting for its core), and a
    /// short memory would take a lucky burst for the truth. A change of load then shows
    /// after a few bursts.
    const WEIGHT: f64 = 0.1;

    /// Whether the next step runs on the worker threads: a burst of each way first, then
    /// the faster by its mean, with a burst of the other every [`Adaptive::RETRY`] steps.
    pub(crate) fn parallel_next(&mut self) -> bool {
        if self.burst.is_none() {
            let way = match (self.parallel, self.serial) {
                (None, _) => Some(true),
                (Some(_), None) => Some(false),
                (Some(p), Some(s)) => (self.since_burst >= Self::RETRY).then_some(p > s),
            };
            if let Some(way) = way {
                self.burst = Some((way, 0));
            }
        }
        match self.burst {
            Some((way, _)) => way,
            None => self.parallel.zip(self.serial).is_none_or(|(p, s)| p <= s),
        }
    }

    /// Record a step that took `seconds`, on the worker threads or not.
    pub(crate) fn record(&mut self, parallel: bool, seconds: f64) {
        let counted = match &mut self.burst {
            Some((way, taken)) if *way == parallel => {
                *taken += 1;
                let first = *taken == 1;
                if *taken >= Self::BURST {
                    self.burst = None;
                    self.since_burst = 0;
                }
                !first
            }
            _ => {
                self.since_burst += 1;
                true
            }
        };
        if !counted {
            return;
        }
        let mean = if parallel {
            &mut self.parallel
        } else {
            &mut self.serial
        };
        *mean = Some(match *mean {
            None => seconds,
            Some(m) => m + Self::WEIGHT * (seconds - m),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps of `a` that take `fast` or `slow` seconds each way; how many ran in parallel.
    fn run(a: &mut Adaptive, steps: u64, parallel_secs: f64, serial_secs: f64) -> u64 {
        let mut parallel = 0;
        for _ in 0..steps {
            let p = a.parallel_next();
            parallel += u64::from(p);
            a.record(p, if p { parallel_secs } else { serial_secs });
        }
        parallel
    }

    #[test]
    fn the_adaptive_schedule_measures_both_then_keeps_the_faster_and_retries_the_other() {
        let mut a = Adaptive::default();
        // A burst of each way first.
        assert_eq!(run(&mut a, Adaptive::BURST, 2.0, 1.0), Adaptive::BURST);
        assert_eq!(run(&mut a, Adaptive::BURST, 2.0, 1.0), 0);
        // Serial is faster: it runs, with a burst of parallel steps every RETRY steps.
        let rounds = 5;
        let parallel = run(
            &mut a,
            rounds * (Adaptive::RETRY + Adaptive::BURST),
            2.0,
            1.0,
        );
        assert_eq!(parallel, rounds * Adaptive::BURST);
        // A cold first step of a burst is not counted: it does not hide that parallel steps
        // became fast once the load went, and after a few bursts they run.
        let mut warm = a.clone();
        run(&mut warm, 8 * (Adaptive::RETRY + Adaptive::BURST), 0.5, 1.0);
        assert_eq!(run(&mut warm, Adaptive::RETRY, 0.5, 1.0), Adaptive::RETRY);
        let mut cold = a;
        for _ in 0..(8 * (Adaptive::RETRY + Adaptive::BURST)) {
            let p = cold.parallel_next();
            let first_of_burst = matches!(cold.burst, Some((_, 0)));
            cold.record(
                p,
                if first_of_burst {
                    50.0
                } else if p {
                    0.5
                } else {
                    1.0
                },
            );
        }
        assert_eq!(run(&mut cold, Adaptive::RETRY, 0.5, 1.0), Adaptive::RETRY);
    }

    /// Under load a step on the workers is mostly fast and now and then very slow: its
    /// mean is what counts, and lucky bursts do not lure the schedule onto the workers.
    #[test]
    fn a_heavy_tail_on_the_workers_keeps_the_steps_on_the_calling_thread() {
        let mut a = Adaptive::default();
        let mut k = 0u64;
        let mut parallel = 0u64;
        let steps = 40 * (Adaptive::RETRY + Adaptive::BURST);
        for _ in 0..steps {
            let p = a.parallel_next();
            parallel += u64::from(p);
            let secs = if p {
                k += 1;
                // One step in ten waits for its core: a mean of 0.67 against 0.4.
                if k.is_multiple_of(10) { 4.0 } else { 0.3 }
            } else {
                0.4
            };
            a.record(p, secs);
        }
        assert!(
            parallel * 100 < steps * 12,
            "{parallel} of {steps} on the workers"
        );
        // A quiet machine: the workers are steadily faster, and nearly every step is theirs.
        let mut q = Adaptive::default();
        let on_workers = run(&mut q, steps, 0.2, 0.33);
        assert!(on_workers * 100 > steps * 90, "{on_workers} of {steps}");
    }

    #[test]
    fn schedules_parse_their_names() {
        for s in Schedule::ALL {
            assert_eq!(Schedule::parse(s.name()), Some(s));
        }
        assert_eq!(Schedule::parse("parallel"), Some(Schedule::Parallel));
        assert_eq!(Schedule::parse("fast"), None);
        assert_eq!(Schedule::default(), Schedule::Adaptive);
    }
}
