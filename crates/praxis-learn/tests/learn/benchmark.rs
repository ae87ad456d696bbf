//! The benchmark's morphology grid (thesis §3.1.5) through the library.

use praxis_learn::TrainControl;
use praxis_learn::benchmark::{self, BenchmarkConfig, Budgets, DOF_ORDER, Learner};
use praxis_learn::ik::IkLearnError;
use praxis_robot::bundled;

/// `BenchmarkConfig::morphology(k)` grows the DoF sets one joint at a time in the thesis's
/// order, runs the supervised learners beside numeric IK, and draws Fig 3.9/3.10 from the
/// joint-loss cells' loss curves; a count outside 1…7 is refused naming `max_dof`.
#[test]
fn the_morphology_grid_grows_dof_sets_and_draws_the_loss_figures() {
    let dir = std::env::temp_dir().join(format!("praxis-learn-morphology-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let config = BenchmarkConfig {
        budgets: Budgets {
            samples: 2000,
            energy_samples: 60,
            epsilon: 0.05,
            epochs: 2,
            energy_targets: 2,
            ..Budgets::default()
        },
        eval_targets: 20,
        ..BenchmarkConfig::morphology(2).unwrap()
    };
    assert_eq!(
        config.dof_sets,
        [
            vec![DOF_ORDER[0].to_string()],
            vec![DOF_ORDER[0].into(), DOF_ORDER[1].into()]
        ]
    );
    assert_eq!(config.learners, Learner::SUPERVISED);
    let mut cells = Vec::new();
    let rows = benchmark::run(
        &config,
        &bundled::panda(),
        &dir,
        TrainControl::default(),
        &mut |_, _, cell| cells.push(cell.to_owned()),
    )
    .unwrap();
    assert_eq!(rows.len(), 8, "4 learners × 2 DoF sets");
    assert_eq!(cells[0], "dof1-supervised-joint");
    assert!(
        rows.iter()
            .filter(|r| r.learner == "numeric")
            .all(|r| r.mean_mm < 1.0),
        "{rows:?}"
    );
    for f in [
        "report.md",
        "results.csv",
        "accuracy_vs_dof.svg",
        "fig3_9_joint_losses.svg",
        "fig3_10_efficient_losses.svg",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    // A pair of curves (train, test) per DoF set.
    let fig = std::fs::read_to_string(dir.join("fig3_9_joint_losses.svg")).unwrap();
    for label in ["1 DoF train", "1 DoF test", "2 DoF train", "2 DoF test"] {
        assert!(fig.contains(label), "{label}");
    }
    for bad in [0, 8] {
        assert!(matches!(
            BenchmarkConfig::morphology(bad),
            Err(IkLearnError::Config {
                field: "max_dof",
                ..
            })
        ));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
