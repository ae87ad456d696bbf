//! The Rerun recorder: results pass through unchanged, a recording is written, a missing
//! viewer is an error at once. (Reading recordings back is Rerun's Python SDK's job:
//! python/tests/test_viewer.py, on recordings of this crate through `praxis … --rrd`.)
#![cfg(feature = "rerun")]

use praxis_env::{Env, ResetOptions, make};
use praxis_viewer::{RerunRecorder, SceneLog, Sink, ViewerError};

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn recording_passes_results_through_and_writes_the_file() {
    for id in [
        "PandaPush-v3",
        "Pitch-v0",
        "PointReach-v0",
        "PandaTargetEnv-v0",
    ] {
        let path = temp(&format!("{id}.rrd"));
        let rec = praxis_viewer::open(&Sink::File(path.clone()), id).unwrap();
        let mut logged = RerunRecorder::new(make(id, &[]).unwrap(), SceneLog::new(rec).unwrap());
        let mut plain = make(id, &[]).unwrap();
        let a = plain.reset(Some(5), &ResetOptions::default()).unwrap();
        let b = logged.reset(Some(5), &ResetOptions::default()).unwrap();
        assert_eq!(a, b, "{id}");
        plain.action_space_mut().seed(1);
        for _ in 0..5 {
            let action = plain.action_space_mut().sample();
            let (x, y) = (plain.step(&action).unwrap(), logged.step(&action).unwrap());
            assert_eq!((x.obs, x.reward, x.info), (y.obs, y.reward, y.info), "{id}");
            if y.terminated || y.truncated {
                break;
            }
        }
        assert!(logged.steps() >= 1);
        logged.finish().unwrap();
        logged.close();
        let bytes = std::fs::metadata(&path).unwrap().len();
        assert!(bytes > 1000, "{id}: {bytes} bytes");
    }
}

#[test]
fn a_missing_folder_and_a_missing_viewer_are_errors_at_once() {
    let e = praxis_viewer::open(&Sink::File("/no/such/folder/x.rrd".into()), "x").unwrap_err();
    assert!(e.to_string().contains("/no/such/folder"), "{e}");
    // Where nothing listens on Rerun's port and no `rerun` is on PATH (as in CI).
    let on_path = std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("rerun").is_file()));
    if on_path || std::net::TcpStream::connect("127.0.0.1:9876").is_ok() {
        eprintln!("skipped the missing-viewer check: a Rerun viewer is reachable here");
        return;
    }
    let start = std::time::Instant::now();
    match praxis_viewer::open(&Sink::Viewer, "x") {
        Err(ViewerError::NoViewer { why }) => assert!(!why.is_empty()),
        other => panic!("expected NoViewer, got {:?}", other.map(|_| ())),
    }
    assert!(start.elapsed().as_secs() < 10);
}
