//! Generalised advantage estimation (Schulman et al. 2016) as a reversed loop over one
//! environment's rollout.

/// How a stored step ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepEnd {
    /// The episode continues.
    Running,
    /// A terminal state of the task: the value after it is 0 (no bootstrap).
    Terminated,
    /// Cut from outside (time limit, end of the rollout): bootstrap from the value of the
    /// final observation, but do not carry later advantages back across it.
    Truncated,
}

/// Advantages of one environment's steps.
///
/// `values[t]` is V(obs_t), `next_values[t]` V of the observation that step `t` returned
/// (its successor's `values[t + 1]`, or the bootstrap value after the last step).
pub fn gae(
    rewards: &[f64],
    values: &[f64],
    next_values: &[f64],
    ends: &[StepEnd],
    gamma: f64,
    lambda: f64,
) -> Vec<f64> {
    let n = rewards.len();
    let mut adv = vec![0.0; n];
    let mut carry = 0.0;
    for t in (0..n).rev() {
        match ends[t] {
            StepEnd::Terminated => {
                carry = rewards[t] - values[t];
                adv[t] = carry;
            }
            StepEnd::Truncated => {
                carry = rewards[t] + gamma * next_values[t] - values[t];
                adv[t] = carry;
            }
            StepEnd::Running => {
                let delta = rewards[t] + gamma * next_values[t] - values[t];
                carry = delta + gamma * lambda * carry;
                adv[t] = carry;
            }
        }
    }
    adv
}
