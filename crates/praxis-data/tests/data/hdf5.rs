use praxis_data::{DataError, Dataset, DatasetMeta};

use crate::scratch;

fn sample() -> Dataset {
    let mut meta = DatasetMeta::new(
        "panda",
        &["SHOULDER".into(), "ELBOW".into()],
        "panda_grasptarget",
        7,
    );
    meta.drawn = 5;
    meta.pruned_floor = 1;
    meta.energy_definition = Some("test".into());
    Dataset {
        meta,
        cartesian: vec![
            [0.1, 0.2, 0.3],
            [0.4, -0.5, 0.6],
            [1.0, 2.0, 3.0],
            [-1.0, 0.0, 0.5],
        ],
        joints: vec![0.1, -0.2, 0.3, -0.4, 0.5, -0.6, 0.7, -0.8],
        energy: Some(vec![1.0, 2.0, 3.0, 4.0]),
    }
}

#[test]
fn round_trip_keeps_every_value_and_attribute() {
    let dir = scratch("roundtrip");
    let path = dir.join("d.h5");
    let d = sample();
    d.write(&path).unwrap();
    assert!(!dir.join("d.h5.partial").exists());
    let back = Dataset::read(&path).unwrap();
    assert_eq!(back, d);
    // Large enough to span several HDF5 chunks.
    let mut big = sample();
    big.energy = None;
    let n = 20_000;
    big.cartesian = (0..n).map(|i| [i as f64, -(i as f64), 0.5]).collect();
    big.joints = (0..2 * n).map(|i| i as f64 * 1e-3).collect();
    big.write(&path).unwrap();
    assert_eq!(Dataset::read(&path).unwrap(), big);
}

#[test]
fn h5py_reads_the_layout_when_python_has_it() {
    // The interpreter: $PRAXIS_PYTHON (CI points it at its virtualenv with h5py), else
    // python3. Under CI (`CI` set) a missing h5py fails the test instead of skipping it.
    let python = std::env::var("PRAXIS_PYTHON").unwrap_or_else(|_| "python3".into());
    let probe = std::process::Command::new(&python)
        .args(["-c", "import h5py"])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but {python} cannot import h5py"
        );
        eprintln!("h5py not installed for {python}: skipped (set PRAXIS_PYTHON to one with it)");
        return;
    }
    let dir = scratch("h5py");
    let path = dir.join("d.h5");
    sample().write(&path).unwrap();
    let script = "import sys, h5py\n\
f = h5py.File(sys.argv[1], 'r')\n\
assert f['cartesian'].shape == (4, 3), f['cartesian'].shape\n\
assert f['joints'].shape == (4, 2)\n\
assert list(f.attrs['dof_names']) == ['SHOULDER', 'ELBOW'], f.attrs['dof_names']\n\
assert f.attrs['robot'] == 'panda' and int(f.attrs['seed']) == 7\n\
print(float(f['cartesian'][1, 1]), float(f['energy'][3]))\n";
    let out = std::process::Command::new(&python)
        .args(["-c", script])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "-0.5 4.0");
}

/// A file that cannot be written is reported as a failed write of the file being written,
/// not as an unreadable dataset; nothing is left under the final name.
#[test]
fn a_failed_write_is_a_write_error() {
    let dir = scratch("failed-write");
    let out = dir.join("blocked.h5");
    // Its partial name taken by a folder: the HDF5 layer cannot create the file.
    std::fs::create_dir_all(praxis_data::partial_path(&out)).unwrap();
    let e = sample().write(&out).unwrap_err();
    assert!(matches!(e, DataError::Hdf5Write { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("blocked.h5.partial: could not write the HDF5 file"),
        "{msg}"
    );
    assert!(!msg.contains("readable"), "{msg}");
    assert!(!out.exists());
}

#[test]
fn missing_truncated_and_foreign_files_are_clear_errors() {
    let dir = scratch("corrupt");
    let missing = Dataset::read(&dir.join("nope.h5")).unwrap_err();
    assert!(matches!(missing, DataError::Io { .. }), "{missing}");
    assert!(missing.to_string().contains("nope.h5"));

    let garbage = dir.join("garbage.h5");
    std::fs::write(&garbage, b"this is not an HDF5 file at all, just text").unwrap();
    let e = Dataset::read(&garbage).unwrap_err();
    assert!(matches!(e, DataError::Hdf5 { .. }), "{e}");

    let good = dir.join("good.h5");
    sample().write(&good).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let truncated = dir.join("truncated.h5");
    std::fs::write(&truncated, &bytes[..bytes.len() / 3]).unwrap();
    let e = Dataset::read(&truncated).unwrap_err();
    assert!(
        matches!(e, DataError::Hdf5 { .. } | DataError::Missing { .. }),
        "{e}"
    );
}

#[test]
fn a_file_without_joints_or_with_nan_names_what_is_wrong() {
    let dir = scratch("layout");
    let path = dir.join("nojoints.h5");
    let f = rust_hdf5::H5File::create(&path).unwrap();
    let ds = f
        .new_dataset::<f64>()
        .shape([2usize, 3])
        .create("cartesian")
        .unwrap();
    ds.write_raw(&[0.0f64; 6]).unwrap();
    f.close().unwrap();
    let e = Dataset::read(&path).unwrap_err();
    assert!(
        matches!(&e, DataError::Missing { name, .. } if name == "joints"),
        "{e}"
    );

    let mut bad = sample();
    bad.cartesian[2][1] = f64::NAN;
    let nan = dir.join("nan.h5");
    bad.write(&nan).unwrap();
    let e = Dataset::read(&nan).unwrap_err();
    assert!(matches!(&e, DataError::NotFinite { row: 2, .. }), "{e}");
}

#[test]
fn mismatched_columns_are_refused_before_writing() {
    let dir = scratch("mismatch");
    let mut d = sample();
    d.joints.pop();
    assert!(matches!(
        d.write(&dir.join("x.h5")),
        Err(DataError::Shape { .. })
    ));
    assert!(!dir.join("x.h5").exists() && !dir.join("x.h5.partial").exists());
}

/// A writer that never finishes (an error or a panic mid-run) leaves neither the file nor
/// its partial version behind; one that finishes leaves only the file.
#[test]
fn an_unfinished_writer_leaves_no_file_that_looks_complete() {
    let dir = scratch("unfinished");
    let path = dir.join("u.h5");
    let d = sample();
    {
        let mut w = praxis_data::DatasetWriter::create(&path, &d.meta, true).unwrap();
        w.append(&d.cartesian, &d.joints, d.energy.as_deref())
            .unwrap();
        assert!(dir.join("u.h5.partial").exists() && !path.exists());
    }
    assert!(!path.exists() && !dir.join("u.h5.partial").exists());
    let mut w = praxis_data::DatasetWriter::create(&path, &d.meta, true).unwrap();
    w.append(&d.cartesian, &d.joints, d.energy.as_deref())
        .unwrap();
    assert_eq!(w.rows(), 4);
    w.finish(&d.meta).unwrap();
    assert!(path.exists() && !dir.join("u.h5.partial").exists());
    assert_eq!(Dataset::read(&path).unwrap(), d);
}
