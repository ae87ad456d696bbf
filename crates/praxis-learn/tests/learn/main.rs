//! The integration tests of praxis-learn, one binary: black-box IK, the DBN, the pitching
//! game.

mod blackbox;
mod config;
mod dbn;
mod ik;
mod pitch;
mod ppo;
