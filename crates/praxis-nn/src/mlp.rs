use std::collections::HashMap;
use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution;
use safetensors::tensor::{Dtype, SafeTensors, TensorView};

use crate::{Activation, NnError, gemm};

/// A multilayer perceptron: dense layers `sizes[0] → sizes[1] → … → sizes[L]`, the hidden
/// activation after every layer but the last, the output activation after the last.
///
/// The parameters are one flat vector: for each layer its weights (`in × out`, row-major)
/// then its biases (`out`). Batches are row-major `batch × features`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mlp {
    sizes: Vec<usize>,
    hidden: Activation,
    output: Activation,
    params: Vec<f32>,
}

/// Buffers of one forward/backward pass, reused across calls (no allocation once warm).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    acts: Vec<Vec<f32>>,
    delta: Vec<f32>,
    delta_prev: Vec<f32>,
    batch: usize,
}

fn layer_params(i: usize, o: usize) -> usize {
    i * o + o
}

impl Mlp {
    /// A network with Glorot-uniform weights and zero biases, seeded.
    ///
    /// # Panics
    /// With fewer than two sizes or a zero size (a programming error).
    pub fn new(sizes: &[usize], hidden: Activation, output: Activation, seed: u64) -> Mlp {
        assert!(
            sizes.len() >= 2 && sizes.iter().all(|&s| s > 0),
            "an MLP needs ≥ 2 non-zero sizes"
        );
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut params =
            Vec::with_capacity(sizes.windows(2).map(|w| layer_params(w[0], w[1])).sum());
        for w in sizes.windows(2) {
            let a = (6.0 / (w[0] + w[1]) as f32).sqrt();
            params.extend((0..w[0] * w[1]).map(|_| rng.random_range(-a..a)));
            params.extend(std::iter::repeat_n(0.0, w[1]));
        }
        Mlp {
            sizes: sizes.to_vec(),
            hidden,
            output,
            params,
        }
    }

    /// Re-initialise every layer orthogonally (Saxe et al. 2014, as Stable-Baselines3 and
    /// CleanRL initialise PPO's networks): each weight matrix is a random semi-orthogonal
    /// matrix (Gram–Schmidt on Gaussian vectors) times its layer's gain, biases zero. `gains`
    /// has one entry per layer (e.g. √2 for tanh hidden layers, 0.01 for a policy head).
    ///
    /// # Panics
    /// When `gains` does not have one entry per layer (a programming error).
    pub fn init_orthogonal(&mut self, gains: &[f32], seed: u64) {
        assert_eq!(gains.len(), self.sizes.len() - 1, "one gain per layer");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut offset = 0;
        for (w, &gain) in self.sizes.windows(2).zip(gains) {
            let (inputs, outputs) = (w[0], w[1]);
            let (long, short) = (inputs.max(outputs), inputs.min(outputs));
            // `short` orthonormal vectors of length `long` (modified Gram–Schmidt in f64;
            // a vector that comes out degenerate is redrawn).
            let mut basis: Vec<Vec<f64>> = Vec::with_capacity(short);
            while basis.len() < short {
                let mut v: Vec<f64> = (0..long)
                    .map(|_| rand_distr::StandardNormal.sample(&mut rng))
                    .collect();
                for b in &basis {
                    let d: f64 = v.iter().zip(b).map(|(x, y)| x * y).sum();
                    v.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
                }
                let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm > 1e-6 {
                    v.iter_mut().for_each(|x| *x /= norm);
                    basis.push(v);
                }
            }
            // Weights are stored input-major: W[i·outputs + j].
            let weights = &mut self.params[offset..offset + inputs * outputs];
            for (i, row) in weights.chunks_exact_mut(outputs).enumerate() {
                for (j, w) in row.iter_mut().enumerate() {
                    let x = if inputs >= outputs {
                        basis[j][i]
                    } else {
                        basis[i][j]
                    };
                    *w = gain * x as f32;
                }
            }
            let bias = offset + inputs * outputs;
            self.params[bias..bias + outputs].fill(0.0);
            offset += layer_params(inputs, outputs);
        }
    }

    /// Re-initialise every layer as PyTorch's `nn.Linear` does (what Stable-Baselines3's
    /// off-policy networks start from): weights and biases uniform in ±1/√fan_in (Kaiming
    /// uniform with a = √5), seeded.
    pub fn init_fan_in_uniform(&mut self, seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut offset = 0;
        for w in self.sizes.windows(2) {
            let n = layer_params(w[0], w[1]);
            let bound = 1.0 / (w[0] as f32).sqrt();
            self.params[offset..offset + n]
                .iter_mut()
                .for_each(|p| *p = rng.random_range(-bound..bound));
            offset += n;
        }
    }

