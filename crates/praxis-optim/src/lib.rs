//! # praxis-optim
//!
//! Gradient-free optimisers over one [`Objective`] trait, with an ask/tell interface so
//! that one evaluation can be anything from a function call to a physical pitch of a
//! robot: inertia-weight particle swarm ([`Pso`], the pitching paper's System 2, Eqs 6–8),
//! differential evolution as SciPy runs it by default ([`DifferentialEvolution`],
//! best1bin), and an OpenAI-style evolution strategy ([`EvolutionStrategy`]: antithetic
//! sampling, centred-rank fitness shaping, Adam on the search gradient) for 10⁴–10⁵
//! dimensions. [`minimize`] drives any of them against an objective with stop criteria.
//!
//! Everything minimises a cost; maximise a fitness `f` by minimising `−f`.
#![warn(missing_docs)]

pub use self::bounds::Bounds;
pub use self::differential_evolution::{DeConfig, DifferentialEvolution, best1bin_trial};
pub use self::error::OptimError;
pub use self::evolution_strategy::{EsConfig, EvolutionStrategy};
pub use self::minimize::{Generation, StopCriteria, Summary, minimize};
pub use self::objective::Objective;
pub use self::optimizer::Optimizer;
pub use self::pso::{Pso, PsoConfig};

mod bounds;
mod differential_evolution;
mod error;
mod evolution_strategy;
mod minimize;
mod objective;
mod optimizer;
mod pso;
