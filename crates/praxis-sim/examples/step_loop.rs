//! Steps the bundled Panda under position control and prints steps/s, for profiling the
//! physics loop: `cargo run --release -p praxis-sim --example step_loop -- STEPS SUBSTEPS ITERATIONS`
//! (e.g. under `valgrind --tool=callgrind`).
use praxis_robot::bundled;
use praxis_sim::{Scene, SimRobotBuilder, WorldBuilder};
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(2000);
    let substeps: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4);
    let iters: usize = std::env::args()
        .nth(3)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4);
    let mut scene = Scene::new(
        WorldBuilder::new()
            .substeps(substeps)
            .solver_iterations(iters)
            .build()
            .unwrap(),
    );
    let panda = bundled::panda();
    let robot = scene.add_robot(SimRobotBuilder::new(&panda)).unwrap();
    let t = std::time::Instant::now();
    for k in 0..n {
        if k % 100 == 0 {
            let mut q = panda.rest_pose().to_vec();
            q[0] = 0.3 * ((k / 100) as f64).sin();
            scene.robot_mut(robot).unwrap().set_targets(&q).unwrap();
        }
        scene.step().unwrap();
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{} steps/s ({:.1} us per substep)",
        n as f64 / dt,
        1e6 * dt / (n * substeps) as f64
    );
}