    /// Layer sizes, input first.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// Input width.
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }

    /// Output width.
    pub fn output_dim(&self) -> usize {
        self.sizes[self.sizes.len() - 1]
    }

    /// The hidden and output activations.
    pub fn activations(&self) -> (Activation, Activation) {
        (self.hidden, self.output)
    }

    /// Number of parameters (weights and biases).
    pub fn num_params(&self) -> usize {
        self.params.len()
    }

    /// The flat parameters.
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The flat parameters, mutably.
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// Replace the flat parameters.
    pub fn set_params(&mut self, p: &[f32]) -> Result<(), NnError> {
        if p.len() != self.params.len() {
            return Err(NnError::WrongParamCount {
                expected: self.params.len(),
                got: p.len(),
            });
        }
        self.params.copy_from_slice(p);
        Ok(())
    }

    /// Forward pass of a batch (`x`: `batch × input_dim`); returns `batch × output_dim`.
    ///
    /// # Panics
    /// When `x.len() != batch · input_dim`.
    pub fn forward<'w>(&self, x: &[f32], batch: usize, ws: &'w mut Workspace) -> &'w [f32] {
        self.forward_with(&self.params, x, batch, ws)
    }

    /// Forward pass with another parameter vector of the same shape (gradient-free
    /// optimisers evaluate candidates this way without building networks).
    ///
    /// # Panics
    /// When `params` or `x` have the wrong length.
    pub fn forward_with<'w>(
        &self,
        params: &[f32],
        x: &[f32],
        batch: usize,
        ws: &'w mut Workspace,
    ) -> &'w [f32] {
        assert_eq!(params.len(), self.params.len(), "parameter vector length");
        assert_eq!(x.len(), batch * self.input_dim(), "input batch length");
        let layers = self.sizes.len() - 1;
        ws.acts.resize(layers + 1, Vec::new());
        ws.batch = batch;
        ws.acts[0].clear();
        ws.acts[0].extend_from_slice(x);
        let mut off = 0;
        for l in 0..layers {
            let (i, o) = (self.sizes[l], self.sizes[l + 1]);
            let w = &params[off..off + i * o];
            let b = &params[off + i * o..off + i * o + o];
            off += layer_params(i, o);
            let (prev, next) = ws.acts.split_at_mut(l + 1);
            let out = &mut next[0];
            out.clear();
            for _ in 0..batch {
                out.extend_from_slice(b);
            }
            gemm(batch, i, o, &prev[l], false, w, false, 1.0, out);
            let act = if l + 1 == layers {
                self.output
            } else {
                self.hidden
            };
            act.apply(out);
        }
        &ws.acts[layers]
    }

    /// Backward pass after [`Mlp::forward`] on the same workspace: given `dL/dy`
    /// (`batch × output_dim`), writes `dL/dparams` into `grads` (overwritten).
    ///
    /// # Panics
    /// When the lengths do not match the last forward pass.
    pub fn backward(&self, ws: &mut Workspace, grad_out: &[f32], grads: &mut [f32]) {
        self.backprop(ws, grad_out, Some(grads), None);
    }

    /// Backward pass after [`Mlp::forward`] that also (or only) gives `dL/dx`, the
    /// gradient with respect to the input batch (`batch × input_dim`, overwritten): what an
    /// actor needs of a critic's `∂Q/∂a`. With `grads` `None` the weight gradients are not
    /// computed at all.
    ///
    /// # Panics
    /// When the lengths do not match the last forward pass.
    pub fn backward_input(
        &self,
        ws: &mut Workspace,
        grad_out: &[f32],
        grads: Option<&mut [f32]>,
        grad_in: &mut [f32],
    ) {
        self.backprop(ws, grad_out, grads, Some(grad_in));
    }

    fn backprop(
        &self,
        ws: &mut Workspace,
        grad_out: &[f32],
        mut grads: Option<&mut [f32]>,
        grad_in: Option<&mut [f32]>,
    ) {
        let layers = self.sizes.len() - 1;
        let batch = ws.batch;
        if let Some(g) = &grads {
            assert_eq!(g.len(), self.params.len(), "gradient vector length");
        }
        if let Some(g) = &grad_in {
            assert_eq!(g.len(), batch * self.input_dim(), "input gradient length");
        }
        assert_eq!(
            grad_out.len(),
            batch * self.output_dim(),
            "output gradient length"
        );
        assert_eq!(
            ws.acts.len(),
            layers + 1,
            "backward needs a forward pass first"
        );
        ws.delta.clear();
        ws.delta.extend_from_slice(grad_out);
        self.output.backprop(&ws.acts[layers], &mut ws.delta);
        let mut off = self.params.len();
        let want_input = grad_in.is_some();
        for l in (0..layers).rev() {
            let (i, o) = (self.sizes[l], self.sizes[l + 1]);
            off -= layer_params(i, o);
            if let Some(grads) = grads.as_deref_mut() {
                let (gw, rest) = grads[off..off + i * o + o].split_at_mut(i * o);
                // dW = Xᵀ δ
                gemm(i, batch, o, &ws.acts[l], true, &ws.delta, false, 0.0, gw);
                // db = Σ_batch δ
                rest.iter_mut().for_each(|g| *g = 0.0);
                for row in ws.delta.chunks_exact(o) {
                    for (g, d) in rest.iter_mut().zip(row) {
                        *g += d;
                    }
                }
            }
            if l > 0 || want_input {
                // δ_prev = δ Wᵀ (⊙ act'(a_l) below the first layer)
                let w = &self.params[off..off + i * o];
                ws.delta_prev.clear();
                ws.delta_prev.resize(batch * i, 0.0);
                gemm(
                    batch,
                    o,
                    i,
                    &ws.delta,
                    false,
                    w,
                    true,
                    0.0,
                    &mut ws.delta_prev,
                );
                if l > 0 {
                    self.hidden.backprop(&ws.acts[l], &mut ws.delta_prev);
                }
                std::mem::swap(&mut ws.delta, &mut ws.delta_prev);
            }
        }
        if let Some(g) = grad_in {
            g.copy_from_slice(&ws.delta);
        }
    }

    /// Data-parallel loss and gradient of a batch: the rows are split into shards of
    /// `shard_rows`, each shard runs forward, `loss(first_row, outputs, grad_out)` (which
    /// returns the shard's summed loss and writes ∂loss/∂output into `grad_out`) and
    /// backward on the rayon pool; shard gradients are summed in shard order into `grads`
    /// (so the result does not depend on the thread count). Returns the summed loss.
    pub fn loss_and_gradient<F>(
        &self,
        x: &[f32],
        batch: usize,
        shard_rows: usize,
        grads: &mut [f32],
        loss: F,
    ) -> f64
    where
        F: Fn(usize, &[f32], &mut [f32]) -> f64 + Sync,
    {
        use rayon::prelude::*;
        let shard_rows = shard_rows.max(1);
        let (inp, out) = (self.input_dim(), self.output_dim());
        let shards: Vec<(f64, Vec<f32>)> = (0..batch.div_ceil(shard_rows))
            .into_par_iter()
            .map(|s| {
                let first = s * shard_rows;
                let rows = shard_rows.min(batch - first);
                let mut ws = Workspace::default();
                let y = self
                    .forward(&x[first * inp..(first + rows) * inp], rows, &mut ws)
                    .to_vec();
                let mut grad_out = vec![0.0f32; rows * out];
                let l = loss(first, &y, &mut grad_out);
                let mut g = vec![0.0f32; self.params.len()];
                self.backward(&mut ws, &grad_out, &mut g);
                (l, g)
            })
            .collect();
        grads.iter_mut().for_each(|g| *g = 0.0);
        let mut total = 0.0;
        for (l, g) in &shards {
            total += l;
            for (a, b) in grads.iter_mut().zip(g) {
                *a += b;
            }
        }
        total
    }

    /// Save as `DIR/weights.safetensors` (tensors `layers.N.weight` `[in, out]` and
    /// `layers.N.bias` `[out]`, the config in the header metadata) and a human-readable
    /// `DIR/config.json`; both written atomically.
    pub fn save(&self, dir: &Path) -> Result<(), NnError> {
        let io = |path: &Path| {
            let path = path.to_owned();
            move |source| NnError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let layers = self.sizes.len() - 1;
        let mut bytes: Vec<(String, Vec<usize>, Vec<u8>)> = Vec::new();
        let mut off = 0;
        for l in 0..layers {
            let (i, o) = (self.sizes[l], self.sizes[l + 1]);
            let w: Vec<u8> = self.params[off..off + i * o]
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .collect();
            let b: Vec<u8> = self.params[off + i * o..off + i * o + o]
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .collect();
            bytes.push((format!("layers.{l}.weight"), vec![i, o], w));
            bytes.push((format!("layers.{l}.bias"), vec![o], b));
            off += layer_params(i, o);
        }
        let path = dir.join("weights.safetensors");
        let views = bytes
            .iter()
            .map(|(n, s, d)| TensorView::new(Dtype::F32, s.clone(), d).map(|v| (n.clone(), v)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| NnError::BadWeights {
                path: path.clone(),
                why: e.to_string(),
            })?;
        let mut meta = HashMap::new();
        meta.insert(
            "sizes".to_owned(),
            self.sizes
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(","),
        );
        meta.insert("hidden".to_owned(), self.hidden.as_str().to_owned());
        meta.insert("output".to_owned(), self.output.as_str().to_owned());
        meta.insert("format".to_owned(), "praxis-mlp-v1".to_owned());
        let data = safetensors::serialize(views, Some(meta)).map_err(|e| NnError::BadWeights {
            path: path.clone(),
            why: e.to_string(),
        })?;
        write_atomic(&path, &canonical_header(data))?;
        let config = format!(
            "{{\n  \"format\": \"praxis-mlp-v1\",\n  \"sizes\": [{}],\n  \"hidden_activation\": \"{}\",\n  \"output_activation\": \"{}\",\n  \"num_params\": {}\n}}\n",
            self.sizes
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            self.hidden.as_str(),
            self.output.as_str(),
            self.num_params()
        );
        write_atomic(&dir.join("config.json"), config.as_bytes())
    }

    /// Load a network saved by [`Mlp::save`] (the config is read from the safetensors header).
    pub fn load(dir: &Path) -> Result<Mlp, NnError> {
        let path = dir.join("weights.safetensors");
        let data = std::fs::read(&path).map_err(|source| NnError::Io {
            path: path.clone(),
            source,
        })?;
        let bad = |why: String| NnError::BadWeights {
            path: path.clone(),
            why,
        };
        let (_, meta) = SafeTensors::read_metadata(&data).map_err(|e| bad(e.to_string()))?;
        let info = meta.metadata().clone().unwrap_or_default();
        let get = |k: &str| {
            info.get(k)
                .cloned()
                .ok_or_else(|| bad(format!("header metadata lacks '{k}'")))
        };
        let sizes: Vec<usize> = get("sizes")?
            .split(',')
            .map(|s| s.trim().parse::<usize>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad("header 'sizes' is not a list of integers".into()))?;
        if sizes.len() < 2 || sizes.contains(&0) {
            return Err(bad(format!("header 'sizes' {sizes:?} is not a network")));
        }
        let act = |k: &str| -> Result<Activation, NnError> {
            let v = get(k)?;
            Activation::parse(&v).ok_or_else(|| bad(format!("unknown activation '{v}'")))
        };
        let (hidden, output) = (act("hidden")?, act("output")?);
        let tensors = SafeTensors::deserialize(&data).map_err(|e| bad(e.to_string()))?;
        let mut params = Vec::new();
        for l in 0..sizes.len() - 1 {
            let (i, o) = (sizes[l], sizes[l + 1]);
            for (name, shape) in [
                (format!("layers.{l}.weight"), vec![i, o]),
                (format!("layers.{l}.bias"), vec![o]),
            ] {
                let t = tensors
                    .tensor(&name)
                    .map_err(|e| bad(format!("{name}: {e}")))?;
                if t.dtype() != Dtype::F32 || t.shape() != shape.as_slice() {
                    return Err(bad(format!(
                        "{name}: expected F32 {shape:?}, found {:?} {:?}",
                        t.dtype(),
                        t.shape()
                    )));
                }
                params.extend(
                    t.data()
                        .chunks_exact(4)
                        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                );
            }
        }
        if let Some(v) = params.iter().find(|v| !v.is_finite()) {
            return Err(bad(format!("non-finite parameter {v}")));
        }
        Ok(Mlp {
            sizes,
            hidden,
            output,
            params,
        })
    }
}

fn write_atomic(path: &Path, data: &[u8]) -> Result<(), NnError> {
    let tmp = path.with_extension("tmp");
    let io = |source| NnError::Io {
        path: path.to_owned(),
        source,
    };
    std::fs::write(&tmp, data).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// The safetensors bytes with the header's `__metadata__` keys in sorted order: the crate
/// writes them in a `HashMap`'s random order, so identical networks would give different
/// files. The header keeps its length (the same JSON, reordered), so the offsets hold.
fn canonical_header(mut data: Vec<u8>) -> Vec<u8> {
    let Some(n) = data
        .get(..8)
        .and_then(|b| b.try_into().ok())
        .map(|b: [u8; 8]| u64::from_le_bytes(b) as usize)
    else {
        return data;
    };
    let Some(Ok(text)) = data.get(8..8 + n).map(std::str::from_utf8) else {
        return data;
    };
    let Ok(mut header) = serde_json::from_str::<serde_json::Value>(text.trim_end()) else {
        return data;
    };
    if let Some(serde_json::Value::Object(meta)) = header.get_mut("__metadata__") {
        let mut entries: Vec<(String, serde_json::Value)> =
            std::mem::take(meta).into_iter().collect();
        entries.sort_by(|a, b| a.0.cmp(&b.0));
        meta.extend(entries);
    }
    let Ok(sorted) = serde_json::to_string(&header) else {
        return data;
    };
    if sorted.len() <= n {
        let mut bytes = sorted.into_bytes();
        bytes.resize(n, b' ');
        data[8..8 + n].copy_from_slice(&bytes);
    }
    data
}
