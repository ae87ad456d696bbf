//! Integration tests of praxis-nn: gradients against finite differences, training,
//! batching, safetensors round trips and bad files.

use praxis_nn::{Activation, Adam, Mlp, NnError, Workspace};

fn loss(net: &Mlp, params: &[f32], x: &[f32], t: &[f32], batch: usize) -> f64 {
    let mut ws = Workspace::default();
    let y = net.forward_with(params, x, batch, &mut ws);
    y.iter()
        .zip(t)
        .map(|(a, b)| 0.5 * ((a - b) as f64).powi(2))
        .sum()
}

#[test]
fn parameter_count_of_the_thesis_network() {
    for (n, expected) in [(1, 34_049), (2, 34_178), (3, 34_307), (7, 34_823)] {
        let net = Mlp::new(
            &[3, 256, 128, n],
            Activation::Sigmoid,
            Activation::Identity,
            0,
        );
        assert_eq!(net.num_params(), expected, "3-256-128-{n}");
    }
}

#[test]
fn gradients_match_central_differences() {
    for (hidden, output) in [
        (Activation::Tanh, Activation::Identity),
        (Activation::Sigmoid, Activation::Sigmoid),
        (Activation::Relu, Activation::Tanh),
    ] {
        let mut net = Mlp::new(&[3, 5, 4, 2], hidden, output, 7);
        if hidden == Activation::Relu {
            // Keep every ReLU away from its kink, where a finite difference is meaningless:
            // small hidden weights and biases of ±2 (half the units on, half off) keep each
            // pre-activation at least 1 from zero for these inputs, so both branches are
            // checked and every parameter must agree.
            let sizes = net.sizes().to_vec();
            let p = net.params_mut();
            let mut offset = 0;
            for l in 0..sizes.len() - 2 {
                let (n, m) = (sizes[l], sizes[l + 1]);
                for w in &mut p[offset..offset + n * m] {
                    *w *= 0.1;
                }
                for (k, b) in p[offset + n * m..offset + n * m + m].iter_mut().enumerate() {
                    *b = if k % 2 == 0 { 2.0 } else { -2.0 };
                }
                offset += n * m + m;
            }
        }
        let net = net;
        let batch = 4;
        let x: Vec<f32> = (0..batch * 3).map(|i| (i as f32 * 0.37).sin()).collect();
        let t: Vec<f32> = (0..batch * 2)
            .map(|i| (i as f32 * 0.61).cos() * 0.5)
            .collect();
        let mut ws = Workspace::default();
        let y = net.forward(&x, batch, &mut ws).to_vec();
        let grad_out: Vec<f32> = y.iter().zip(&t).map(|(a, b)| a - b).collect();
        let mut grads = vec![0.0; net.num_params()];
        net.backward(&mut ws, &grad_out, &mut grads);
        let mut p = net.params().to_vec();
        let h = 1e-3f32;
        let mut mismatches = 0;
        for k in 0..p.len() {
            let orig = p[k];
            p[k] = orig + h;
            let lp = loss(&net, &p, &x, &t, batch);
            p[k] = orig - h;
            let lm = loss(&net, &p, &x, &t, batch);
            p[k] = orig;
            let fd = (lp - lm) / (2.0 * h as f64);
            let g = grads[k] as f64;
            if (g - fd).abs() > 2e-3 * (1.0 + fd.abs()) {
                mismatches += 1;
                eprintln!("{hidden:?}/{output:?} param {k}: backprop {g} vs fd {fd}");
            }
        }
        assert_eq!(
            mismatches, 0,
            "{hidden:?}/{output:?}: parameters whose gradient differs"
        );
    }
}

#[test]
fn batched_forward_equals_row_by_row() {
    let net = Mlp::new(&[3, 16, 8, 2], Activation::Sigmoid, Activation::Identity, 1);
    let x: Vec<f32> = (0..30).map(|i| i as f32 / 30.0).collect();
    let mut ws = Workspace::default();
    let batched = net.forward(&x, 10, &mut ws).to_vec();
    for r in 0..10 {
        let y = net.forward(&x[3 * r..3 * r + 3], 1, &mut ws).to_vec();
        for k in 0..2 {
            assert!((y[k] - batched[2 * r + k]).abs() < 1e-6);
        }
    }
}

