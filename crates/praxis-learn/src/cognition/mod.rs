//! Cognition learning (seed 000, Fig 1–2) over any task: System 1, a fast learned network,
//! proposes a command for a target; the simulated robot executes it; a miss hands the
//! target to System 2, the inertia-weight PSO started around System 1's proposal, whose
//! accepted correction joins System 1's training data; System 1 is retrained, and rounds
//! repeat until System 1 alone meets every training target.
//!
//! The loop ([`learn`]) and System 2 ([`system2_episode`]) know a task only through
//! [`Attempts`] (execute and score a command, remember an accepted one) and
//! [`CognitionTask`] (System 1's proposal, the swarm's starting spread, retraining). The
//! pitching game (`pitch::train`) and reaching with the Panda (`ik::cognition`) are two
//! such tasks.

mod attempts;
mod learn;
mod system2_episode;

pub use self::attempts::{Attempt, Attempts, CognitionTask, Who};
pub use self::learn::{Learned, learn};
pub use self::system2_episode::{Episode, System2Config, system2_episode};
