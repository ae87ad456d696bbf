//! The dataset as the training loop reads it: a seeded train/test split with the inputs
//! and labels encoded once.

use praxis_data::Dataset;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::ik::IkController;

/// The test loss and error are measured on at most this many test samples.
const TEST_SAMPLES: usize = 10_000;
/// The per-epoch position error is measured on at most this many of them.
const ERROR_PROBE: usize = 1000;

/// A split's network inputs (3 per sample), joint labels (n per sample) and positions.
pub(super) struct Encoded {
    pub(super) x: Vec<f32>,
    pub(super) y: Vec<f32>,
    pub(super) targets: Vec<[f64; 3]>,
}

/// The train and test splits of a dataset.
pub(super) struct Split {
    pub(super) train: Encoded,
    pub(super) test: Encoded,
    /// Samples held out (the test split before it is cut to [`TEST_SAMPLES`]).
    pub(super) test_len: usize,
}

impl Split {
    /// Shuffle the samples with `rng` and hold out `test_fraction` of them (at least one
    /// on each side), encoded for `controller`.
    pub(super) fn new(
        controller: &IkController,
        data: &Dataset,
        test_fraction: f64,
        rng: &mut ChaCha8Rng,
    ) -> Split {
        let mut order: Vec<usize> = (0..data.len()).collect();
        order.shuffle(rng);
        let test_len =
            ((data.len() as f64 * test_fraction).round() as usize).clamp(1, data.len() - 1);
        let (test_idx, train_idx) = order.split_at(test_len);
        let n = controller.mask().count();
        let encode = |idx: &[usize]| {
            let mut e = Encoded {
                x: Vec::with_capacity(3 * idx.len()),
                y: Vec::with_capacity(n * idx.len()),
                targets: Vec::with_capacity(idx.len()),
            };
            for &i in idx {
                controller.encode(&data.cartesian[i], &mut e.x);
                controller.label(data.joint_row(i), &mut e.y);
                e.targets.push(data.cartesian[i]);
            }
            e
        };
        Split {
            train: encode(train_idx),
            test: encode(&test_idx[..test_idx.len().min(TEST_SAMPLES)]),
            test_len,
        }
    }

    /// The test positions the per-epoch position error is measured on.
    pub(super) fn error_probe(&self) -> &[[f64; 3]] {
        &self.test.targets[..self.test.targets.len().min(ERROR_PROBE)]
    }
}

/// The box the controller normalises its inputs over: the dataset's positions' bounding box
/// padded by 5 % (at least 0.5 mm) on each side.
pub(super) fn input_box(data: &Dataset) -> ([f64; 3], [f64; 3]) {
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for c in &data.cartesian {
        for k in 0..3 {
            low[k] = low[k].min(c[k]);
            high[k] = high[k].max(c[k]);
        }
    }
    for k in 0..3 {
        let pad = 0.05 * (high[k] - low[k]).max(0.01);
        low[k] -= pad;
        high[k] += pad;
    }
    (low, high)
}
