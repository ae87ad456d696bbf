//! Inverse dynamics: gravity torques, the mass matrix, RNEA's power balance, CRBA against RNEA.

mod common;

use nalgebra::{Point3, Vector3};
use praxis_robot::{KinematicTree, bundled};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use common::*;

// ---------------------------------------------------------------------------------------
// Inverse dynamics

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// Holding torques equal the gradient of the potential energy (central differences).
#[test]
fn gravity_torques_are_the_potential_gradient() {
    let m = bundled::panda();
    let dynamics = praxis_robot::InverseDynamics::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for _ in 0..20 {
        let q = random_pose(&m, &mut rng);
        let tau = dynamics.gravity_torques(&q, &G).unwrap();
        for k in 0..m.dof() {
            let h = 1e-6;
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += h;
            qm[k] -= h;
            let du = (dynamics.potential_energy(&qp, &G).unwrap()
                - dynamics.potential_energy(&qm, &G).unwrap())
                / (2.0 * h);
            assert!((tau[k] - du).abs() < 1e-5, "joint {k}: {} vs {du}", tau[k]);
        }
    }
    // The shoulder carries most of the arm: tens of N·m in a stretched pose.
    let stretched = [0.0, 1.2, 0.0, -0.2, 0.0, 1.5, 0.0, 0.02, 0.02];
    let tau = dynamics.gravity_torques(&stretched, &G).unwrap();
    assert!(tau[1].abs() > 20.0 && tau[1].abs() < 87.0, "{tau:?}");
}

/// ½ q̇ᵀ M q̇ equals the links' kinetic energies from finite-difference velocities.
#[test]
fn mass_matrix_gives_the_links_kinetic_energy() {
    let m = bundled::panda();
    let dynamics = praxis_robot::InverseDynamics::new(&m);
    let kin = KinematicTree::new(&m);
    let (mut fp, mut fm) = (kin.frames_buffer(), kin.frames_buffer());
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for _ in 0..20 {
        let q = random_pose(&m, &mut rng);
        let qd: Vec<f64> = (0..m.dof())
            .map(|i| {
                if i < 7 {
                    rng.random_range(-1.0..1.0)
                } else {
                    rng.random_range(-0.02..0.02)
                }
            })
            .collect();
        let mm = dynamics.mass_matrix(&q).unwrap();
        assert!((&mm - mm.transpose()).abs().max() < 1e-9, "symmetric");
        assert!(mm.clone().cholesky().is_some(), "positive definite");
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        kin.forward(&qp, &mut fp).unwrap();
        kin.forward(&qm, &mut fm).unwrap();
        let mut expected = 0.0;
        for (i, link) in m.links().iter().enumerate() {
            let Some(inertial) = &link.inertial else {
                continue;
            };
            let c = Point3::from(inertial.origin.translation.vector);
            let v = (fp[i].transform_point(&c) - fm[i].transform_point(&c)) / (2.0 * h);
            let r = fp[i].rotation * fm[i].rotation.transpose();
            let w = Vector3::new(
                r[(2, 1)] - r[(1, 2)],
                r[(0, 2)] - r[(2, 0)],
                r[(1, 0)] - r[(0, 1)],
            ) / (4.0 * h);
            let rc = fp[i].rotation * inertial.origin.rotation.to_rotation_matrix().matrix();
            let inertia = rc * inertial.inertia * rc.transpose();
            expected += 0.5 * inertial.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
        }
        let ke = dynamics.kinetic_energy(&q, &qd).unwrap();
        assert!(
            (ke - expected).abs() < 1e-6 * (1.0 + expected),
            "{ke} vs {expected}"
        );
    }
}

/// Power balance: along q(t) = q + t q̇ + ½ t² q̈, d(KE + U)/dt = τ · q̇ with τ from RNEA,
/// which checks the Coriolis and centrifugal terms too.
#[test]
fn rnea_torques_satisfy_the_power_balance() {
    let m = bundled::panda();
    let dynamics = praxis_robot::InverseDynamics::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for _ in 0..20 {
        let q = random_pose(&m, &mut rng);
        let qd: Vec<f64> = (0..9)
            .map(|i| {
                if i < 7 {
                    rng.random_range(-1.5..1.5)
                } else {
                    rng.random_range(-0.02..0.02)
                }
            })
            .collect();
        let qdd: Vec<f64> = (0..9)
            .map(|i| {
                if i < 7 {
                    rng.random_range(-3.0..3.0)
                } else {
                    rng.random_range(-0.1..0.1)
                }
            })
            .collect();
        let tau = dynamics.torques(&q, &qd, &qdd, &G).unwrap();
        let energy = |t: f64| {
            let qt: Vec<f64> = (0..9)
                .map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i])
                .collect();
            let vt: Vec<f64> = (0..9).map(|i| qd[i] + t * qdd[i]).collect();
            dynamics.kinetic_energy(&qt, &vt).unwrap() + dynamics.potential_energy(&qt, &G).unwrap()
        };
        let h = 1e-5;
        let de = (energy(h) - energy(-h)) / (2.0 * h);
        let power: f64 = tau.iter().zip(&qd).map(|(a, b)| a * b).sum();
        assert!(
            (de - power).abs() < 1e-5 * (1.0 + power.abs()),
            "{de} vs {power}"
        );
    }
}

/// The composite-rigid-body mass matrix (forward dynamics) equals the RNEA one column by
/// column, and its bias torques equal RNEA at zero acceleration: Panda (both mass
/// property sets), the pitcher, and a robot with prismatic, continuous and mimic joints.
#[test]
fn crba_mass_matrix_and_bias_equal_rnea() {
    let inertial = r#"<inertial><origin xyz="0.03 -0.02 0.05"/><mass value="0.4"/><inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0.002" izz="0.015"/></inertial>"#;
    let massive = TWO_LINK
        .replace(
            r#"<link name="finger"/>"#,
            &format!(r#"<link name="finger">{inertial}</link>"#),
        )
        .replace(
            r#"<link name="twin"/>"#,
            &format!(r#"<link name="twin">{inertial}</link>"#),
        )
        .replace(
            r#"<link name="wheel"/>"#,
            &format!(r#"<link name="wheel">{inertial}</link>"#),
        );
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for m in [
        bundled::panda(),
        bundled::panda_gym(),
        bundled::pitcher(),
        from_str(&massive).unwrap(),
    ] {
        let dynamics = praxis_robot::InverseDynamics::new(&m);
        let mut ws = dynamics.workspace();
        let mut crba = nalgebra::DMatrix::zeros(m.dof(), m.dof());
        let mut bias = vec![0.0; m.dof()];
        for _ in 0..10 {
            let q = random_pose(&m, &mut rng);
            let qd: Vec<f64> = (0..m.dof()).map(|_| rng.random_range(-1.0..1.0)).collect();
            dynamics
                .mass_matrix_and_bias(&q, &qd, &G, &mut ws, &mut crba, &mut bias)
                .unwrap();
            let rnea = dynamics.mass_matrix(&q).unwrap();
            let scale = rnea.abs().max();
            assert!(
                (&crba - &rnea).abs().max() < 1e-12 * (1.0 + scale),
                "{}: {crba} vs {rnea}",
                m.name()
            );
            let expected = dynamics.torques(&q, &qd, &vec![0.0; m.dof()], &G).unwrap();
            for (b, e) in bias.iter().zip(&expected) {
                assert!(
                    (b - e).abs() < 1e-12 * (1.0 + e.abs()),
                    "{}: {b} vs {e}",
                    m.name()
                );
            }
        }
    }
}
