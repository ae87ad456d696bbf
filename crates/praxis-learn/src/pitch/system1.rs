//! System 1: the DBN (or the ANN baseline) mapping a target's square coordinates to the
//! four motor parameters, both scaled to [0, 1].

use std::path::Path;

use praxis_nn::Mlp;

use super::{PitchConfig, PitchError};
use crate::dbn::{Dbn, DbnConfig};

/// One training pair: where a reasonable pitch landed, and the parameters that threw it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Experience {
    /// Landing point (square coordinates).
    pub landed: [f64; 2],
    /// Motor parameters scaled to [0, 1].
    pub params: [f64; 4],
}

/// Which network System 1 is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetworkKind {
    /// RBM-pretrained, then fine-tuned (the paper's System 1).
    Dbn,
    /// Random initialisation, then the same fine-tuning (the paper's baseline).
    Ann,
}

/// System 1: a fast, intuitive map from target to motor parameters.
#[derive(Debug, Clone)]
pub struct System1 {
    dbn: Dbn,
    trained_on: usize,
}

impl System1 {
    fn dbn_config(cfg: &PitchConfig, seed: u64) -> DbnConfig {
        let mut sizes = vec![2];
        sizes.extend(&cfg.hidden);
        sizes.push(4);
        DbnConfig {
            sizes,
            pretrain_epochs: cfg.pretrain_epochs,
            pretrain_learning_rate: cfg.pretrain_learning_rate,
            cd_k: cfg.cd_k,
            finetune_learning_rate: cfg.finetune_learning_rate,
            seed,
        }
    }

    /// An untrained network (random weights: its outputs sit near the middle of every
    /// motor range).
    pub fn untrained(cfg: &PitchConfig, seed: u64) -> System1 {
        System1 {
            dbn: Dbn::ann(Self::dbn_config(cfg, seed)),
            trained_on: 0,
        }
    }

    /// Epochs for a refit on `samples` experiences whose cost stays bounded: about 2.5 M
    /// sample updates, at least 200 epochs and at most `most`.
    pub fn bounded_epochs(samples: usize, most: usize) -> usize {
        (2_500_000 / samples.max(1)).clamp(200, most)
    }

    /// Train from scratch on `data` for `epochs` of back-propagation: a DBN is first
    /// pretrained on the landing points. Returns the network and the RMSE before each epoch.
    pub fn fit(
        cfg: &PitchConfig,
        kind: NetworkKind,
        data: &[Experience],
        epochs: usize,
        seed: u64,
    ) -> (System1, Vec<f64>) {
        let dc = Self::dbn_config(cfg, seed);
        let inputs: Vec<Vec<f64>> = data.iter().map(|e| e.landed.to_vec()).collect();
        let outputs: Vec<Vec<f64>> = data.iter().map(|e| e.params.to_vec()).collect();
        let mut dbn = match kind {
            NetworkKind::Dbn if !data.is_empty() => Dbn::pretrain(dc, &inputs).0,
            _ => Dbn::ann(dc),
        };
        let curve = dbn.fine_tune(&inputs, &outputs, epochs);
        (
            System1 {
                dbn,
                trained_on: data.len(),
            },
            curve,
        )
    }

    /// The motor parameters (scaled to [0, 1]) for a target.
    pub fn predict(&self, target: [f64; 2]) -> [f64; 4] {
        let y = self.dbn.predict(&target);
        std::array::from_fn(|i| y.get(i).copied().unwrap_or(0.5).clamp(0.0, 1.0))
    }

    /// Pitches it was trained on.
    pub fn trained_on(&self) -> usize {
        self.trained_on
    }

    /// The network.
    pub fn net(&self) -> &Mlp {
        &self.dbn.net
    }

    /// Save the network (safetensors weights + config) and the experiment's config into
    /// `dir`.
    pub fn save(&self, cfg: &PitchConfig, dir: &Path) -> Result<(), PitchError> {
        self.dbn.net.save(dir)?;
        praxis_report::write_atomic(&dir.join("pitch_config.txt"), cfg.to_text()?.as_bytes())?;
        Ok(())
    }

    /// Load a model saved by [`System1::save`]: `dir` is the model folder or a run folder
    /// holding `model/`. Returns the network and the config it was trained with.
    pub fn load(dir: &Path) -> Result<(System1, PitchConfig), PitchError> {
        let dir = if dir.join("model").is_dir() {
            dir.join("model")
        } else {
            dir.to_owned()
        };
        let cfg_path = dir.join("pitch_config.txt");
        let text = std::fs::read_to_string(&cfg_path).map_err(|e| PitchError::BadModel {
            path: cfg_path.clone(),
            why: e.to_string(),
        })?;
        let cfg = PitchConfig::parse(&text, &cfg_path.display().to_string())?;
        let net = Mlp::load(&dir)?;
        if net.input_dim() != 2 || net.output_dim() != 4 {
            return Err(PitchError::BadModel {
                path: dir,
                why: format!(
                    "the network maps {} inputs to {} outputs; System 1 maps 2 to 4",
                    net.input_dim(),
                    net.output_dim()
                ),
            });
        }
        let mut dbn = Dbn::ann(Self::dbn_config(&cfg, cfg.seed));
        dbn.net = net;
        Ok((System1 { dbn, trained_on: 0 }, cfg))
    }
}
