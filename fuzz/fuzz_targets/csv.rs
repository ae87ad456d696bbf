//! The CSV readers: run records (`metrics.csv`, `episodes.csv` with its torn-tail rule) and
//! pitch target files.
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
    match which % 3 {
        0 => {
            let _ = praxis_report::read_records::<UpdateMetrics>(&path);
        }
        1 => {
            let _ = praxis_report::read_records_torn_tail::<EpisodeRecord>(&path);
        }
        _ => {
            let _ = praxis_learn::pitch::read_targets(&path);
        }
    }
});
