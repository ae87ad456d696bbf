//! The benchmark's `report.md` (the thesis's three benchmarks as tables, and conclusions
//! generated from the numbers), written with the figures.

use std::fmt::Write as _;

use praxis_report::RunDir;

use super::figures;
use super::findings::thesis_checks;

use super::{BenchmarkConfig, CellRow, Learner};
use crate::ik::IkLearnError;

/// Per learner (in the config's order), the most DoFs it handles: DoF sets in the config's
/// order, stopping at the first whose mean error exceeds the threshold (the thesis's
/// definition: joints enabled one at a time "until the performance was noticeably
/// diminished"). `None` when it fails the first set.
pub fn morphology(config: &BenchmarkConfig, rows: &[CellRow]) -> Vec<(Learner, Option<usize>)> {
    config
        .learners
        .iter()
        .map(|&l| {
            let mut best = None;
            for set in &config.dof_sets {
                let dof = set.join(",");
                match rows
                    .iter()
                    .find(|r| r.dof == dof && r.learner == l.as_str())
                {
                    Some(r) if r.mean_mm <= 1e3 * config.morphology_threshold => {
                        best = Some(r.dof_count)
                    }
                    _ => break,
                }
            }
            (l, best)
        })
        .collect()
}

/// A learner × DoF-set table of `cell` (– where a cell is missing).
fn learner_table(
    md: &mut String,
    config: &BenchmarkConfig,
    rows: &[CellRow],
    cell: impl Fn(&CellRow) -> String,
) {
    let _ = write!(md, "| learner |");
    for set in &config.dof_sets {
        let _ = write!(md, " {} DoF |", set.len());
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|---|{}", "---|".repeat(config.dof_sets.len()));
    for &l in &config.learners {
        let _ = write!(md, "| {} |", l.as_str());
        for set in &config.dof_sets {
            let text = row(rows, &set.join(","), l).map_or("–".into(), &cell);
            let _ = write!(md, " {text} |");
        }
        let _ = writeln!(md);
    }
}

pub(super) fn row<'a>(rows: &'a [CellRow], dof: &str, l: Learner) -> Option<&'a CellRow> {
    rows.iter()
        .find(|r| r.dof == dof && r.learner == l.as_str())
}

/// `report.md`: the three benchmarks as tables and the conclusions drawn from them.
pub fn report_markdown(config: &BenchmarkConfig, rows: &[CellRow]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The thesis's comparison: every controller on the same targets\n\n\
         Budget `{}`, seed {}, {} held-out reachable targets per DoF set (seed {}); every \
         command scored by FK and the collision check (PPO: the episode's final pose), the \
         energy of the move to the first {} reached poses by the energy dataset's dynamic \
         simulation.\n",
        match config.budget {
            super::BudgetKind::Quick => "quick",
            super::BudgetKind::Paper => "paper",
        },
        config.seed,
        config.eval_targets,
        config.target_seed,
        config.budgets.energy_targets
    );
    let _ = writeln!(
        md,
        "## What each learner reads of the robot model\n\n\
         Besides what it executes (counted below as dataset samples, FK evaluations, env \
         steps or reaches):\n"
    );
    for l in &config.learners {
        let _ = writeln!(
            md,
            "- `{}`: {}",
            l.as_str(),
            l.model_knowledge(&config.budgets)
        );
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "## Accuracy (mean distance, mm; success within 1 cm)\n");
    learner_table(&mut md, config, rows, |r| {
        format!(
            "{} ({:.2}; crash {:.2})",
            mm(r.mean_mm),
            r.success_1cm,
            r.crash_rate
        )
    });
    let _ = writeln!(
        md,
        "\nDoF sets: {}.\n",
        config
            .dof_sets
            .iter()
            .map(|s| format!("{} = {}", s.len(), s.join(", ")))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(md, "## Resource efficiency\n");
    let _ = writeln!(md, "Training CPU seconds (and what training consumed):\n");
    learner_table(&mut md, config, rows, |r| {
        let consumed = if r.env_steps > 0 {
            format!("{} steps", r.env_steps)
        } else if r.reaches > 0 {
            format!("{} reaches", r.reaches)
        } else if r.dataset_samples > 0 {
            format!("{} samples", r.dataset_samples)
        } else if r.fk_evaluations > 0 {
            format!("{} FK evaluations", r.fk_evaluations)
        } else {
            "–".into()
        };
        format!("{} ({consumed})", cpu_s(r.train_cpu_s))
    });
    let _ = writeln!(
        md,
        "\nThe trained controller: energy of the move to the reached pose (J, Eq 3.9) and inference time per target:\n"
    );
    learner_table(&mut md, config, rows, |r| {
        format!("{:.2} J, {:.0} µs", r.energy_j, r.inference_us)
    });
    let _ = writeln!(md, "\nEvery figure per cell:\n");
    let _ = writeln!(
        md,
        "| DoF | learner | train wall s | train CPU s | peak RSS MB | dataset samples | FK evaluations | env steps | reaches | parameters | µs per target | energy J |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.1} | {:.1} | {:.0} | {} | {} | {} | {} | {} | {:.1} | {:.2} |",
            r.dof_count,
            r.learner,
            r.train_wall_s,
            r.train_cpu_s,
            r.peak_rss_mb,
            r.dataset_samples,
            r.fk_evaluations,
            r.env_steps,
            r.reaches,
            r.parameters,
            r.inference_us,
            r.energy_j
        );
    }
    let morph = morphology(config, rows);
    let _ = writeln!(
        md,
        "\n## Morphology (most DoFs within a mean error of {:.0} mm)\n",
        1e3 * config.morphology_threshold
    );
    let _ = writeln!(md, "| learner | DoFs handled |");
    let _ = writeln!(md, "|---|---|");
    for (l, m) in &morph {
        let _ = writeln!(
            md,
            "| {} | {} |",
            l.as_str(),
            m.map_or("none".to_string(), |n| n.to_string())
        );
    }
    let _ = writeln!(md, "\n## Conclusions (generated from the numbers above)\n");
    let _ = writeln!(md, "{}", conclusions(config, rows, &morph));
    md
}

