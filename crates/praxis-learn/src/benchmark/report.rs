//! The benchmark's `report.md` (the thesis's three benchmarks as tables, and conclusions
//! generated from the numbers) and its figures.

use std::fmt::Write as _;

use praxis_report::{RunDir, Series, line_plot};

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

fn row<'a>(rows: &'a [CellRow], dof: &str, l: Learner) -> Option<&'a CellRow> {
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
    let _ = writeln!(md, "## Accuracy (mean distance, mm; success within 1 cm)\n");
    let _ = write!(md, "| learner |");
    for set in &config.dof_sets {
        let _ = write!(md, " {} DoF |", set.len());
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|---|{}", "---|".repeat(config.dof_sets.len()));
    for &l in &config.learners {
        let _ = write!(md, "| {} |", l.as_str());
        for set in &config.dof_sets {
            match row(rows, &set.join(","), l) {
                Some(r) => {
                    let _ = write!(
                        md,
                        " {:.1} ({:.2}; crash {:.2}) |",
                        r.mean_mm, r.success_1cm, r.crash_rate
                    );
                }
                None => {
                    let _ = write!(md, " – |");
                }
            }
        }
        let _ = writeln!(md);
    }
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
            "With {} DoF the most accurate learned controller is {} ({:.1} mm mean, {:.0} % within 1 cm)",
            set.len(),
            best.learner,
            best.mean_mm,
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
    let learned_morph = morph
        .iter()
        .filter(|(l, _)| *l != Learner::Numeric)
        .max_by_key(|(_, m)| m.unwrap_or(0));
    match learned_morph {
        Some((l, Some(n))) => out.push(format!(
            "The learned controller that handles the most DoFs within {:.0} mm is {} ({n}).",
            1e3 * config.morphology_threshold,
            l.as_str()
        )),
        Some(_) => out.push(format!(
            "No learned controller handles even the first DoF set within {:.0} mm at this budget.",
            1e3 * config.morphology_threshold
        )),
        None => {}
    }
    // The thesis's findings, checked.
    let mean_over = |l: Learner, small: bool| -> Option<f64> {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.learner == l.as_str() && (r.dof_count <= 2) == small)
            .map(|r| r.mean_mm)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    if let (Some(a), Some(b)) = (
        mean_over(Learner::SupervisedJoint, true),
        mean_over(Learner::SupervisedJoint, false),
    ) {
        out.push(format!(
            "Thesis, §3.1.5: the joint-loss MLP is good while the DoFs do not overlap and poor once they do — here {:.1} mm on average with ≤ 2 DoF against {:.1} mm with more ({}).",
            a,
            b,
            if b > 2.0 * a { "holds" } else { "does not hold here" }
        ));
    }
    let pairs: Vec<(f64, f64)> = config
        .dof_sets
        .iter()
        .filter_map(|s| {
            let d = s.join(",");
            Some((
                row(rows, &d, Learner::SupervisedJoint)?.mean_mm,
                row(rows, &d, Learner::SupervisedEfficient)?.mean_mm,
            ))
        })
        .collect();
    if !pairs.is_empty() {
        let better = pairs.iter().filter(|(p, e)| e < p).count();
        out.push(format!(
            "Thesis: the efficient dataset is no better than the plain one — it is better on {better} of {} DoF sets ({}).",
            pairs.len(),
            if better * 2 <= pairs.len() { "holds" } else { "does not hold here" }
        ));
    }
    let handled = |l: Learner| morph.iter().find(|(m, _)| *m == l).and_then(|(_, n)| *n);
    if config.learners.contains(&Learner::Ppo)
        && config.learners.contains(&Learner::SupervisedJoint)
    {
        let (p, s) = (handled(Learner::Ppo), handled(Learner::SupervisedJoint));
        out.push(format!(
            "Thesis, Chapter 4: PPO handles more DoFs than the supervised MLP — {} against {} ({}).",
            p.map_or("none".into(), |n| n.to_string()),
            s.map_or("none".into(), |n| n.to_string()),
            if p.unwrap_or(0) > s.unwrap_or(0) { "holds" } else { "does not hold here" }
        ));
    }
    let cpu = |l: Learner| -> Option<f64> {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.learner == l.as_str())
            .map(|r| r.train_cpu_s)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum())
    };
    let mean_all = |l: Learner| -> Option<f64> {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r.learner == l.as_str())
            .map(|r| r.mean_mm)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    for bb in [Learner::Es, Learner::De] {
        let (Some(c), Some(sc), Some(m), Some(sm)) = (
            cpu(bb),
            cpu(Learner::SupervisedJoint),
            mean_all(bb),
            mean_all(Learner::SupervisedJoint),
        ) else {
            continue;
        };
        out.push(format!(
            "Thesis: black-box optimisation needs more computing than the supervised MLP for a less accurate controller — {} spent {c:.0} CPU s in all for {m:.1} mm on average, the joint-loss MLP {sc:.0} CPU s for {sm:.1} mm ({}).",
            bb.as_str(),
            if c > sc && m > sm { "holds" } else { "does not hold here" }
        ));
    }
    out.join(" ")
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
    let series = |x: fn(&CellRow) -> f64, y: fn(&CellRow) -> f64| -> Vec<Series> {
        config
            .learners
            .iter()
            .map(|l| Series {
                label: l.as_str().into(),
                points: rows
                    .iter()
                    .filter(|r| r.learner == l.as_str())
                    .map(|r| (x(r), y(r)))
                    .collect(),
            })
            .filter(|s| !s.points.is_empty())
            .collect()
    };
    line_plot(
        &run.file("accuracy_vs_dof.svg"),
        "accuracy per learner and DoF count (held-out targets)",
        "enabled DoFs",
        "mean distance (mm)",
        &series(|r| r.dof_count as f64, |r| r.mean_mm.max(1e-3)),
        true,
    )?;
    line_plot(
        &run.file("accuracy_vs_cpu.svg"),
        "accuracy against training CPU time (each point a DoF set)",
        "training CPU s",
        "mean distance (mm)",
        &series(|r| r.train_cpu_s.max(1e-3), |r| r.mean_mm.max(1e-3)),
        true,
    )?;
    line_plot(
        &run.file("energy_per_reach.svg"),
        "energy of the move to the reached pose (Eq 3.9)",
        "enabled DoFs",
        "energy (J)",
        &series(|r| r.dof_count as f64, |r| r.energy_j.max(1e-3)),
        true,
    )?;
    Ok(())
}
