//! Every optimiser minimises sphere and Rosenbrock in 10 and 1000 dimensions; DE's trial
//! vector on a hand-checked example; determinism; bad input.

use praxis_optim::*;

struct Sphere(usize);
impl Objective for Sphere {
    fn dim(&self) -> usize {
        self.0
    }
    fn evaluate(&self, x: &[f64]) -> f64 {
        x.iter().map(|v| (v - 0.5) * (v - 0.5)).sum()
    }
}

struct Rosenbrock(usize);
impl Objective for Rosenbrock {
    fn dim(&self) -> usize {
        self.0
    }
    fn evaluate(&self, x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum()
    }
}

/// Minimise for `generations`; returns (the best cost of the first generation, the best
/// cost at the end): progress is measured against the best the search started from, not
/// against a mean the best-ever cost beats by construction.
fn run(opt: &mut dyn Optimizer, obj: &dyn Objective, generations: usize) -> (f64, f64) {
    let mut first = None;
    let s = minimize(
        opt,
        obj,
        &StopCriteria {
            max_generations: Some(generations),
            ..Default::default()
        },
        |g| {
            first.get_or_insert(g.best_cost);
        },
    )
    .unwrap();
    (first.unwrap(), s.best_cost)
}

fn pso(dim: usize, particles: usize) -> Pso {
    Pso::new(
        Bounds::uniform(dim, -2.0, 2.0).unwrap(),
        PsoConfig {
            particles,
            inertia: 0.9,
            inertia_decay: 0.99,
            seed: 1,
            ..Default::default()
        },
    )
    .unwrap()
}

fn de(dim: usize, population: Option<usize>) -> DifferentialEvolution {
    DifferentialEvolution::new(
        Bounds::uniform(dim, -2.0, 2.0).unwrap(),
        DeConfig {
            population,
            seed: 2,
            ..Default::default()
        },
    )
    .unwrap()
}

