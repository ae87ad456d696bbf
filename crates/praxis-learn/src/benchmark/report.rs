//! The benchmark's `report.md` (the thesis's three benchmarks as tables, and conclusions
//! generated from the numbers) and its figures.

use std::fmt::Write as _;

use praxis_report::{RunDir, ScatterSeries, Series, line_plot, scatter_plot};

use super::{BenchmarkConfig, CellRow, Learner};
use crate::ik::IkLearnError;
use crate::ik::supervised::EpochMetrics;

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
fn cpu_s(x: f64) -> String {
    if x < 10.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.0}")
    }
}

/// A distance in mm, with two decimals below 1 mm.
fn mm(x: f64) -> String {
    if x < 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.1}")
    }
}

/// One of the thesis's findings checked against a benchmark's numbers: where the thesis
/// says it, what it says, the figures that test it, and whether it holds. Printed as
/// `source: claim — evidence (holds | does not hold here).`
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// Where the thesis says it (`Thesis, Chapter 4`).
    pub source: &'static str,
    /// What it says.
    pub claim: &'static str,
    /// The figures of this benchmark that test it.
    pub evidence: String,
    /// Whether the figures bear it out.
    pub holds: bool,
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let verdict = if self.holds {
            "holds"
        } else {
            "does not hold here"
        };
        write!(
            f,
            "{}: {} — {} ({verdict}).",
            self.source, self.claim, self.evidence
        )
    }
}

