//! Selecting which actuated joints are free; the others stay locked at the rest pose.

use crate::RobotModel;
use rand::Rng;

use crate::error::LookupError;

/// The enabled subset of a model's actuated joints.
///
/// A *reduced* vector has one value per enabled joint, in joint-vector order; a *full*
/// vector has one per actuated joint. Disabled joints are locked at the rest pose.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofMask {
    enabled: Vec<bool>,
    indices: Vec<usize>,
}

impl DofMask {
    /// All actuated joints enabled.
    pub fn all(model: &RobotModel) -> DofMask {
        DofMask::from_flags(vec![true; model.dof()])
    }

    /// Enable the named joints (URDF names or aliases such as `SHOULDER`); the rest are locked.
    pub fn from_names<S: AsRef<str>>(
        model: &RobotModel,
        names: &[S],
    ) -> Result<DofMask, LookupError> {
        let mut flags = vec![false; model.dof()];
        for n in names {
            flags[model.actuated_index(n.as_ref().trim())?] = true;
        }
        Ok(DofMask::from_flags(flags))
    }

    /// From one flag per actuated joint.
    pub fn from_flags(enabled: Vec<bool>) -> DofMask {
        let indices = enabled
            .iter()
            .enumerate()
            .filter(|(_, e)| **e)
            .map(|(i, _)| i)
            .collect();
        DofMask { enabled, indices }
    }

    /// Number of enabled joints.
    pub fn count(&self) -> usize {
        self.indices.len()
    }

    /// Length of a full joint vector.
    pub fn dof(&self) -> usize {
        self.enabled.len()
    }

    /// Whether joint-vector entry `i` is enabled.
    pub fn is_enabled(&self, i: usize) -> bool {
        self.enabled.get(i).copied().unwrap_or(false)
    }

    /// Joint-vector positions of the enabled joints, ascending.
    pub fn indices(&self) -> &[usize] {
        &self.indices
    }

    /// Write a full joint vector: `reduced` values at the enabled entries, `rest` elsewhere.
    pub fn expand(
        &self,
        reduced: &[f64],
        rest: &[f64],
        full: &mut [f64],
    ) -> Result<(), LookupError> {
        if reduced.len() != self.count() {
            return Err(LookupError::WrongLength {
                expected: self.count(),
                got: reduced.len(),
            });
        }
        if rest.len() != self.dof() || full.len() != self.dof() {
            return Err(LookupError::WrongLength {
                expected: self.dof(),
                got: full.len().min(rest.len()),
            });
        }
        full.copy_from_slice(rest);
        for (&i, &v) in self.indices.iter().zip(reduced) {
            full[i] = v;
        }
        Ok(())
    }

    /// The enabled entries of a full joint vector.
    pub fn reduce(&self, full: &[f64]) -> Vec<f64> {
        self.indices
            .iter()
            .filter_map(|&i| full.get(i).copied())
            .collect()
    }

    /// Draw the enabled entries of `full` uniformly within their limits (continuous joints
    /// in [−π, π]); disabled entries are left as they are.
    pub fn sample<R: Rng + ?Sized>(&self, model: &RobotModel, rng: &mut R, full: &mut [f64]) {
        for &i in &self.indices {
            let (lo, hi) = model.sampling_range(i);
            if let Some(v) = full.get_mut(i) {
                *v = rng.random_range(lo..=hi);
            }
        }
    }
}
