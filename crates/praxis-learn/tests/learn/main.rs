//! The integration tests of praxis-learn, one binary: black-box IK, the DBN, the pitching
//! game.

mod benchmark;
mod blackbox;
mod config;
mod dbn;
mod ik;
mod offpolicy;
mod pitch;
mod ppo;
mod replay;

/// The output of the MLP saved as `weights` (`layers.L.weight`, in × out, and
/// `layers.L.bias`, float32) for input `x`, computed from the file alone in f64, with
/// `hidden` between layers: what a user of another framework would write.
pub fn forward_from_safetensors(
    weights: &std::path::Path,
    mut x: Vec<f64>,
    hidden: fn(f64) -> f64,
) -> Vec<f64> {
    let bytes = std::fs::read(weights).unwrap();
    let tensors = safetensors::SafeTensors::deserialize(&bytes).unwrap();
    let layers = tensors.names().len() / 2;
    for l in 0..layers {
        let read = |name: &str| {
            let v = tensors.tensor(&format!("layers.{l}.{name}")).unwrap();
            let d: Vec<f64> = v
                .data()
                .chunks(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64)
                .collect();
            (v.shape().to_vec(), d)
        };
        let ((shape, w), (_, mut y)) = (read("weight"), read("bias"));
        for (r, xr) in x.iter().enumerate() {
            for (c, yc) in y.iter_mut().enumerate() {
                *yc += xr * w[r * shape[1] + c];
            }
        }
        if l + 1 < layers {
            y.iter_mut().for_each(|v| *v = hidden(*v));
        }
        x = y;
    }
    x
}
