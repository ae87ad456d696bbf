//! The cognition learning loop (seed 000, Fig 1 and Fig 2).

use super::{CognitionTask, Episode, System2Config, Who, system2_episode};

/// What a cognition learning run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Learned {
    /// Every System 2 episode, with the index of the training target it was for.
    pub episodes: Vec<(usize, Episode)>,
    /// Rounds run.
    pub rounds: usize,
    /// Whether System 1 alone met every training target.
    pub completed: bool,
}

/// Cognition learning on `targets`: each round visits every unfinished target; System 1
/// proposes and the robot executes; an accepted attempt joins the data and finishes the
/// target; otherwise System 2 (the PSO, or the task's own: [`CognitionTask::own_system2`])
/// runs from System 1's proposal (episode `k` seeded
/// `seed ^ (0x5EED_0000 + k)`), its accepted correction joins the data, and System 1 is
/// retrained. Rounds repeat until every target is finished or `max_rounds`. `progress`
/// is told the task's attempt count after each target's turn.
pub fn learn<T: CognitionTask + ?Sized>(
    task: &mut T,
    targets: &[T::Target],
    system2: &System2Config,
    max_rounds: usize,
    seed: u64,
    progress: &mut dyn FnMut(u64),
) -> Result<Learned, T::Error> {
    let mut episodes = Vec::new();
    let mut done = vec![false; targets.len()];
    let mut failures = vec![0u32; targets.len()];
    let mut rounds = 0;
    let mut retrains = 0u64;
    while rounds < max_rounds && done.iter().any(|d| !d) {
        rounds += 1;
        for (i, &target) in targets.iter().enumerate() {
            if done[i] {
                continue;
            }
            let x = task.propose(target);
            let (a, outcome) = task.attempt(target, &x, Who::System1)?;
            progress(task.attempts());
            if a.accepted {
                task.remember(&x, &outcome);
                done[i] = true;
                continue;
            }
            let spread = task.spread(i, target, &outcome, failures[i]);
            let episode_seed = seed ^ (0x5EED_0000 + episodes.len() as u64);
            let ep = match task.own_system2(target, &x, episode_seed) {
                Some(ep) => ep?,
                None => system2_episode(task, system2, target, &x, &spread, episode_seed)?,
            };
            if ep.solution.is_none() {
                failures[i] += 1;
            }
            episodes.push((i, ep));
            retrains += 1;
            task.retrain(retrains)?;
            progress(task.attempts());
        }
    }
    Ok(Learned {
        episodes,
        rounds,
        completed: done.iter().all(|d| *d),
    })
}