/// The thesis's findings (§3.1.5 and the conclusion of Chapter 4), each checked against
/// `rows`: the finding, the figures that test it, and whether it holds here.
fn thesis_checks(
    config: &BenchmarkConfig,
    rows: &[CellRow],
    morph: &[(Learner, Option<usize>)],
) -> Vec<Finding> {
    let of = |l: Learner| rows.iter().filter(move |r| r.learner == l.as_str());
    let mean = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let mean_mm = |l: Learner| mean(of(l).map(|r| r.mean_mm).collect());
    let cpu = |l: Learner| -> Option<f64> {
        let v: Vec<f64> = of(l).map(|r| r.train_cpu_s).collect();
        (!v.is_empty()).then(|| v.iter().sum())
    };
    let mut out = Vec::new();

    // "Systems trained end-to-end, like supervised learning ones, are much faster to train."
    let others: Vec<(Learner, f64)> = [Learner::Es, Learner::De, Learner::Ppo]
        .into_iter()
        .filter_map(|l| Some((l, cpu(l)?)))
        .collect();
    if let (Some(sc), false) = (cpu(Learner::SupervisedJoint), others.is_empty()) {
        out.push(Finding {
            source: "Thesis, Chapter 4",
            claim: "supervised learning is much faster to train",
            evidence: format!(
                "the joint-loss MLP spent {sc:.0} CPU s over all DoF sets, {}",
                others
                    .iter()
                    .map(|(l, c)| format!("{} {c:.0}", l.as_str()))
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
            holds: others.iter().all(|(_, c)| *c > sc),
        });
    }

    // "… but their performance drops drastically as soon as there are overlapping DoFs."
    let small_large = |l: Learner, small: bool| {
        mean(
            of(l)
                .filter(|r| (r.dof_count <= 2) == small)
                .map(|r| r.mean_mm)
                .collect(),
        )
    };
    if let (Some(a), Some(b)) = (
        small_large(Learner::SupervisedJoint, true),
        small_large(Learner::SupervisedJoint, false),
    ) {
        out.push(Finding {
            source: "Thesis, §3.1.5 and Chapter 4",
            claim: "the joint-loss MLP is good while the DoFs do not overlap and drops drastically once they do",
            evidence: format!(
                "here {} mm on average with ≤ 2 DoF against {} mm with more",
                mm(a),
                mm(b),
            ),
            holds: b > 2.0 * a,
        });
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
        out.push(Finding {
            source: "Thesis, §3.1.5",
            claim: "the efficient dataset does not make the MLP handle overlapping DoFs",
            evidence: format!(
                "it is better than the plain dataset on {better} of {} DoF sets",
                pairs.len(),
            ),
            holds: better * 2 <= pairs.len(),
        });
    }

    // "Black box optimisation has proven to be extremely resource-consuming": more than
    // twice the joint-loss MLP's CPU time (the accuracies are given beside).
    for bb in [Learner::Es, Learner::De] {
        let (Some(c), Some(sc), Some(m), Some(sm)) = (
            cpu(bb),
            cpu(Learner::SupervisedJoint),
            mean_mm(bb),
            mean_mm(Learner::SupervisedJoint),
        ) else {
            continue;
        };
        out.push(Finding {
            source: "Thesis, Chapter 4",
            claim: "black-box optimisation is extremely resource-consuming",
            evidence: format!(
                "{} spent {c:.0} CPU s in all for {} mm on average, the joint-loss MLP {sc:.0} CPU s for {} mm: {:.2}× its CPU time, against more than 2× asked",
                bb.as_str(),
                mm(m),
                mm(sm),
                c / sc.max(1e-9),
            ),
            holds: c > 2.0 * sc,
        });
    }

    // "Reinforcement learning has provided the best performance, but also at a very
    // noticeable cost", among the thesis's three methods.
    let mut ppo_best = 0;
    let mut sets = 0;
    for set in &config.dof_sets {
        let d = set.join(",");
        let Some(p) = row(rows, &d, Learner::Ppo) else {
            continue;
        };
        let others: Vec<f64> = [Learner::SupervisedJoint, Learner::Es, Learner::De]
            .iter()
            .filter_map(|&l| Some(row(rows, &d, l)?.mean_mm))
            .collect();
        if others.is_empty() {
            continue;
        }
        sets += 1;
        ppo_best += usize::from(others.iter().all(|&m| p.mean_mm < m));
    }
    if sets > 0 {
        out.push(Finding {
            source: "Thesis, Chapter 4",
            claim: "reinforcement learning performs best of its three methods",
            evidence: format!("PPO is more accurate than the joint-loss MLP and black-box optimisation on {ppo_best} of {sets} DoF sets"),
            holds: ppo_best * 2 > sets,
        });
    }
    if let (Some(pc), Some(sc)) = (cpu(Learner::Ppo), cpu(Learner::SupervisedJoint)) {
        let steps: u64 = of(Learner::Ppo).map(|r| r.env_steps).sum();
        out.push(Finding {
            source: "Thesis, Chapter 4",
            claim: "reinforcement learning's performance comes at a very noticeable cost",
            evidence: format!(
                "PPO spent {pc:.0} CPU s and {steps} simulated env steps in all, {:.2}× the joint-loss MLP's CPU time, against more than 2× asked",
                pc / sc.max(1e-9),
            ),
            holds: pc > 2.0 * sc,
        });
    }
    let handled = |l: Learner| morph.iter().find(|(m, _)| *m == l).and_then(|(_, n)| *n);
    if config.learners.contains(&Learner::Ppo)
        && config.learners.contains(&Learner::SupervisedJoint)
    {
        let (p, s) = (handled(Learner::Ppo), handled(Learner::SupervisedJoint));
        out.push(Finding {
            source: "Thesis, §3.3.3",
            claim: "PPO handles more DoFs than the supervised MLP",
            evidence: format!(
                "{} against {}",
                p.map_or("none".into(), |n| n.to_string()),
                s.map_or("none".into(), |n| n.to_string()),
            ),
            holds: p.unwrap_or(0) > s.unwrap_or(0),
        });
    }

    // "Methods with a higher sample efficiency would … reduce the resources spent on
    // training": cognition learning (seed 000) against PPO, DoF set by DoF set.
    let mut cheaper = Vec::new();
    for set in &config.dof_sets {
        let d = set.join(",");
        if let (Some(c), Some(p)) = (
            row(rows, &d, Learner::Cognition),
            row(rows, &d, Learner::Ppo),
        ) {
            cheaper.push((set.len(), c, p));
        }
    }
    if !cheaper.is_empty() {
        let wins = cheaper
            .iter()
            .filter(|(_, c, p)| c.mean_mm <= p.mean_mm && c.train_cpu_s < p.train_cpu_s)
            .count();
        out.push(Finding {
            source: "Thesis, Chapter 4",
            claim: "a more sample-efficient method would spend less on training",
            evidence: format!(
                "cognition learning is at least as accurate as PPO for less CPU time on {wins} of {} DoF sets: {}",
                cheaper.len(),
                cheaper
                    .iter()
                    .map(|(n, c, p)| format!(
                        "{n} DoF: {} mm from {} reaches in {} CPU s against {} mm from {} env steps in {}",
                        mm(c.mean_mm), c.reaches, cpu_s(c.train_cpu_s), mm(p.mean_mm), p.env_steps, cpu_s(p.train_cpu_s)
                    ))
                    .collect::<Vec<_>>()
                    .join("; "),
            ),
            holds: wins * 2 > cheaper.len(),
        });
    }
    out
}

/// Each learner's cells as one labelled series of `point(cell)`, in the config's learner
/// order; learners without a cell are left out.
fn per_learner<T>(
    config: &BenchmarkConfig,
    rows: &[CellRow],
    point: impl Fn(&CellRow) -> T,
) -> Vec<(String, Vec<T>)> {
    config
        .learners
        .iter()
        .map(|l| {
            let points: Vec<T> = rows
                .iter()
                .filter(|r| r.learner == l.as_str())
                .map(&point)
                .collect();
            (l.as_str().to_string(), points)
        })
        .filter(|(_, points)| !points.is_empty())
        .collect()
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
    let series = |y: fn(&CellRow) -> f64| -> Vec<Series> {
        per_learner(config, rows, |r| (r.dof_count as f64, y(r)))
            .into_iter()
            .map(|(label, points)| Series { label, points })
            .collect()
    };
    line_plot(
        &run.file("accuracy_vs_dof.svg"),
        "accuracy per learner and DoF count (held-out targets)",
        "enabled DoFs",
        "mean distance (mm)",
        &series(|r| r.mean_mm.max(1e-3)),
        true,
    )?;
    // The Pareto view: a point per cell, tagged with its DoF count; CPU time spans decades.
    let pareto: Vec<ScatterSeries> = per_learner(config, rows, |r| {
        (
            r.train_cpu_s.max(1e-2),
            r.mean_mm.max(1e-3),
            r.dof_count.to_string(),
        )
    })
    .into_iter()
    .map(|(label, points)| ScatterSeries { label, points })
    .collect();
    scatter_plot(
        &run.file("accuracy_vs_cpu.svg"),
        "accuracy against training CPU time (each point a DoF set, tagged with its DoF count)",
        "training CPU s",
        "mean distance (mm)",
        &pareto,
    )?;
    line_plot(
        &run.file("energy_per_reach.svg"),
        "energy of the move to the reached pose (Eq 3.9)",
        "enabled DoFs",
        "energy (J)",
        &series(|r| r.energy_j.max(1e-3)),
        true,
    )?;
    loss_figures(config, run)
}

/// Fig 3.9 and 3.10: the joint-loss learners' train and test loss per epoch, a pair of
/// curves per DoF set, read from their cells' `metrics.csv` (written when those learners
/// are in the grid).
fn loss_figures(config: &BenchmarkConfig, run: &RunDir) -> Result<(), IkLearnError> {
    for (learner, file, title) in [
        (
            Learner::SupervisedJoint,
            "fig3_9_joint_losses.svg",
            "joint loss on the plain dataset D (Fig 3.9)",
        ),
        (
            Learner::SupervisedEfficient,
            "fig3_10_efficient_losses.svg",
            "joint loss on D_efficient (Fig 3.10)",
        ),
    ] {
        let mut series = Vec::new();
        for (d, set) in config.dof_sets.iter().enumerate() {
            let tag = format!("dof{}-{}", d + 1, learner.as_str());
            let metrics = run.path().join(format!("cells/{tag}/run/metrics.csv"));
            if !metrics.is_file() {
                continue;
            }
            let curve: Vec<EpochMetrics> = praxis_report::read_records(&metrics)?;
            let loss = |split: &str, y: fn(&EpochMetrics) -> f64| Series {
                label: format!("{} DoF {split}", set.len()),
                points: curve
                    .iter()
                    .map(|r| ((r.epoch + 1) as f64, y(r).max(1e-9)))
                    .collect(),
            };
            series.push(loss("train", |r| r.train_loss));
            series.push(loss("test", |r| r.test_loss));
        }
        if !series.is_empty() {
            line_plot(
                &run.file(file),
                title,
                "epoch",
                "MSE of normalised joints",
                &series,
                true,
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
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
