//! `praxis`: the command line over the praxis libraries. Each command is a thin call
//! into a library crate; this binary only parses arguments, prints and maps errors to
//! exit codes (0 success, 1 a solver ran but found no solution, 2 bad input).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commands;

/// praxis: simulated robots that learn motor skills.
#[derive(Debug, Parser)]
#[command(name = "praxis", version, about, long_about = None)]
struct Cli {
    /// Folders that hold ROS packages, searched for `package://PKG/…` meshes after the
    /// URDF's own folder and those above it (repeatable; also `PRAXIS_PACKAGE_PATH`,
    /// colon-separated).
    #[arg(long, global = true, value_name = "DIR")]
    package_path: Vec<std::path::PathBuf>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Robot models: show joints, forward/inverse kinematics, collision checks.
    #[command(subcommand)]
    Robot(commands::robot::RobotCommand),
    /// Environments: list, run episodes, benchmark.
    #[command(subcommand)]
    Env(commands::env::EnvCommand),
    /// The pitching game (seed 000): cognition learning with a DBN and PSO. Without a
    /// subcommand, runs the whole experiment on the bundled defaults.
    #[command(args_conflicts_with_subcommands = true)]
    Pitch {
        /// What to do (default: the whole experiment).
        #[command(subcommand)]
        command: Option<commands::pitch::PitchCommand>,
        /// Settings of the whole experiment when no subcommand is given.
        #[command(flatten)]
        args: Box<commands::pitch::TrainArgs>,
    },
    /// IK datasets (thesis §3.1.4): the parallel generator, the efficient dataset.
    #[command(subcommand)]
    Dataset(commands::dataset::DatasetCommand),
    /// Supervised inverse kinematics (thesis §3.1): train, evaluate, solve.
    #[command(subcommand)]
    Ik(commands::ik::IkCommand),
    /// Reinforcement learning (thesis §3.3): PPO train and eval.
    #[command(subcommand)]
    Rl(commands::rl::RlCommand),
    /// Black-box optimisation of the IK network's weights (thesis Algorithm 3.2).
    #[command(subcommand)]
    Blackbox(commands::blackbox::BlackboxCommand),
    /// Throughput measurements (compared with peers by the scripts in scripts/).
    #[command(subcommand)]
    Bench(commands::bench::BenchCommand),
    /// The thesis's comparison: every learner per DoF set on the same held-out targets —
    /// accuracy, resource efficiency, morphology — with cognition learning among them.
    Benchmark(commands::benchmark::BenchmarkArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The environment is read here, at the edge; the libraries take the loader.
    commands::set_robot_loader(
        praxis_robot::RobotLoader::new()
            .with_package_paths(cli.package_path.iter().cloned())
            .with_path_list(std::env::var_os(praxis_robot::PACKAGE_PATH_VAR).as_deref()),
    );
    commands::install_interrupt_handler();
    let result = match cli.command {
        Some(Command::Robot(cmd)) => commands::robot::run(cmd),
        Some(Command::Bench(cmd)) => commands::bench::run(cmd),
        Some(Command::Benchmark(a)) => commands::benchmark::run(a),
        Some(Command::Env(cmd)) => commands::env::run(cmd),
        Some(Command::Blackbox(cmd)) => commands::blackbox::run(cmd),
        Some(Command::Dataset(cmd)) => commands::dataset::run(cmd),
        Some(Command::Ik(cmd)) => commands::ik::run(cmd),
        Some(Command::Rl(cmd)) => commands::rl::run(cmd),
        Some(Command::Pitch { command, args }) => commands::pitch::run(command, *args),
        // The main job on bundled defaults: the pitching experiment of seed 000.
        None => commands::pitch::run(None, Default::default()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A closed stdout (`praxis robot fk … | head`) ends the command quietly.
        Err(err) if is_broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {}", message(&err));
            ExitCode::from(commands::exit_code(&err))
        }
    }
}

/// The error and its causes, `a: b: c`, each cause once: library errors already name their
/// source in their message (`path: File exists`), so a cause the message holds is skipped.
fn message(err: &anyhow::Error) -> String {
    let mut msg = err.to_string();
    for cause in err.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg = format!("{msg}: {c}");
        }
    }
    msg
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