fn es(dim: usize, lr: f64) -> EvolutionStrategy {
    EvolutionStrategy::new(
        vec![-1.0; dim],
        EsConfig {
            pairs: 20,
            sigma: 0.05,
            learning_rate: lr,
            seed: 3,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn pso_minimises_sphere_and_rosenbrock() {
    let (_, c) = run(&mut pso(10, 30), &Sphere(10), 400);
    assert!(c < 1e-6, "sphere 10: {c}");
    let (_, c) = run(&mut pso(10, 30), &Rosenbrock(10), 600);
    assert!(c < 20.0, "rosenbrock 10: {c}");
    // PSO is the weakest in 1000 dimensions (why the black-box issue adds an ES): it still
    // must at least halve the cost.
    let (start, c) = run(&mut pso(1000, 30), &Sphere(1000), 300);
    assert!(c < 0.5 * start, "sphere 1000: {start} -> {c}");
    let (start, c) = run(&mut pso(1000, 30), &Rosenbrock(1000), 300);
    assert!(c < 0.5 * start, "rosenbrock 1000: {start} -> {c}");
}

#[test]
fn de_minimises_sphere_and_rosenbrock() {
    let (_, c) = run(&mut de(10, None), &Sphere(10), 300);
    assert!(c < 1e-6, "sphere 10: {c}");
    let (_, c) = run(&mut de(10, None), &Rosenbrock(10), 1000);
    assert!(c < 10.0, "rosenbrock 10: {c}");
    let (start, c) = run(&mut de(1000, Some(30)), &Sphere(1000), 300);
    assert!(c < 0.5 * start, "sphere 1000: {start} -> {c}");
    let (start, c) = run(&mut de(1000, Some(30)), &Rosenbrock(1000), 300);
    assert!(c < 0.5 * start, "rosenbrock 1000: {start} -> {c}");
}

#[test]
fn es_minimises_sphere_and_rosenbrock() {
    let (_, c) = run(&mut es(10, 0.05), &Sphere(10), 500);
    // The best evaluated candidate sits σ-noise away from the centre.
    assert!(c < 5e-3, "sphere 10: {c}");
    let (start, c) = run(&mut es(10, 0.02), &Rosenbrock(10), 1500);
    assert!(c < 0.01 * start, "rosenbrock 10: {start} -> {c}");
    let (start, c) = run(&mut es(1000, 0.05), &Sphere(1000), 300);
    assert!(c < 0.05 * start, "sphere 1000: {start} -> {c}");
    let (start, c) = run(&mut es(1000, 0.02), &Rosenbrock(1000), 300);
    assert!(c < 0.05 * start, "rosenbrock 1000: {start} -> {c}");
}

/// best1bin by hand: best = (1, 1, 1), x_r0 = (3, 0, 2), x_r1 = (1, 2, 2), F = 0.5,
/// crossover on coordinates 0 and 2: b' = (2, 0, 1) → trial (2, target₁, 1).
#[test]
fn de_trial_vector_hand_checked() {
    let t = best1bin_trial(
        &[1.0, 1.0, 1.0],
        &[3.0, 0.0, 2.0],
        &[1.0, 2.0, 2.0],
        &[9.0, 8.0, 7.0],
        0.5,
        &[true, false, true],
    );
    assert_eq!(t, vec![2.0, 8.0, 1.0]);
}

#[test]
fn pso_follows_eq_8_and_starts_near_the_given_point() {
    let mut p = Pso::new(
        Bounds::uniform(4, -10.0, 10.0).unwrap(),
        PsoConfig {
            start: Some((vec![1.0; 4], vec![0.1; 4])),
            inertia: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    let first = p.ask();
    assert_eq!(first.len(), 3, "the paper's swarm of 3");
    assert!(first.iter().flatten().all(|v| (v - 1.0).abs() <= 0.1));
    p.tell(&[3.0, 1.0, 2.0]).unwrap();
    assert_eq!(p.best().1, 1.0);
    p.ask();
    assert!((p.inertia() - 0.95).abs() < 1e-12, "ω ← 0.95 ω");
    assert!(matches!(
        p.tell(&[1.0]),
        Err(OptimError::CountMismatch {
            expected: 3,
            got: 1
        })
    ));
    assert!(matches!(
        p.tell(&[1.0, f64::NAN, 0.0]),
        Err(OptimError::NanCost { index: 1 })
    ));
}

#[test]
fn optimisers_are_deterministic_for_a_seed() {
    let a = run(&mut de(8, None), &Rosenbrock(8), 20);
    let b = run(&mut de(8, None), &Rosenbrock(8), 20);
    assert_eq!(a, b);
    assert_eq!(
        run(&mut es(8, 0.02), &Sphere(8), 20),
        run(&mut es(8, 0.02), &Sphere(8), 20)
    );
    assert_eq!(
        run(&mut pso(8, 5), &Sphere(8), 20),
        run(&mut pso(8, 5), &Sphere(8), 20)
    );
    // Thread count does not matter: evaluate_population preserves order.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(
        pool.install(|| run(&mut de(8, None), &Rosenbrock(8), 20)),
        a
    );
}

#[test]
fn bad_configs_are_errors() {
    assert!(Bounds::new(vec![0.0], vec![0.0]).is_err());
    assert!(Bounds::new(vec![f64::NAN], vec![1.0]).is_err());
    assert!(
        Pso::new(
            Bounds::uniform(2, 0.0, 1.0).unwrap(),
            PsoConfig {
                particles: 0,
                ..Default::default()
            }
        )
        .is_err()
    );
    assert!(
        DifferentialEvolution::new(
            Bounds::uniform(2, 0.0, 1.0).unwrap(),
            DeConfig {
                recombination: 1.5,
                ..Default::default()
            }
        )
        .is_err()
    );
    assert!(
        EvolutionStrategy::new(
            vec![0.0],
            EsConfig {
                sigma: 0.0,
                ..Default::default()
            }
        )
        .is_err()
    );
    let mut p = pso(3, 2);
    assert!(matches!(
        minimize(&mut p, &Sphere(4), &StopCriteria::default(), |_| {}),
        Err(OptimError::WrongDimension { .. })
    ));
}

#[test]
fn a_three_particle_pso_with_the_eq_8_schedule_converges() {
    // The pitching paper's swarm: 3 particles, C1 = C2 = 2, ω decaying ×0.95 per iteration.
    let paper = |seed| {
        Pso::new(
            Bounds::uniform(2, -2.0, 2.0).unwrap(),
            PsoConfig {
                seed,
                ..PsoConfig::default()
            },
        )
        .unwrap()
    };
    let cfg = PsoConfig::default();
    assert_eq!(
        (cfg.particles, cfg.c1, cfg.c2, cfg.inertia_decay),
        (3, 2.0, 2.0, 0.95)
    );
    let mut solved = 0;
    for seed in 0..10 {
        let (start, c) = run(&mut paper(seed), &Sphere(2), 200);
        assert!(c < start, "sphere: {start} -> {c}");
        if c < 1e-4 {
            solved += 1;
        }
    }
    assert!(solved >= 8, "sphere solved by {solved}/10 swarms");
    // Rosenbrock's curved valley: the decaying inertia freezes the small swarm inside it,
    // short of the minimum for some seeds; every swarm improves on its best start, most by
    // an order of magnitude.
    let mut costs = Vec::new();
    let mut tenfold = 0;
    for seed in 0..10 {
        let (start, c) = run(&mut paper(seed), &Rosenbrock(2), 300);
        assert!(c < start, "rosenbrock: {start} -> {c}");
        if c < start / 10.0 {
            tenfold += 1;
        }
        costs.push(c);
    }
    assert!(
        tenfold >= 7,
        "{tenfold}/10 swarms gained tenfold: {costs:?}"
    );
    costs.sort_by(f64::total_cmp);
    assert!(costs[4] < 0.5, "median {costs:?}");
}

/// A generation split across copies of the strategy by its noise seeds (what travels to
/// distributed workers) equals `ask`/`tell` bit for bit.
#[test]
fn es_split_by_seeds_equals_ask_and_tell() {
    let obj = Rosenbrock(50);
    let mut whole = es(50, 0.02);
    let mut driver = es(50, 0.02);
    let mut workers = [es(50, 0.02), es(50, 0.02)];
    for _ in 0..30 {
        let costs: Vec<f64> = whole.ask().iter().map(|x| obj.evaluate(x)).collect();
        whole.tell(&costs).unwrap();

        let seeds = driver.draw_seeds();
        let (a, b) = seeds.split_at(7);
        let mut split: Vec<f64> = Vec::new();
        for (w, part) in workers.iter().zip([a, b]) {
            split.extend(w.candidates(part).iter().map(|x| obj.evaluate(x)));
        }
        assert_eq!(split, costs);
        driver.tell_seeds(&seeds, &split).unwrap();
        for w in &mut workers {
            w.tell_seeds(&seeds, &split).unwrap();
        }
    }
    assert_eq!(driver.center(), whole.center());
    assert_eq!(workers[1].center(), whole.center());
    assert_eq!(driver.best(), whole.best());
    assert!(driver.tell_seeds(&[1, 2], &[0.0; 4]).is_err());
}
