//! The efficient dataset, thesis Algorithm 3.1: until the dataset is empty, draw a random
//! remaining sample, gather every remaining sample within ε of it in Cartesian space, keep
//! the one of least energy and remove the whole cluster.
//!
//! Drawing uniformly among the remaining samples is walking a seeded random permutation and
//! skipping removed samples. The ε-neighbours come from a uniform grid of cell size ε (the
//! 27 cells around the drawn sample), so 10⁶ samples take seconds instead of O(n²).

use std::collections::HashMap;
use std::time::Instant;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::{DataError, Dataset, DatasetKind};

/// What Algorithm 3.1 did.
#[derive(Debug, Clone, PartialEq)]
pub struct EfficientReport {
    /// Samples in the input.
    pub input: usize,
    /// Samples kept (one per cluster).
    pub kept: usize,
    /// The largest cluster.
    pub largest_cluster: usize,
    /// Wall time (s).
    pub seconds: f64,
}

impl EfficientReport {
    /// Kept / input.
    pub fn kept_fraction(&self) -> f64 {
        self.kept as f64 / self.input.max(1) as f64
    }
}

type Cell = (i64, i64, i64);

fn cell(c: &[f64; 3], eps: f64) -> Cell {
    (
        (c[0] / eps).floor() as i64,
        (c[1] / eps).floor() as i64,
        (c[2] / eps).floor() as i64,
    )
}

/// Algorithm 3.1 on `data` (which needs an energy column) with cluster radius `epsilon`
/// (m), the draws seeded by `seed`. Returns the efficient dataset, its samples in the order
/// their clusters were drawn.
pub fn efficient(
    data: &Dataset,
    epsilon: f64,
    seed: u64,
) -> Result<(Dataset, EfficientReport), DataError> {
    let started = Instant::now();
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(DataError::Config {
            field: "epsilon",
            why: format!("must be a positive distance in metres, got {epsilon}"),
        });
    }
    data.check()?;
    let energy = data.energy.as_ref().ok_or_else(|| DataError::NoEnergy {
        path: "<input>".into(),
    })?;
    let n = data.len();
    let mut grid: HashMap<Cell, Vec<u32>> = HashMap::new();
    for (i, c) in data.cartesian.iter().enumerate() {
        grid.entry(cell(c, epsilon)).or_default().push(i as u32);
    }
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let mut removed = vec![false; n];
    let mut kept = Vec::new();
    let mut largest = 0;
    let eps2 = epsilon * epsilon;
    for &seed_index in &order {
        if removed[seed_index as usize] {
            continue;
        }
        let c = data.cartesian[seed_index as usize];
        let (cx, cy, cz) = cell(&c, epsilon);
        let mut best = seed_index;
        let mut size = 0;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(members) = grid.get_mut(&(cx + dx, cy + dy, cz + dz)) else {
                        continue;
                    };
                    members.retain(|&j| {
                        let p = data.cartesian[j as usize];
                        let d2 =
                            (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
                        if d2 >= eps2 {
                            return true;
                        }
                        size += 1;
                        removed[j as usize] = true;
                        let (ej, eb) = (energy[j as usize], energy[best as usize]);
                        if ej < eb || (ej == eb && j < best) {
                            best = j;
                        }
                        false
                    });
                }
            }
        }
        largest = largest.max(size);
        kept.push(best as usize);
    }
    let d = data.dof();
    let mut out = Dataset {
        meta: data.meta.clone(),
        cartesian: kept.iter().map(|&i| data.cartesian[i]).collect(),
        joints: kept
            .iter()
            .flat_map(|&i| data.joints[i * d..(i + 1) * d].iter().copied())
            .collect(),
        energy: Some(kept.iter().map(|&i| energy[i]).collect()),
    };
    out.meta.kind = DatasetKind::Efficient;
    out.meta.epsilon = Some(epsilon);
    let report = EfficientReport {
        input: n,
        kept: kept.len(),
        largest_cluster: largest,
        seconds: started.elapsed().as_secs_f64(),
    };
    Ok((out, report))
}
