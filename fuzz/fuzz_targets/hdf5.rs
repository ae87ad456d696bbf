//! The HDF5 dataset reader (`Dataset::read`: files from praxis, h5py or anything else).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "scratch.rs"]
#[allow(dead_code)]
mod scratch;

fuzz_target!(|data: &[u8]| {
    let path = scratch::file("dataset.h5", data);
    let _ = praxis_data::Dataset::read(&path);
});
