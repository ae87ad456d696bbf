//! # praxis-nn
//!
//! The one neural-network core of praxis, shared by every learner: multilayer perceptrons
//! of dense layers ([`Mlp`]) with [`Activation`]s, batched forward and backward passes on
//! a GEMM kernel (matrixmultiply), parameters as one flat `f32` vector (what gradient-free
//! optimisers search), [`Adam`], and safetensors weights with a JSON config
//! ([`Mlp::save`], [`Mlp::load`]).
//!
//! ```
//! use praxis_nn::{Activation, Mlp, Workspace};
//! let net = Mlp::new(&[3, 256, 128, 2], Activation::Sigmoid, Activation::Identity, 0);
//! assert_eq!(net.num_params(), 34_178);
//! let mut ws = Workspace::default();
//! let y = net.forward(&[0.1, 0.2, 0.3], 1, &mut ws);
//! assert_eq!(y.len(), 2);
//! ```
#![warn(missing_docs)]

pub use self::activation::Activation;
pub use self::adam::Adam;
pub use self::error::NnError;
pub use self::gemm::{gemm, scale, sum_squares};
pub use self::loss::quantile_huber;
pub use self::mlp::{Mlp, Workspace};
pub use self::schedule::{LrSchedule, cosine_decay};
pub use self::sharded::ShardedWorkspace;

mod activation;
mod adam;
mod error;
mod gemm;
mod loss;
mod mlp;
mod scalar;
mod schedule;
mod sharded;
mod wide;
