//! Saved networks: a model folder's `weights.safetensors` (`Mlp::load`, which also reads
//! the network's shape and activations from the safetensors header).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "scratch.rs"]
#[allow(dead_code)]
mod scratch;

fuzz_target!(|data: &[u8]| {
    let path = scratch::file("weights.safetensors", data);
    let dir = path.parent().expect("scratch folder").to_owned();
    if let Ok(net) = praxis_nn::Mlp::load(&dir) {
        let x = vec![0.5; net.input_dim()];
        let mut ws = praxis_nn::Workspace::default();
        let _ = net.forward(&x, 1, &mut ws);
    }
});