/// One paragraph of conclusions, every statement computed from `rows`.
fn conclusions(
    config: &BenchmarkConfig,
    rows: &[CellRow],
    morph: &[(Learner, Option<usize>)],
) -> String {
    let mut out = Vec::new();
    for set in &config.dof_sets {
        let dof = set.join(",");
        let learned: Vec<&CellRow> = rows
            .iter()
            .filter(|r| r.dof == dof && r.learner != Learner::Numeric.as_str())
            .collect();
        let Some(best) = learned
            .iter()
            .min_by(|a, b| a.mean_mm.total_cmp(&b.mean_mm))
        else {
            continue;
        };
        let cheapest = learned
            .iter()
            .filter(|r| r.mean_mm <= 2.0 * best.mean_mm)
            .min_by(|a, b| a.train_cpu_s.total_cmp(&b.train_cpu_s));
        let mut s = format!(
            "With {} DoF the most accurate learned controller is {} ({} mm mean, {:.0} % within 1 cm)",
            set.len(),
            best.learner,
            mm(best.mean_mm),
            100.0 * best.success_1cm
        );
        if let Some(c) = cheapest
            && c.learner != best.learner
        {
            let _ = write!(
                s,
                "; {} comes within twice its error for {:.1} CPU s against {:.1}",
                c.learner, c.train_cpu_s, best.train_cpu_s
            );
        }
        if let Some(n) = row(rows, &dof, Learner::Numeric) {
            let _ = write!(
                s,
                "; numeric IK reaches {:.2} mm but spends {:.0} µs per target",
                n.mean_mm, n.inference_us
            );
        }
        out.push(s + ".");
    }
    let most = morph
        .iter()
        .filter(|(l, _)| *l != Learner::Numeric)
        .filter_map(|(_, m)| *m)
        .max();
    let threshold = 1e3 * config.morphology_threshold;
    match most {
        Some(n) => {
            let winners: Vec<&str> = morph
                .iter()
                .filter(|(l, m)| *l != Learner::Numeric && *m == Some(n))
                .map(|(l, _)| l.as_str())
                .collect();
            out.push(format!(
                "The learned {} that handle{} the most DoFs within {threshold:.0} mm: {} ({n}).",
                if winners.len() == 1 { "controller" } else { "controllers" },
                if winners.len() == 1 { "s" } else { "" },
                winners.join(", ")
            ));
        }
        None if morph.iter().any(|(l, _)| *l != Learner::Numeric) => out.push(format!(
            "No learned controller handles even the first DoF set within {threshold:.0} mm at this budget."
        )),
        None => {}
    }
    let mut text = out.join(" ");
    let checks = thesis_checks(config, rows, morph);
    if !checks.is_empty() {
        text.push_str("\n\nThe thesis's findings, checked against these numbers:\n\n");
        for c in checks {
            let _ = writeln!(text, "- {c}");
        }
    }
    text
}

/// CPU seconds as the tables print them: one decimal below 10 s.
pub(super) fn cpu_s(x: f64) -> String {
    if x < 10.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.0}")
    }
}

/// A distance in mm, with two decimals below 1 mm.
pub(super) fn mm(x: f64) -> String {
    if x < 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.1}")
    }
}

/// Write `report.md` and the figures into the run folder.
pub(super) fn write(
    config: &BenchmarkConfig,
    run: &RunDir,
    rows: &[CellRow],
) -> Result<(), IkLearnError> {
    praxis_report::write_atomic(
        &run.file("report.md"),
        report_markdown(config, rows).as_bytes(),
    )?;
    figures::write(config, run, rows)
}

#[cfg(test)]
mod tests {
    use super::super::findings::Finding;
    use super::*;

