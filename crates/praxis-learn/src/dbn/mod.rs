//! System 1 of the pitching paper (seed 000, §III.A and §III.D): a Deep Belief Network —
//! restricted Boltzmann machines trained greedily by contrastive divergence, stacked, and
//! fine-tuned by back-propagation — and the ANN baseline of the same topology.
//!
//! Continuous inputs in [0, 1] are fed to the visible units as probabilities (the usual
//! practice for RBMs on real-valued data in [0, 1]): reconstructions use the visible
//! probabilities of Eq 4, never binary samples; hidden states are sampled (Eq 3) in the
//! positive phase.

pub use self::deep_belief_network::{Dbn, DbnConfig};
pub use self::rbm::Rbm;

mod deep_belief_network;
mod rbm;
