//! The goal-conditioned side of an env from Python: where `observation`, `achieved_goal`
//! and `desired_goal` lie in its flat observation, and its reward, termination and
//! truncation for batches of goal pairs (what Hindsight Experience Replay calls).

use numpy::{PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use praxis_env::{Env, EnvError, GoalEnv, Info, goal_rows};
use pyo3::prelude::*;

use crate::{env_err, value_err};

/// `(key, start, end)` of each part of the flat observation; `None` for an env that is not
/// goal-conditioned.
pub(crate) type GoalLayout = Option<Vec<(String, usize, usize)>>;

/// The layout of `env`'s observation.
pub(crate) fn layout(env: &dyn Env) -> GoalLayout {
    let dict = env.goal()?.observation_dict();
    Some(
        dict.entries()
            .iter()
            .filter_map(|(k, _)| dict.range(k).map(|r| (k.clone(), r.start, r.end)))
            .collect(),
    )
}

/// What to compute for each goal pair.
#[derive(Clone, Copy)]
pub(crate) enum GoalQuery {
    Reward,
    Terminated,
    Truncated,
}

/// `query` for each row of `achieved` and `desired` (k × goal length, `float64`).
pub(crate) fn compute<'py>(
    py: Python<'py>,
    env: &dyn Env,
    achieved: &PyReadonlyArray2<'py, f64>,
    desired: &PyReadonlyArray2<'py, f64>,
    query: GoalQuery,
) -> PyResult<Bound<'py, PyAny>> {
    let goal: &dyn GoalEnv = env.goal().ok_or_else(|| {
        env_err(EnvError::NotGoalConditioned {
            env: env.id().to_owned(),
        })
    })?;
    let rows = achieved.shape()[0];
    if desired.shape()[0] != rows {
        return Err(value_err(format!(
            "achieved_goal has {rows} rows, desired_goal {}",
            desired.shape()[0]
        )));
    }
    let a = achieved.as_slice().map_err(|e| value_err(e.to_string()))?;
    let d = desired.as_slice().map_err(|e| value_err(e.to_string()))?;
    let g = goal_rows(goal.observation_dict(), a, d, rows).map_err(env_err)?;
    let info = Info::new();
    let pair = |i: usize| (&a[i * g..(i + 1) * g], &d[i * g..(i + 1) * g]);
    Ok(match query {
        GoalQuery::Reward => {
            let mut out = vec![0.0; rows];
            goal.compute_rewards(a, d, &mut out).map_err(env_err)?;
            PyArray1::from_vec(py, out).into_any()
        }
        GoalQuery::Terminated => {
            let out: Vec<bool> = (0..rows)
                .map(|i| {
                    let (x, y) = pair(i);
                    goal.compute_terminated(x, y, &info)
                })
                .collect();
            PyArray1::from_vec(py, out).into_any()
        }
        GoalQuery::Truncated => {
            let out: Vec<bool> = (0..rows)
                .map(|i| {
                    let (x, y) = pair(i);
                    goal.compute_truncated(x, y, &info)
                })
                .collect();
            PyArray1::from_vec(py, out).into_any()
        }
    })
}
