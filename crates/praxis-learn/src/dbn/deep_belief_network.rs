use praxis_nn::{Activation, Mlp, Workspace};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::Rbm;

/// Hyperparameters of the DBN (defaults: the paper's).
#[derive(Debug, Clone, PartialEq)]
pub struct DbnConfig {
    /// Layer sizes: inputs, hidden layers, outputs (paper: 2, 3, 3, 3, 4).
    pub sizes: Vec<usize>,
    /// Pretraining epochs per RBM (paper: 100).
    pub pretrain_epochs: usize,
    /// Pretraining learning rate (paper: 0.5).
    pub pretrain_learning_rate: f64,
    /// Gibbs steps of contrastive divergence (paper: k = 1).
    pub cd_k: usize,
    /// Fine-tuning (back-propagation) learning rate (paper: 0.5).
    pub finetune_learning_rate: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for DbnConfig {
    fn default() -> Self {
        DbnConfig {
            sizes: vec![2, 3, 3, 3, 4],
            pretrain_epochs: 100,
            pretrain_learning_rate: 0.5,
            cd_k: 1,
            finetune_learning_rate: 0.5,
            seed: 0,
        }
    }
}

/// A DBN: stacked RBMs whose weights initialise a sigmoid MLP that is then fine-tuned by
/// back-propagation on (input, output) pairs scaled to [0, 1]; or, as the ANN baseline, the
/// same MLP from random weights.
#[derive(Debug, Clone)]
pub struct Dbn {
    /// The network (sigmoid everywhere, outputs in (0, 1)).
    pub net: Mlp,
    config: DbnConfig,
}

impl Dbn {
    /// The ANN baseline: same topology, random (Glorot) initialisation, no pretraining.
    pub fn ann(config: DbnConfig) -> Dbn {
        let net = Mlp::new(
            &config.sizes,
            Activation::Sigmoid,
            Activation::Sigmoid,
            config.seed,
        );
        Dbn { net, config }
    }

    /// Greedy layer-wise pretraining on the inputs: RBM 1 on the data, RBM 2 on RBM 1's
    /// hidden probabilities, …; their weights and hidden biases initialise the hidden
    /// layers (the output layer stays random). Returns the network and each RBM's final
    /// reconstruction error.
    pub fn pretrain(config: DbnConfig, inputs: &[Vec<f64>]) -> (Dbn, Vec<f64>) {
        let mut dbn = Dbn::ann(config);
        let mut rng = ChaCha8Rng::seed_from_u64(dbn.config.seed ^ 0x0DB0);
        let mut data: Vec<Vec<f64>> = inputs.to_vec();
        let mut errors = Vec::new();
        let sizes = dbn.config.sizes.clone();
        let mut offset = 0;
        let mut params = dbn.net.params().to_vec();
        for l in 0..sizes.len().saturating_sub(2) {
            let (n, m) = (sizes[l], sizes[l + 1]);
            let mut rbm = Rbm::new(n, m, &mut rng);
            let mut err = f64::NAN;
            for _ in 0..dbn.config.pretrain_epochs {
                err = rbm.contrastive_divergence(
                    &data,
                    dbn.config.pretrain_learning_rate,
                    dbn.config.cd_k,
                    &mut rng,
                );
            }
            errors.push(err);
            for (k, w) in rbm.w.iter().enumerate() {
                params[offset + k] = *w as f32;
            }
            for (k, b) in rbm.b.iter().enumerate() {
                params[offset + n * m + k] = *b as f32;
            }
            offset += n * m + m;
            data = data.iter().map(|v| rbm.hidden_probs(v)).collect();
        }
        let _ = dbn.net.set_params(&params);
        (dbn, errors)
    }

    /// Fine-tune by back-propagation on the squared error, updating after every sample
    /// (online, as a BPN trains), for `epochs` passes over the data; returns the RMSE over
    /// the data before each pass.
    pub fn fine_tune(
        &mut self,
        inputs: &[Vec<f64>],
        outputs: &[Vec<f64>],
        epochs: usize,
    ) -> Vec<f64> {
        let xs: Vec<Vec<f32>> = inputs
            .iter()
            .map(|v| v.iter().map(|&x| x as f32).collect())
            .collect();
        let ts: Vec<Vec<f32>> = outputs
            .iter()
            .map(|v| v.iter().map(|&x| x as f32).collect())
            .collect();
        let mut ws = Workspace::default();
        let mut grads = vec![0.0; self.net.num_params()];
        let lr = self.config.finetune_learning_rate as f32;
        let mut curve = Vec::with_capacity(epochs);
        for _ in 0..epochs {
            let mut sq = 0.0f64;
            let mut count = 0usize;
            for (x, t) in xs.iter().zip(&ts) {
                let y = self.net.forward(x, 1, &mut ws).to_vec();
                sq += y
                    .iter()
                    .zip(t)
                    .map(|(a, b)| ((a - b) * (a - b)) as f64)
                    .sum::<f64>();
                count += y.len();
                let g: Vec<f32> = y.iter().zip(t).map(|(a, b)| a - b).collect();
                self.net.backward(&mut ws, &g, &mut grads);
                for (p, g) in self.net.params_mut().iter_mut().zip(&grads) {
                    *p -= lr * g;
                }
            }
            curve.push((sq / count.max(1) as f64).sqrt());
        }
        curve
    }

    /// Prediction: a forward pass.
    pub fn predict(&self, input: &[f64]) -> Vec<f64> {
        let x: Vec<f32> = input.iter().map(|&v| v as f32).collect();
        self.net
            .forward(&x, 1, &mut Workspace::default())
            .iter()
            .map(|&v| v as f64)
            .collect()
    }
}
