//! What pickling an env writes: the calls that made its state since its last seeded reset.
//!
//! Every praxis env is deterministic given its seed, its config and the calls made on it, so
//! a copy built from the same id and config that replays the calls is exactly where the
//! original is — observations, contacts, solver warm starts, random streams and all.
//! A reset with a seed for every env starts a new log (nothing before it shapes the state);
//! the log keeps at most [`LOG_LIMIT`] numbers, beyond which the env stops logging and
//! pickling it raises until its next seeded reset.

use praxis_env::ResetOptions;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

use crate::env::reset_options;

/// The most action numbers a log keeps (32 MiB of `f64`): a long run without a seeded
/// reset (a whole training run on one vector env) stops logging there rather than grow.
pub(crate) const LOG_LIMIT: usize = 1 << 22;

/// The layout version of [`CallLog::to_py`]'s tuple.
const VERSION: u32 = 1;

/// One reset: how many steps came before it in the log, each env's seed, the options.
#[derive(Debug, Clone)]
struct Reset {
    after_steps: usize,
    seeds: Vec<Option<u64>>,
    options: ResetOptions,
}

/// The reset and step calls since the last fully seeded reset.
#[derive(Debug, Clone)]
pub(crate) struct CallLog {
    /// The most action numbers kept ([`LOG_LIMIT`] unless a test lowers it).
    limit: usize,
    resets: Vec<Reset>,
    /// Every step's actions, concatenated.
    actions: Vec<f64>,
    steps: usize,
    /// More calls were made than the log keeps.
    overflowed: bool,
}

impl Default for CallLog {
    fn default() -> Self {
        CallLog {
            limit: LOG_LIMIT,
            resets: Vec::new(),
            actions: Vec::new(),
            steps: 0,
            overflowed: false,
        }
    }
}

impl CallLog {
    /// Keep at most `limit` action numbers from now on (the tests' way to reach the limit).
    pub(crate) fn set_limit(&mut self, limit: usize) {
        self.limit = limit;
    }

    /// A successful reset: with every seed given it starts a new log.
    pub(crate) fn reset(&mut self, seeds: &[Option<u64>], options: &ResetOptions) {
        if seeds.iter().all(Option::is_some) {
            self.resets.clear();
            self.actions.clear();
            self.steps = 0;
            self.overflowed = false;
        }
        if self.overflowed {
            return;
        }
        self.resets.push(Reset {
            after_steps: self.steps,
            seeds: seeds.to_vec(),
            options: options.clone(),
        });
    }

    /// A successful step with `actions` (all envs' for a vector env).
    pub(crate) fn step(&mut self, actions: &[f64]) {
        if self.overflowed {
            return;
        }
        if self.actions.len() + actions.len() > self.limit {
            self.overflowed = true;
            self.resets = Vec::new();
            self.actions = Vec::new();
            return;
        }
        self.actions.extend_from_slice(actions);
        self.steps += 1;
    }

    /// `(version, resets, actions, steps, closed)`: resets as `(after_steps, seeds,
    /// options)`, the actions as little-endian `f64` bytes. An error naming `what` when
    /// the log overflowed.
    pub(crate) fn to_py<'py>(
        &self,
        py: Python<'py>,
        what: &str,
        closed: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        if self.overflowed {
            return Err(crate::PraxisError::new_err(format!(
                "{what} cannot be pickled or copied: it has run more than {} action values \
                 since its last seeded reset, more than its replay log keeps; reset(seed=…) \
                 it first",
                self.limit
            )));
        }
        let resets = PyList::empty(py);
        for r in &self.resets {
            resets.append((
                r.after_steps,
                r.seeds.clone(),
                options_dict(py, &r.options)?,
            ))?;
        }
        let bytes: Vec<u8> = self.actions.iter().flat_map(|a| a.to_le_bytes()).collect();
        (
            VERSION,
            resets,
            PyBytes::new(py, &bytes),
            self.steps,
            closed,
        )
            .into_pyobject(py)
    }

    /// Replay the state `to_py` wrote: `reset(seeds, options)` and `step(actions)` in their
    /// order (each step gets its share, `actions.len() / steps`). Returns whether the env was
    /// closed.
    pub(crate) fn replay(
        state: &Bound<'_, PyAny>,
        mut reset: impl FnMut(&[Option<u64>], &ResetOptions) -> PyResult<()>,
        mut step: impl FnMut(&[f64]) -> PyResult<()>,
    ) -> PyResult<bool> {
        let bad = |why: &str| crate::value_err(format!("not a pickled praxis env state: {why}"));
        let (version, resets, bytes, steps, closed): (
            u32,
            Vec<Bound<'_, PyTuple>>,
            Vec<u8>,
            usize,
            bool,
        ) = state.extract().map_err(|_| bad("expected a 5-tuple"))?;
        if version != VERSION {
            return Err(bad(&format!(
                "layout {version}, this praxis reads {VERSION}"
            )));
        }
        if bytes.len() % 8 != 0 || (steps == 0 && !bytes.is_empty()) {
            return Err(bad("actions are not whole f64 values for the steps"));
        }
        let actions: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        let per_step = actions.len().checked_div(steps).unwrap_or(0);
        if per_step * steps != actions.len() {
            return Err(bad("actions do not split into the steps"));
        }
        let mut done = 0;
        let mut run_to = |until: usize, step: &mut dyn FnMut(&[f64]) -> PyResult<()>| {
            while done < until.min(steps) {
                step(&actions[done * per_step..(done + 1) * per_step])?;
                done += 1;
            }
            PyResult::Ok(())
        };
        for r in resets {
            let (after, seeds, options): (usize, Vec<Option<u64>>, Bound<'_, PyDict>) = r
                .extract()
                .map_err(|_| bad("a reset is not (steps, seeds, options)"))?;
            run_to(after, &mut step)?;
            reset(&seeds, &reset_options(Some(&options))?)?;
        }
        run_to(steps, &mut step)?;
        Ok(closed)
    }
}

/// `options` as the dict `reset_options` reads back.
fn options_dict<'py>(py: Python<'py>, o: &ResetOptions) -> PyResult<Bound<'py, PyDict>> {
    // Every field by name: a new option fails to compile here until it is pickled too.
    let ResetOptions {
        target,
        initial_joints,
        initial_velocities,
        object,
        object2,
        goal_quaternion,
    } = o;
    let d = PyDict::new(py);
    for (key, value) in [("target", target), ("object", object), ("object2", object2)] {
        if let Some(p) = value {
            d.set_item(key, p.to_vec())?;
        }
    }
    if let Some(q) = goal_quaternion {
        d.set_item("goal_quaternion", q.to_vec())?;
    }
    if let Some(j) = initial_joints {
        d.set_item("initial_joints", j.clone())?;
    }
    if let Some(v) = initial_velocities {
        d.set_item("initial_velocities", v.clone())?;
    }
    Ok(d)
}