    fn cell(dof: &[&str], learner: Learner, mean_mm: f64, cpu: f64) -> CellRow {
        CellRow {
            dof: dof.join(","),
            dof_count: dof.len(),
            learner: learner.as_str().into(),
            targets: 10,
            mse_m2: (mean_mm / 1e3).powi(2),
            mean_mm,
            median_mm: mean_mm,
            p95_mm: mean_mm,
            success_1cm: f64::from(u8::from(mean_mm < 10.0)),
            success_5cm: 1.0,
            crash_rate: 0.0,
            train_wall_s: cpu,
            train_cpu_s: cpu,
            peak_rss_mb: 10.0,
            dataset_samples: 0,
            fk_evaluations: 0,
            env_steps: if learner == Learner::Ppo { 1000 } else { 0 },
            reaches: if learner == Learner::Cognition {
                100
            } else {
                0
            },
            parameters: 1,
            inference_us: 1.0,
            energy_j: 1.0,
            energy_settled: 1.0,
        }
    }

    fn grid(ppo_mm: [f64; 2]) -> (BenchmarkConfig, Vec<CellRow>) {
        let sets: [&[&str]; 2] = [&["SHOULDER"], &["SHOULDER", "ELBOW", "WRIST"]];
        let config = BenchmarkConfig {
            dof_sets: sets
                .iter()
                .map(|s| s.iter().map(|j| j.to_string()).collect())
                .collect(),
            learners: vec![
                Learner::SupervisedJoint,
                Learner::SupervisedEfficient,
                Learner::Es,
                Learner::Ppo,
                Learner::Cognition,
            ],
            ..BenchmarkConfig::default()
        };
        let mut rows = Vec::new();
        for (k, s) in sets.iter().enumerate() {
            rows.push(cell(s, Learner::SupervisedJoint, [2.0, 60.0][k], 10.0));
            rows.push(cell(s, Learner::SupervisedEfficient, [5.0, 80.0][k], 5.0));
            rows.push(cell(s, Learner::Es, [8.0, 120.0][k], 100.0));
            rows.push(cell(s, Learner::Ppo, ppo_mm[k], 400.0));
            rows.push(cell(s, Learner::Cognition, [1.0, 15.0][k], 20.0));
        }
        (config, rows)
    }

    fn checks(ppo_mm: [f64; 2]) -> Vec<Finding> {
        let (config, rows) = grid(ppo_mm);
        thesis_checks(&config, &rows, &morphology(&config, &rows))
    }

    /// The finding whose claim contains `key`.
    fn find<'a>(checks: &'a [Finding], key: &str) -> &'a Finding {
        checks
            .iter()
            .find(|c| c.claim.contains(key))
            .unwrap_or_else(|| panic!("no check on {key:?} in {checks:#?}"))
    }

    /// Every finding of the thesis's conclusion is checked, with its figures from the rows,
    /// and the verdict follows the numbers.
    #[test]
    fn the_thesis_conclusion_is_checked_point_by_point_from_the_numbers() {
        let c = checks([1.5, 18.0]);
        let faster = find(&c, "much faster to train");
        assert!(
            faster.evidence.contains("20 CPU s") && faster.holds,
            "{faster:#?}"
        );
        assert_eq!(faster.source, "Thesis, Chapter 4");
        let drops = find(&c, "drops drastically");
        assert!(
            drops.evidence.contains("2.0 mm") && drops.holds,
            "{drops:#?}"
        );
        let efficient = find(&c, "efficient dataset");
        assert!(efficient.evidence.contains("0 of 2") && efficient.holds);
        let costly: Vec<&Finding> = c
            .iter()
            .filter(|f| f.claim.contains("extremely resource-consuming"))
            .collect();
        assert_eq!(costly.len(), 1, "only ES is in the grid");
        assert!(costly[0].holds);
        let best = find(&c, "performs best");
        assert!(best.evidence.contains("2 of 2") && best.holds);
        let cost = find(&c, "noticeable cost");
        assert!(cost.evidence.contains("2000 simulated env steps"));
        assert!(
            cost.evidence
                .contains("× the joint-loss MLP's CPU time, against more than 2× asked")
        );
        let dofs = find(&c, "more DoFs than the supervised MLP");
        assert!(dofs.evidence.contains("3 against 1") && dofs.holds);
        let efficient_method = find(&c, "sample-efficient");
        assert!(efficient_method.evidence.contains("2 of 2") && efficient_method.holds);
        // As the report prints it.
        assert!(
            faster
                .to_string()
                .starts_with("Thesis, Chapter 4: supervised learning is much faster to train — ")
                && faster.to_string().ends_with(" (holds).")
        );

        // The paragraph names every learner tied for the most DoFs; the checks follow as a list.
        let (config, rows) = grid([1.5, 18.0]);
        let text = conclusions(&config, &rows, &morphology(&config, &rows));
        assert!(
            text.contains("controllers that handle the most DoFs within 20 mm: ppo, cognition (3)"),
            "{text}"
        );
        assert!(
            text.contains("\n- Thesis, Chapter 4: supervised learning"),
            "{text}"
        );

        // PPO worse than the MLP everywhere: the same checks now fail, by the numbers.
        let c = checks([3.0, 70.0]);
        let best = find(&c, "performs best");
        assert!(best.evidence.contains("0 of 2") && !best.holds);
        assert!(!find(&c, "more DoFs than the supervised MLP").holds);
        assert!(
            find(&c, "performs best")
                .to_string()
                .ends_with("(does not hold here).")
        );
    }
}
