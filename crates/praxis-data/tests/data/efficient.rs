use praxis_data::{DataError, Dataset, DatasetKind, DatasetMeta, efficient};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_dataset(n: usize, seed: u64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cartesian: Vec<[f64; 3]> = (0..n)
        .map(|_| {
            [
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(0.0..0.5),
            ]
        })
        .collect();
    let joints: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let energy = Some((0..n).map(|_| rng.random_range(0.0..10.0)).collect());
    Dataset {
        meta: DatasetMeta::new("panda", &["SHOULDER".into()], "ee", seed),
        cartesian,
        joints,
        energy,
    }
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Algorithm 3.1 written literally, O(n²), with the same draw order.
fn reference(d: &Dataset, eps: f64, seed: u64) -> (Vec<usize>, Vec<(usize, Vec<usize>)>) {
    let n = d.len();
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let e = d.energy.as_ref().unwrap();
    let mut remaining = vec![true; n];
    let mut kept = Vec::new();
    let mut clusters = Vec::new();
    for &s in &order {
        let s = s as usize;
        if !remaining[s] {
            continue;
        }
        let cluster: Vec<usize> = (0..n)
            .filter(|&i| remaining[i] && dist(&d.cartesian[i], &d.cartesian[s]) < eps)
            .collect();
        let best = *cluster
            .iter()
            .min_by(|&&a, &&b| e[a].total_cmp(&e[b]).then(a.cmp(&b)))
            .unwrap();
        for &i in &cluster {
            remaining[i] = false;
        }
        kept.push(best);
        clusters.push((s, cluster));
    }
    (kept, clusters)
}

#[test]
fn matches_the_literal_algorithm_and_its_invariants() {
    let d = random_dataset(3000, 5);
    let eps = 0.08;
    let (out, report) = efficient(&d, eps, 9).unwrap();
    let (kept, clusters) = reference(&d, eps, 9);
    let expected: Vec<f64> = kept.iter().map(|&i| d.joints[i]).collect();
    assert_eq!(out.joints, expected);
    assert_eq!(report.kept, kept.len());
    assert_eq!(out.meta.kind, DatasetKind::Efficient);
    assert_eq!(out.meta.epsilon, Some(eps));
    assert!(report.kept_fraction() > 0.01 && report.kept_fraction() < 0.5);
    let e = d.energy.as_ref().unwrap();
    let mut seen = vec![false; d.len()];
    for (k, (seed, cluster)) in clusters.iter().enumerate() {
        // Each kept point is its cluster's minimum, and inside the cluster's ball.
        assert!(cluster.iter().all(|&i| e[kept[k]] <= e[i]));
        assert!(dist(&d.cartesian[kept[k]], &d.cartesian[*seed]) < eps);
        // No two kept points lie within ε of one cluster's seed.
        let within = kept
            .iter()
            .filter(|&&j| dist(&d.cartesian[j], &d.cartesian[*seed]) < eps)
            .count();
        assert!(within >= 1);
        let later = kept[k + 1..]
            .iter()
            .filter(|&&j| dist(&d.cartesian[j], &d.cartesian[*seed]) < eps)
            .count();
        assert_eq!(
            later, 0,
            "a later cluster kept a point within eps of seed {seed}"
        );
        for &i in cluster {
            assert!(!seen[i], "sample {i} in two clusters");
            seen[i] = true;
        }
    }
    assert!(seen.iter().all(|&s| s), "every sample belongs to a cluster");
}

#[test]
fn is_deterministic_for_a_seed_and_shrinks_with_epsilon() {
    let d = random_dataset(5000, 1);
    assert_eq!(
        efficient(&d, 0.1, 3).unwrap().0,
        efficient(&d, 0.1, 3).unwrap().0
    );
    assert_ne!(
        efficient(&d, 0.1, 3).unwrap().0,
        efficient(&d, 0.1, 4).unwrap().0
    );
    let coarse = efficient(&d, 0.1, 3).unwrap().1.kept;
    let fine = efficient(&d, 0.03, 3).unwrap().1.kept;
    assert!(fine > coarse);
}

#[test]
fn needs_energy_and_a_positive_epsilon() {
    let mut d = random_dataset(10, 1);
    assert!(matches!(
        efficient(&d, 0.0, 0),
        Err(DataError::Config { .. })
    ));
    d.energy = None;
    assert!(matches!(
        efficient(&d, 0.1, 0),
        Err(DataError::NoEnergy { .. })
    ));
}
