//! Data-parallel passes of one [`Mlp`] over a batch: the rows are cut into shards of a
//! fixed size, each shard runs on the rayon pool with its own [`Workspace`], the outputs
//! are laid end to end and the weight gradients summed in shard order — so the numbers
//! depend on the shard size, never on the thread count. What an off-policy learner's
//! minibatch of a few hundred rows through small networks needs to use every core.

use rayon::prelude::*;

use crate::{Mlp, Workspace};

/// The workspaces of a sharded pass (reused across calls: no allocation once warm).
#[derive(Debug, Clone, Default)]
pub struct ShardedWorkspace {
    shards: Vec<Workspace>,
    outputs: Vec<f32>,
    grads: Vec<Vec<f32>>,
    rows: usize,
    shard_rows: usize,
}

impl ShardedWorkspace {
    /// Rows per shard of the last forward pass.
    pub fn shard_rows(&self) -> usize {
        self.shard_rows
    }
}

impl Mlp {
    /// Forward pass of `rows` rows of `x` in shards of `shard_rows`; returns the outputs
    /// (`rows × output_dim`), kept in `ws` for [`Mlp::backward_sharded`].
    ///
    /// # Panics
    /// When `x.len() != rows · input_dim`.
    pub fn forward_sharded<'w>(
        &self,
        x: &[f32],
        rows: usize,
        shard_rows: usize,
        ws: &'w mut ShardedWorkspace,
    ) -> &'w [f32] {
        assert_eq!(x.len(), rows * self.input_dim(), "input batch length");
        let shard_rows = shard_rows.max(1);
        let shards = rows.div_ceil(shard_rows).max(1);
        ws.shards.resize_with(shards, Workspace::default);
        ws.rows = rows;
        ws.shard_rows = shard_rows;
        let (i, o) = (self.input_dim(), self.output_dim());
        ws.outputs.resize(rows * o, 0.0);
        ws.shards[..shards]
            .par_iter_mut()
            .zip(ws.outputs.par_chunks_mut(shard_rows * o))
            .zip(x.par_chunks(shard_rows * i))
            .for_each(|((w, out), xs)| {
                let n = xs.len() / i.max(1);
                out.copy_from_slice(self.forward(xs, n, w));
            });
        &ws.outputs
    }

    /// Backward pass after [`Mlp::forward_sharded`] on the same workspace: given `dL/dy`
    /// (`rows × output_dim`), writes `dL/dparams` into `grads` (summed over the shards in
    /// order; `None`: not computed) and `dL/dx` into `grad_in` (`None`: not computed).
    ///
    /// # Panics
    /// When the lengths do not match the last forward pass.
    pub fn backward_sharded(
        &self,
        ws: &mut ShardedWorkspace,
        grad_out: &[f32],
        grads: Option<&mut [f32]>,
        grad_in: Option<&mut [f32]>,
    ) {
        let (i, o, p) = (self.input_dim(), self.output_dim(), self.num_params());
        let (rows, shard_rows) = (ws.rows, ws.shard_rows.max(1));
        assert_eq!(grad_out.len(), rows * o, "output gradient length");
        let shards = rows.div_ceil(shard_rows).max(1);
        let want_grads = grads.is_some();
        ws.grads.resize_with(shards, Vec::new);
        let mut empty: Vec<f32> = Vec::new();
        let grad_in: &mut [f32] = match grad_in {
            Some(g) => {
                assert_eq!(g.len(), rows * i, "input gradient length");
                g
            }
            None => &mut empty,
        };
        let want_in = !grad_in.is_empty();
        let in_chunk = if want_in { shard_rows * i } else { 0 };
        let mut in_chunks: Vec<&mut [f32]> = if want_in {
            grad_in.chunks_mut(in_chunk).collect()
        } else {
            (0..shards).map(|_| &mut [][..]).collect()
        };
        ws.shards[..shards]
            .par_iter_mut()
            .zip(ws.grads.par_iter_mut())
            .zip(grad_out.par_chunks(shard_rows * o))
            .zip(in_chunks.par_iter_mut())
            .for_each(|(((w, g), d), gin)| {
                let g = if want_grads {
                    g.resize(p, 0.0);
                    Some(&mut g[..])
                } else {
                    None
                };
                if want_in {
                    self.backward_input(w, d, g, gin);
                } else if let Some(g) = g {
                    self.backward(w, d, g);
                }
            });
        if let Some(grads) = grads {
            assert_eq!(grads.len(), p, "gradient vector length");
            grads.copy_from_slice(&ws.grads[0]);
            for g in &ws.grads[1..shards] {
                for (a, b) in grads.iter_mut().zip(g) {
                    *a += b;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Activation;

    #[test]
    fn sharded_passes_equal_the_whole_batch_and_do_not_depend_on_threads() {
        let net = Mlp::new(&[5, 12, 7, 3], Activation::Relu, Activation::Identity, 4);
        let rows = 37;
        let x: Vec<f32> = (0..rows * 5).map(|i| (i as f32 * 0.37).sin()).collect();
        let d: Vec<f32> = (0..rows * 3).map(|i| (i as f32 * 0.11).cos()).collect();
        let mut ws = Workspace::default();
        let y = net.forward(&x, rows, &mut ws).to_vec();
        let (mut g, mut gi) = (vec![0.0; net.num_params()], vec![0.0; x.len()]);
        net.backward_input(&mut ws, &d, Some(&mut g), &mut gi);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut sw = ShardedWorkspace::default();
                let ys = net.forward_sharded(&x, rows, 8, &mut sw).to_vec();
                let (mut gs, mut gis) = (vec![0.0; net.num_params()], vec![0.0; x.len()]);
                net.backward_sharded(&mut sw, &d, Some(&mut gs), Some(&mut gis));
                let mut only = vec![0.0; net.num_params()];
                net.backward_sharded(&mut sw, &d, Some(&mut only), None);
                assert_eq!(only, gs);
                (ys, gs, gis)
            })
        };
        let (ys, gs, gis) = run(1);
        // The same numbers as the whole batch up to the kernels' rounding (a shard's GEMM
        // may take another code path than the whole batch's).
        let close = |a: &[f32], b: &[f32]| {
            a.iter()
                .zip(b)
                .all(|(a, b)| (a - b).abs() <= 1e-5 * (1.0 + b.abs()))
        };
        assert!(close(&ys, &y) && close(&gis, &gi) && close(&gs, &g));
        assert_eq!(run(3), (ys, gs, gis), "any thread count, the same numbers");
    }
}
