//! The thesis's findings (§3.1.5 and the conclusion of Chapter 4) as typed checks on a
//! benchmark's numbers.

use super::report::{cpu_s, mm, row};
use super::{BenchmarkConfig, CellRow, Learner};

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
pub(super) fn thesis_checks(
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