#[test]
fn adam_fits_a_smooth_function() {
    // y = sin(3x) on [-1, 1].
    let mut net = Mlp::new(&[1, 32, 32, 1], Activation::Tanh, Activation::Identity, 3);
    let n = 64;
    let x: Vec<f32> = (0..n)
        .map(|i| -1.0 + 2.0 * i as f32 / (n - 1) as f32)
        .collect();
    let t: Vec<f32> = x.iter().map(|v| (3.0 * v).sin()).collect();
    let mut adam = Adam::new(net.num_params(), 0.01);
    let mut ws = Workspace::default();
    let mut grads = vec![0.0; net.num_params()];
    let mut mse = f32::INFINITY;
    for _ in 0..1500 {
        let y = net.forward(&x, n, &mut ws);
        mse = y
            .iter()
            .zip(&t)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f32>()
            / n as f32;
        let g: Vec<f32> = y
            .iter()
            .zip(&t)
            .map(|(a, b)| 2.0 * (a - b) / n as f32)
            .collect();
        net.backward(&mut ws, &g, &mut grads);
        let mut p = net.params().to_vec();
        adam.step(&mut p, &grads);
        net.set_params(&p).unwrap();
    }
    assert!(mse < 1e-3, "mse {mse}");
    assert_eq!(adam.steps(), 1500);
}

#[test]
fn save_load_round_trip_and_bad_files() {
    let dir = std::env::temp_dir().join(format!("praxis-nn-test-{}", std::process::id()));
    let net = Mlp::new(&[3, 7, 2], Activation::Sigmoid, Activation::Identity, 9);
    net.save(&dir).unwrap();
    let back = Mlp::load(&dir).unwrap();
    assert_eq!(back, net);
    let cfg = std::fs::read_to_string(dir.join("config.json")).unwrap();
    assert!(
        cfg.contains("\"sizes\": [3, 7, 2]") && cfg.contains("\"num_params\": 44"),
        "{cfg}"
    );
    // A truncated file is an error naming the file, not a panic.
    let path = dir.join("weights.safetensors");
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let e = Mlp::load(&dir).unwrap_err();
    assert!(matches!(e, NnError::BadWeights { .. }), "{e}");
    assert!(e.to_string().contains("weights.safetensors"));
    std::fs::write(&path, b"not a safetensors file").unwrap();
    assert!(Mlp::load(&dir).is_err());
    assert!(matches!(
        Mlp::load(&dir.join("missing")),
        Err(NnError::Io { .. })
    ));
    let mut net2 = net.clone();
    assert!(matches!(
        net2.set_params(&[0.0; 3]),
        Err(NnError::WrongParamCount {
            expected: 44,
            got: 3
        })
    ));
}

/// The data-parallel gradient equals one whole-batch backward pass, for any shard size, and
/// the thread count does not change it.
#[test]
fn sharded_gradient_equals_the_whole_batch() {
    let net = Mlp::new(&[3, 16, 8, 2], Activation::Relu, Activation::Identity, 3);
    let batch = 37;
    let x: Vec<f32> = (0..batch * 3).map(|i| (i as f32 * 0.21).sin()).collect();
    let t: Vec<f32> = (0..batch * 2).map(|i| (i as f32 * 0.43).cos()).collect();
    let mut ws = Workspace::default();
    let y = net.forward(&x, batch, &mut ws).to_vec();
    let grad_out: Vec<f32> = y.iter().zip(&t).map(|(a, b)| a - b).collect();
    let mut whole = vec![0.0; net.num_params()];
    net.backward(&mut ws, &grad_out, &mut whole);
    let expected_loss = loss(&net, net.params(), &x, &t, batch);
    let shard_loss = |first: usize, out: &[f32], g: &mut [f32]| {
        let mut l = 0.0;
        for (j, (o, gi)) in out.iter().zip(g.iter_mut()).enumerate() {
            let d = o - t[2 * first + j];
            l += 0.5 * (d as f64).powi(2);
            *gi = d;
        }
        l
    };
    let mut results = Vec::new();
    for shard in [1, 5, 16, 64] {
        let mut g = vec![0.0; net.num_params()];
        let l = net.loss_and_gradient(&x, batch, shard, &mut g, shard_loss);
        assert!(
            (l - expected_loss).abs() < 1e-6 * (1.0 + expected_loss),
            "shard {shard}"
        );
        for (a, b) in g.iter().zip(&whole) {
            assert!(
                (a - b).abs() < 1e-4 * (1.0 + b.abs()),
                "shard {shard}: {a} vs {b}"
            );
        }
        results.push(g);
    }
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = vec![0.0; net.num_params()];
    one_thread.install(|| net.loss_and_gradient(&x, batch, 5, &mut g, shard_loss));
    assert_eq!(g, results[1], "same shards, one thread: identical sums");
}

