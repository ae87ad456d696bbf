//! Criterion benchmarks of the kinematics hot paths on the bundled Panda: FK (one link and
//! all links), batched FK, Jacobian, position-only IK and the collision check.
//! Run with `cargo bench -p praxis-robot`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Point3;
use praxis_robot::{
    CollisionChecker, DofMask, IkSolverBuilder, IkTarget, Jacobian, KinematicTree, bundled,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn poses(n: usize) -> Vec<Vec<f64>> {
    let m = bundled::panda();
    let mask = DofMask::all(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    (0..n)
        .map(|_| {
            let mut q = m.rest_pose().to_vec();
            mask.sample(&m, &mut rng, &mut q);
            q
        })
        .collect()
}

fn kinematics(c: &mut Criterion) {
    let m = bundled::panda();
    let kin = KinematicTree::new(&m);
    let ee = m.end_effector();
    let qs = poses(1024);
    let mut frames = kin.frames_buffer();
    let mut i = 0;
    c.bench_function("fk/end_effector", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(
                kin.forward_link(black_box(&qs[i]), ee, &mut frames)
                    .unwrap(),
            );
        })
    });
    c.bench_function("fk/all_links", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            kin.forward(black_box(&qs[i]), &mut frames).unwrap();
            black_box(&frames);
        })
    });
    let flat: Vec<f64> = qs.iter().flatten().copied().collect();
    let mut out = vec![[0.0; 3]; qs.len()];
    let mut group = c.benchmark_group("fk_batch");
    group.throughput(Throughput::Elements(qs.len() as u64));
    group.bench_function("serial_1024", |b| {
        b.iter(|| kin.positions_batch(black_box(&flat), ee, &mut out).unwrap())
    });
    group.bench_function("parallel_1024", |b| {
        b.iter(|| {
            kin.positions_batch_parallel(black_box(&flat), ee, &mut out)
                .unwrap()
        })
    });
    group.finish();
    let mut jac = Jacobian::zeros(m.dof());
    c.bench_function("jacobian/end_effector", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(
                kin.jacobian(
                    black_box(&qs[i]),
                    ee,
                    &Point3::origin(),
                    &mut frames,
                    &mut jac,
                )
                .unwrap(),
            );
        })
    });
    let arm: Vec<String> = (0..7).map(|k| m.actuated_joint(k).name.clone()).collect();
    let mut solver = IkSolverBuilder::new(&m)
        .dof_mask(DofMask::from_names(&m, &arm).unwrap())
        .build();
    let targets: Vec<_> = qs
        .iter()
        .map(|q| kin.forward_link(q, ee, &mut frames).unwrap().translation)
        .collect();
    c.bench_function("ik/position_only", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(solver.solve(&IkTarget::Position(targets[i])).ok());
        })
    });
    let checker = CollisionChecker::new(&m).unwrap();
    let mut scratch = checker.scratch();
    c.bench_function("collision/check_first", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(checker.check_with(black_box(&qs[i]), &mut scratch).unwrap());
        })
    });
    c.bench_function("collision/check_all", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(checker.check(black_box(&qs[i])).unwrap());
        })
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
