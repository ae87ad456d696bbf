use praxis_env::tasks::pitch::*;
fn main() {
    let mut cfg = PitchWorldConfig::default();
    cfg.noise_angle = 0.0;
    cfg.noise_velocity = 0.0;
    let mut w = PitchWorld::new(cfg).unwrap();
    let t = std::time::Instant::now();
    let mut n = 0;
    for v in [0.2, 0.35, 0.5, 0.65, 0.8] {
        for rel in [0.2, 0.5, 0.8] {
            let o = w.pitch_normalized(&[v, 0.5, rel, 0.5]).unwrap();
            n += 1;
            println!(
                "v={v} rel={rel}: rp={:?} rv={:?} sq=({:.3},{:.3}) on={} board={:?} t={:.3} land={:?}",
                o.release_point.map(|x| (x * 1000.0).round() / 1000.0),
                o.release_velocity.map(|x| (x * 100.0).round() / 100.0),
                o.square[0],
                o.square[1],
                o.on_square,
                o.board,
                o.flight_time,
                o.landing.map(|l| l.map(|x| (x * 100.0).round() / 100.0))
            );
        }
    }
    println!(
        "{:.2} ms/pitch",
        t.elapsed().as_secs_f64() * 1000.0 / n as f64
    );
    for ws in [0.0, 0.25, 0.75, 1.0] {
        let o = w.pitch_normalized(&[0.5, ws, 0.5, 0.5]).unwrap();
        println!(
            "waist {ws}: sq=({:.3},{:.3}) w={:.2}deg",
            o.square[0],
            o.square[1],
            o.waist_angle.to_degrees()
        );
    }
}
