//! The CSV readers: run records (`metrics.csv`, `episodes.csv` with its torn-tail rule),
//! pitch target files, and the number tables of `robot fk --input` and `env replay
//! --actions` (`read_number_rows`, with the joint-name header rule).
#![no_main]

use libfuzzer_sys::fuzz_target;
use praxis_learn::ppo::{EpisodeRecord, UpdateMetrics};

#[path = "scratch.rs"]
#[allow(dead_code)]
mod scratch;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let path = scratch::file("table.csv", rest);
    match which % 5 {
        0 => {
            let _ = praxis_report::read_records::<UpdateMetrics>(&path);
        }
        1 => {
            let _ = praxis_report::read_records_torn_tail::<EpisodeRecord>(&path);
        }
        2 => {
            let _ = praxis_learn::pitch::read_targets(&path);
        }
        3 => {
            // `robot fk --input --dof SHOULDER,ELBOW`: joint columns, a names header.
            let names = ["panda_joint2".to_string(), "panda_joint4".to_string()];
            let _ = praxis_report::read_number_rows(&path, &names, |c| {
                c == ["SHOULDER", "ELBOW"] || c == ["panda_joint2", "panda_joint4"]
            });
        }
        _ => {
            // `env replay --actions` for a 4-D action space.
            let names: Vec<String> = (0..4).map(|k| format!("act_{k}")).collect();
            if let Ok(rows) = praxis_report::read_number_rows(&path, &names, |_| false) {
                assert!(rows.iter().all(|r| r.values.len() == 4
                    && r.values.iter().all(|v| v.is_finite())));
            }
        }
    }
});
