//! The CLI as a whole: progress off a terminal, OS errors, output checks before work, small
//! paper cuts.

mod common;

use common::*;

/// CLI papercuts: exponent-form negative numbers as values, `robot show --robot`, list
/// flags given space-separated, `fk --input`'s header rule and separators.
#[test]
fn papercuts_negative_exponents_robot_flag_lists_and_csv_headers() {
    let o = praxis(&["robot", "ik", "--target", "-6.8e-12", "0.3", "0.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = praxis(&["robot", "show", "--robot", "panda"]);
    assert!(
        o.status.success() && stdout(&o).contains("panda (bundled)"),
        "{}",
        stderr(&o)
    );
    let o = praxis(&["ik", "train", "--help"]);
    assert!(stdout(&o).contains("[default: 256,128]"), "{}", stdout(&o));
    let o = praxis(&[
        "ik",
        "train",
        "--data",
        "/nonexistent.h5",
        "--out",
        "/tmp/x",
        "--hidden",
        "32",
        "16",
    ]);
    assert!(
        !stderr(&o).contains("unexpected argument"),
        "{}",
        stderr(&o)
    );
    // A header naming the joints (names or aliases) is a header;
    // a header alone, or rows separated by ';', are refused.
    let csv = temp_file("named.csv", "SHOULDER,ELBOW\n0.1,0.2\n");
    let o = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER,ELBOW",
        "--input",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 1, "{}", stdout(&o));
    let csv = temp_file("semicolons.csv", "0;0;0;0;0;0;0;0;0\n");
    let o = praxis(&["robot", "fk", "--input", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("semicolons.csv:1") && stderr(&o).contains("comma-separated"),
        "{}",
        stderr(&o)
    );
    let csv = temp_file("header_only.csv", "panda_joint2,panda_joint4\n");
    let o = praxis(&[
        "robot",
        "fk",
        "--dof",
        "SHOULDER,ELBOW",
        "--input",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no rows of"), "{}", stderr(&o));
    let o = praxis(&["ik", "solve", "--model", "/nonexistent"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// Off a terminal (here: a pipe) long work reports in plain lines instead of a bar: at
/// least the final state, with the count and the unit.
#[test]
fn progress_off_a_terminal_is_plain_lines() {
    let out = std::env::temp_dir().join(format!("praxis-cli-progress-{}.h5", std::process::id()));
    let _ = std::fs::remove_file(&out);
    let o = praxis(&[
        "dataset",
        "generate",
        "--dof",
        "SHOULDER",
        "--samples",
        "3000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("3000/3000 samples") && err.contains("(done)"),
        "{err}"
    );
    assert!(!err.contains('\u{1b}'), "no terminal escapes: {err:?}");
    let _ = std::fs::remove_file(&out);
}

/// An OS error is printed once, not once per level of the error chain.
#[test]
fn os_errors_are_printed_once() {
    let file = temp_file("not-a-folder", "x");
    let o = praxis(&[
        "blackbox",
        "train",
        "--episodes",
        "1",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.matches("os error").count(), 1, "{err}");
    assert!(err.contains("not-a-folder"), "{err}");
}

/// A benchmark's `--out` is checked before the measurement, not after it.
#[test]
fn bench_out_is_checked_first() {
    let file = temp_file("plain-file", "x");
    let bad = file.join("figures.json");
    for args in [
        vec![
            "env",
            "bench",
            "--steps",
            "100000000",
            "--out",
            bad.to_str().unwrap(),
        ],
        vec![
            "bench",
            "kinematics",
            "--samples",
            "100000000",
            "--out",
            bad.to_str().unwrap(),
        ],
    ] {
        let t = std::time::Instant::now();
        let o = praxis(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
        assert!(
            t.elapsed().as_secs() < 30,
            "{args:?} measured before failing"
        );
    }
}