/// Orthogonal init: every layer's weight matrix has orthonormal columns (or rows, when it is
/// wider than tall) times its gain, biases are zero, and the same seed gives the same net.
#[test]
fn orthogonal_init_is_semi_orthogonal_and_seeded() {
    let sizes = [5usize, 16, 3];
    let gains = [2.0f32.sqrt(), 0.01];
    let mut net = Mlp::new(&sizes, Activation::Tanh, Activation::Identity, 1);
    net.init_orthogonal(&gains, 7);
    let mut again = Mlp::new(&sizes, Activation::Tanh, Activation::Identity, 1);
    again.init_orthogonal(&gains, 7);
    assert_eq!(net.params(), again.params());
    let mut offset = 0;
    for (w, &gain) in sizes.windows(2).zip(&gains) {
        let (i, o) = (w[0], w[1]);
        let at = |r: usize, c: usize| net.params()[offset + r * o + c] as f64 / gain as f64;
        // Gram matrix of the short side.
        let short = i.min(o);
        for a in 0..short {
            for b in 0..short {
                let dot: f64 = if i >= o {
                    (0..i).map(|r| at(r, a) * at(r, b)).sum()
                } else {
                    (0..o).map(|c| at(a, c) * at(b, c)).sum()
                };
                let expect = if a == b { 1.0 } else { 0.0 };
                assert!(
                    (dot - expect).abs() < 1e-4,
                    "layer {i}x{o}: <{a},{b}> = {dot}"
                );
            }
        }
        assert!(
            net.params()[offset + i * o..offset + i * o + o]
                .iter()
                .all(|&b| b == 0.0)
        );
        offset += i * o + o;
    }
}

/// The same network saved twice gives the same bytes (the safetensors header's metadata
/// keys in a fixed order), and the file still loads and reads in the safetensors crate.
#[test]
fn saved_weights_are_byte_reproducible() {
    let net = Mlp::new(&[3, 8, 2], Activation::Tanh, Activation::Identity, 5);
    let base = std::env::temp_dir().join(format!("praxis-nn-repro-{}", std::process::id()));
    let mut files = Vec::new();
    for k in 0..8 {
        let dir = base.join(k.to_string());
        net.save(&dir).unwrap();
        files.push(std::fs::read(dir.join("weights.safetensors")).unwrap());
        assert_eq!(Mlp::load(&dir).unwrap().params(), net.params());
    }
    assert!(
        files.windows(2).all(|w| w[0] == w[1]),
        "the saved bytes differ between saves"
    );
    let t = safetensors::SafeTensors::deserialize(&files[0]).unwrap();
    assert_eq!(t.tensor("layers.1.bias").unwrap().shape(), &[2]);
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn input_gradients_match_central_differences_and_leave_weights_alone() {
    let net = Mlp::new(&[4, 6, 3], Activation::Tanh, Activation::Identity, 3);
    let batch = 3;
    let x: Vec<f32> = (0..batch * 4).map(|i| (i as f32 * 0.53).sin()).collect();
    let t: Vec<f32> = (0..batch * 3).map(|i| (i as f32 * 0.29).cos()).collect();
    let mut ws = Workspace::default();
    let y = net.forward(&x, batch, &mut ws).to_vec();
    let grad_out: Vec<f32> = y.iter().zip(&t).map(|(a, b)| a - b).collect();
    let mut grad_in = vec![0.0; x.len()];
    let mut grads = vec![0.0; net.num_params()];
    net.backward_input(&mut ws, &grad_out, Some(&mut grads), &mut grad_in);
    // The weight gradients are those of `backward`.
    let y2 = net.forward(&x, batch, &mut ws).to_vec();
    assert_eq!(y, y2);
    let mut plain = vec![0.0; net.num_params()];
    net.backward(&mut ws, &grad_out, &mut plain);
    assert_eq!(grads, plain);
    // Input gradients alone (no weight gradients) are the same numbers.
    net.forward(&x, batch, &mut ws);
    let mut only = vec![0.0; x.len()];
    net.backward_input(&mut ws, &grad_out, None, &mut only);
    assert_eq!(only, grad_in);
    let h = 1e-3f32;
    for k in 0..x.len() {
        let mut xp = x.clone();
        xp[k] += h;
        let lp = loss(&net, net.params(), &xp, &t, batch);
        xp[k] -= 2.0 * h;
        let lm = loss(&net, net.params(), &xp, &t, batch);
        let fd = (lp - lm) / (2.0 * h as f64);
        assert!(
            (grad_in[k] as f64 - fd).abs() < 2e-3 * (1.0 + fd.abs()),
            "input {k}: backprop {} vs fd {fd}",
            grad_in[k]
        );
    }
}

#[test]
fn fan_in_uniform_init_is_bounded_and_seeded() {
    let mut a = Mlp::new(&[16, 8, 2], Activation::Relu, Activation::Identity, 0);
    let mut b = a.clone();
    a.init_fan_in_uniform(5);
    b.init_fan_in_uniform(5);
    assert_eq!(a, b);
    let first = &a.params()[..16 * 8 + 8];
    assert!(
        first.iter().all(|w| w.abs() <= 0.25),
        "1/√16 bounds layer 0"
    );
    assert!(first.iter().any(|w| w.abs() > 0.2));
    let second = &a.params()[16 * 8 + 8..];
    assert!(second.iter().all(|w| w.abs() <= 1.0 / 8f32.sqrt()));
    b.init_fan_in_uniform(6);
    assert_ne!(a, b);
}
