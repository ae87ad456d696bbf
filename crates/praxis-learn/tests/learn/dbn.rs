//! The pitching paper's System 1: RBM energy and conditionals by hand, CD-1 raising the
//! exact likelihood, pretraining initialising the network, fine-tuning fitting the
//! paper's five training targets, and the ANN baseline.

use praxis_learn::dbn::{Dbn, DbnConfig, Rbm};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn rbm_2x3() -> Rbm {
    Rbm {
        n: 2,
        m: 3,
        w: vec![0.5, -1.0, 0.25, 2.0, 0.0, -0.5],
        a: vec![0.1, -0.2],
        b: vec![0.3, 0.0, -0.1],
    }
}

#[test]
fn energy_is_eq_1() {
    let r = rbm_2x3();
    // v = (1, 1), h = (1, 0, 1): −(w00 + w02 + w10 + w12) − (a0 + a1) − (b0 + b2)
    let e = r.energy(&[1.0, 1.0], &[1.0, 0.0, 1.0]);
    let expected = -(0.5 + 0.25 + 2.0 - 0.5) - (0.1 - 0.2) - (0.3 - 0.1);
    assert!((e - expected).abs() < 1e-12, "{e} vs {expected}");
}

#[test]
fn conditionals_are_eq_3_and_4() {
    let r = rbm_2x3();
    let s = |x: f64| 1.0 / (1.0 + (-x).exp());
    let h = r.hidden_probs(&[1.0, 0.0]);
    assert!(
        (h[0] - s(0.5 + 0.3)).abs() < 1e-12
            && (h[1] - s(-1.0)).abs() < 1e-12
            && (h[2] - s(0.25 - 0.1)).abs() < 1e-12
    );
    let v = r.visible_probs(&[0.0, 1.0, 1.0]);
    assert!(
        (v[0] - s(-1.0 + 0.25 + 0.1)).abs() < 1e-12 && (v[1] - s(0.0 - 0.5 - 0.2)).abs() < 1e-12
    );
}

#[test]
fn cd1_raises_the_exact_likelihood_of_the_data() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut r = Rbm::new(4, 3, &mut rng);
    let data = vec![
        vec![1.0, 1.0, 0.0, 0.0],
        vec![1.0, 1.0, 0.0, 0.0],
        vec![0.0, 0.0, 1.0, 1.0],
        vec![0.0, 0.0, 1.0, 1.0],
    ];
    let before = r.exact_log_likelihood(&data).unwrap();
    let mut err = f64::INFINITY;
    for _ in 0..300 {
        err = r.contrastive_divergence(&data, 0.5, 1, &mut rng);
    }
    let after = r.exact_log_likelihood(&data).unwrap();
    assert!(after > before + 1.0, "log-likelihood {before} -> {after}");
    assert!(err < 0.1, "reconstruction error {err}");
}

/// The paper's five training targets (board centres 1, 3, 5, 7, 9 of the 3×3 grid) mapped
/// to four motor parameters in [0, 1].
fn five_targets() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let c = [1.0 / 6.0, 0.5, 5.0 / 6.0];
    let xs: Vec<Vec<f64>> = [(0, 0), (2, 0), (1, 1), (0, 2), (2, 2)]
        .iter()
        .map(|&(i, j)| vec![c[i], c[j]])
        .collect();
    let ys = xs
        .iter()
        .map(|p| {
            vec![
                0.3 + 0.4 * p[0],
                0.2 + 0.6 * p[1],
                0.5 + 0.3 * (p[0] - p[1]),
                0.6 - 0.2 * p[0] * p[1],
            ]
        })
        .collect();
    (xs, ys)
}

#[test]
fn pretrained_dbn_and_ann_both_fit_the_training_targets() {
    let (xs, ys) = five_targets();
    let (mut dbn, errors) = Dbn::pretrain(DbnConfig::default(), &xs);
    assert_eq!(errors.len(), 3, "three stacked RBMs for 3x3 hidden units");
    assert!(errors.iter().all(|e| e.is_finite()));
    assert_eq!(dbn.net.sizes(), &[2, 3, 3, 3, 4]);
    // Pretraining starts from the ANN's initialisation (same seed) and replaces the hidden
    // layers' weights and biases by the RBMs'; the output layer keeps its initialisation.
    let ann_start = Dbn::ann(DbnConfig::default());
    let hidden = (2 * 3 + 3) + (3 * 3 + 3) + (3 * 3 + 3);
    let (pre, init) = (dbn.net.params(), ann_start.net.params());
    assert_eq!(pre.len(), hidden + 3 * 4 + 4);
    let changed = (0..hidden).filter(|&i| pre[i] != init[i]).count();
    assert!(
        changed >= hidden - 3,
        "only {changed} of {hidden} hidden parameters changed"
    );
    assert_eq!(
        &pre[hidden..],
        &init[hidden..],
        "the output layer is untouched"
    );
    let dbn_curve = dbn.fine_tune(&xs, &ys, 20_000);
    let mut ann = Dbn::ann(DbnConfig::default());
    let ann_curve = ann.fine_tune(&xs, &ys, 20_000);
    let (d, a) = (
        dbn_curve[dbn_curve.len() - 1],
        ann_curve[ann_curve.len() - 1],
    );
    eprintln!(
        "DBN RMSE at 0/1k/5k/20k: {:.4} {:.4} {:.4} {:.4}; ANN {:.4} {:.4} {:.4} {:.4}",
        dbn_curve[0],
        dbn_curve[999],
        dbn_curve[4999],
        d,
        ann_curve[0],
        ann_curve[999],
        ann_curve[4999],
        a
    );
    assert!(d < 0.05 && a < 0.05, "final RMSE: DBN {d}, ANN {a}");
    assert!(d < dbn_curve[0] && a < ann_curve[0]);
    let p = dbn.predict(&xs[2]);
    assert_eq!(p.len(), 4);
    assert!(
        p.iter().zip(&ys[2]).all(|(p, y)| (p - y).abs() < 0.1),
        "{p:?} vs {:?}",
        ys[2]
    );
}

#[test]
fn pretraining_is_deterministic_for_a_seed() {
    let (xs, _) = five_targets();
    let a = Dbn::pretrain(DbnConfig::default(), &xs).0;
    let b = Dbn::pretrain(DbnConfig::default(), &xs).0;
    assert_eq!(a.net.params(), b.net.params());
}
