//! `praxis robot …`: inspect robot models, forward and inverse kinematics, collision checks.

use std::io::{BufWriter, Write};
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Subcommand};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use praxis_robot::{
    CollisionChecker, DofMask, IkSolverBuilder, IkTarget, KinematicTree, LinkId, RobotModel,
    bundled,
};

use super::Negative;

/// Robot subcommands.
#[derive(Debug, Subcommand)]
pub enum RobotCommand {
    /// Print the joint table (limits, aliases, rest pose) of a robot.
    Show(ShowArgs),
    /// Forward kinematics: the world position of a link for joint vectors.
    Fk(FkArgs),
    /// Inverse kinematics (damped least squares with random restarts) for a target position.
    Ik(IkArgs),
    /// Check a pose for self-collision and floor penetration (exit code 1 when it collides).
    Check(CheckArgs),
    /// A tour of the robot layer on bundled defaults: joint table, FK, IK and collision statistics.
    Demo(DemoArgs),
}

/// Which robot.
#[derive(Debug, Clone, Args)]
pub struct RobotSelect {
    /// A bundled robot (`panda`) or a URDF file.
    #[arg(long, default_value = "panda", value_name = "NAME|FILE.urdf")]
    pub robot: String,
}

/// Arguments of `robot show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// A bundled robot (`panda`) or a URDF file.
    #[arg(value_name = "NAME|FILE.urdf")]
    pub robot: Option<String>,
    /// The same, as every other robot command takes it.
    #[arg(
        long = "robot",
        value_name = "NAME|FILE.urdf",
        conflicts_with = "robot"
    )]
    pub robot_flag: Option<String>,
}

impl ShowArgs {
    /// The robot named positionally or by `--robot` (default: the bundled Panda).
    fn spec(&self) -> &str {
        self.robot
            .as_deref()
            .or(self.robot_flag.as_deref())
            .unwrap_or("panda")
    }
}

/// Joint-vector input shared by `fk` and `check`.
#[derive(Debug, Clone, Args)]
pub struct JointsArg {
    /// Comma-separated joint values (rad, m) in `robot show` order, or `rest`. With `--dof`,
    /// one value per enabled joint; the others stay at the rest pose.
    #[arg(long, allow_hyphen_values = true, value_name = "Q1,Q2,…|rest")]
    pub joints: Option<String>,
    /// Enabled joints (URDF names or aliases such as SHOULDER,ELBOW); default all.
    #[arg(long, value_delimiter = ',', num_args = 1.., value_name = "JOINT,…")]
    pub dof: Option<Vec<String>>,
}

/// Arguments of `robot fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    #[command(flatten)]
    pub robot: RobotSelect,
    #[command(flatten)]
    pub joints: JointsArg,
    /// A CSV file with one joint vector per row (an optional header row is skipped); prints
    /// one `x,y,z` row per input row.
    #[arg(long, conflicts_with = "joints", value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
    /// The link whose frame origin is reported (default: the robot's end effector).
    #[arg(long, value_name = "NAME")]
    pub link: Option<String>,
    /// Also print the orientation quaternion (qx,qy,qz,qw).
    #[arg(long)]
    pub pose: bool,
}

/// Arguments of `robot ik`.
#[derive(Debug, Args)]
pub struct IkArgs {
    #[command(flatten)]
    pub robot: RobotSelect,
    /// Target position x y z (m, world frame).
    #[arg(long, num_args = 3, allow_hyphen_values = true, value_names = ["X", "Y", "Z"], required = true)]
    pub target: Vec<f64>,
    /// Also reach this orientation, as roll pitch yaw (rad, URDF convention): a full-pose solve.
    #[arg(long, num_args = 3, allow_hyphen_values = true, value_names = ["R", "P", "Y"])]
    pub rpy: Option<Vec<f64>>,
    /// The link to place (default: the robot's end effector).
    #[arg(long, value_name = "NAME")]
    pub link: Option<String>,
    /// Joints IK may move (names or aliases); default all.
    #[arg(long, value_delimiter = ',', num_args = 1.., value_name = "JOINT,…")]
    pub dof: Option<Vec<String>>,
    /// Seed of the random restarts.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Random restarts after the attempt from the rest pose.
    #[arg(long, default_value_t = 50)]
    pub restarts: usize,
    /// Position tolerance (m).
    #[arg(long, default_value_t = 1e-4)]
    pub tolerance: f64,
}

/// Arguments of `robot check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub robot: RobotSelect,
    #[command(flatten)]
    pub joints: JointsArg,
}

/// Arguments of `robot demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Number of random reachable targets for the IK and collision statistics.
    #[arg(long, default_value_t = 1000)]
    pub targets: usize,
    /// Seed of the random poses.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

impl Default for DemoArgs {
    fn default() -> Self {
        DemoArgs {
            targets: 1000,
            seed: 0,
        }
    }
}

/// Run a robot subcommand.
pub fn run(cmd: RobotCommand) -> Result<()> {
    match cmd {
        RobotCommand::Show(a) => show(&a),
        RobotCommand::Fk(a) => fk(&a),
        RobotCommand::Ik(a) => ik(&a),
        RobotCommand::Check(a) => check(&a),
        RobotCommand::Demo(a) => demo(&a),
    }
}

/// Load a bundled robot by name or a URDF file.
pub fn load_robot(spec: &str) -> Result<RobotModel> {
    let (model, warnings) = super::robot_loader().load_with_warnings(spec)?;
    for w in warnings {
        eprintln!("{w}");
    }
    Ok(model)
}

fn dof_mask(model: &RobotModel, dof: &Option<Vec<String>>) -> Result<DofMask> {
    Ok(match dof {
        Some(names) => DofMask::from_names(model, names).context("--dof")?,
        None => DofMask::all(model),
    })
}

/// Parse `--joints` into a full joint vector.
fn parse_joints(model: &RobotModel, arg: &JointsArg) -> Result<Vec<f64>> {
    let mask = dof_mask(model, &arg.dof)?;
    let text = arg
        .joints
        .as_deref()
        .ok_or_else(|| anyhow!("--joints is required (comma-separated values, or `rest`)"))?;
    if text.trim() == "rest" {
        return Ok(model.rest_pose().to_vec());
    }
    let reduced = parse_row(model, &mask, text).context("--joints")?;
    let mut full = vec![0.0; model.dof()];
    mask.expand(&reduced, model.rest_pose(), &mut full)?;
    model.check_joint_vector(&full, false)?;
    Ok(full)
}

/// Parse one comma-separated row of joint values for the enabled joints of `mask`.
fn parse_row(model: &RobotModel, mask: &DofMask, text: &str) -> Result<Vec<f64>> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != mask.count() {
        bail!(
            "expected {} joint values ({}), got {}",
            mask.count(),
            mask.indices()
                .iter()
                .map(|&i| model.actuated_joint(i).name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            fields.len()
        );
    }
    fields
        .iter()
        .zip(mask.indices())
        .enumerate()
        .map(|(k, (f, &i))| {
            let v: f64 = f.parse().map_err(|_| {
                anyhow!(
                    "value {} ('{}'): '{f}' is not a number",
                    k + 1,
                    model.actuated_joint(i).name
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "value {} ('{}') is not finite: {f}",
                    k + 1,
                    model.actuated_joint(i).name
                );
            }
            Ok(v)
        })
        .collect()
}

fn link_or_default(model: &RobotModel, link: &Option<String>) -> Result<LinkId> {
    Ok(match link {
        Some(name) => model.link_id(name).context("--link")?,
        None => model.end_effector(),
    })
}

/// Nine decimals (nm), without a sign on values that round to zero.
fn fmt_coord(v: f64) -> String {
    if v.abs() < 5e-10 {
        "0.000000000".into()
    } else {
        format!("{v:.9}")
    }
}

fn fmt_limit(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else if v > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

fn print_table(model: &RobotModel, source: &str, out: &mut impl Write) -> Result<()> {
    writeln!(
        out,
        "robot: {} ({source})\nlinks: {}  joints: {}  actuated DoF: {}  end effector: {}",
        model.name(),
        model.links().len(),
        model.joints().len(),
        model.dof(),
        model.link(model.end_effector()).name
    )?;
    writeln!(
        out,
        "{:>2}  {:<22} {:<16} {:<10} {:>8} {:>8} {:>9} {:>7} {:>8}",
        "#", "joint", "alias", "type", "lower", "upper", "velocity", "effort", "rest"
    )?;
    for i in 0..model.dof() {
        let j = model.actuated_joint(i);
        let l = j.limits.unwrap_or(praxis_robot::JointLimits {
            lower: 0.0,
            upper: 0.0,
            velocity: 0.0,
            effort: 0.0,
        });
        writeln!(
            out,
            "{:>2}  {:<22} {:<16} {:<10} {:>8} {:>8} {:>9} {:>7} {:>8.4}",
            i,
            j.name,
            j.alias.as_deref().unwrap_or("-"),
            j.kind.as_str(),
            fmt_limit(l.lower),
            fmt_limit(l.upper),
            fmt_limit(l.velocity),
            fmt_limit(l.effort),
            model.rest_pose()[i]
        )?;
    }
    writeln!(
        out,
        "units: rad, rad/s, N·m for revolute joints; m, m/s, N for prismatic joints"
    )?;
    for j in model.joints() {
        if let Some(m) = j.mimic {
            writeln!(
                out,
                "mimic: {} = {} × {} + {}",
                j.name,
                m.multiplier,
                model.joint(m.joint).name,
                m.offset
            )?;
        }
    }
    if !model.allowed_contacts().is_empty() {
        let pairs: Vec<String> = model
            .allowed_contacts()
            .iter()
            .map(|(a, b)| format!("{}/{}", model.link(*a).name, model.link(*b).name))
            .collect();
        writeln!(out, "allowed contacts: {}", pairs.join(", "))?;
    }
    Ok(())
}

fn source_label(spec: &str) -> &'static str {
    if bundled::by_name(spec).is_some() {
        "bundled"
    } else {
        "URDF file"
    }
}

fn show(a: &ShowArgs) -> Result<()> {
    let model = load_robot(a.spec())?;
    let mut out = std::io::stdout().lock();
    print_table(&model, source_label(a.spec()), &mut out)
}

fn fk(a: &FkArgs) -> Result<()> {
    let model = load_robot(&a.robot.robot)?;
    let link = link_or_default(&model, &a.link)?;
    let kin = KinematicTree::new(&model);
    let mut frames = kin.frames_buffer();
    let mut out = BufWriter::new(std::io::stdout().lock());
    let mut emit = |q: &[f64], out: &mut BufWriter<_>| -> Result<()> {
        let f = kin.forward_link(q, link, &mut frames)?;
        let t = f.translation;
        let mut fields = vec![t.x, t.y, t.z];
        if a.pose {
            let r = f.quaternion();
            fields.extend([r.i, r.j, r.k, r.w]);
        }
        let text: Vec<String> = fields.into_iter().map(fmt_coord).collect();
        writeln!(out, "{}", text.join(","))?;
        Ok(())
    };
    match &a.input {
        None => {
            let q = parse_joints(&model, &a.joints)?;
            emit(&q, &mut out)?;
        }
        Some(path) => {
            let mask = dof_mask(&model, &a.joints.dof)?;
            // The enabled joints' names are the columns; a first row of their names or
            // aliases is a header too.
            let names: Vec<String> = mask
                .indices()
                .iter()
                .map(|&i| model.actuated_joint(i).name.clone())
                .collect();
            let names_joints = |cells: &[&str]| {
                cells.len() == mask.count()
                    && cells.iter().zip(mask.indices()).all(|(c, &i)| {
                        let j = model.actuated_joint(i);
                        *c == j.name || j.alias.as_deref() == Some(*c)
                    })
            };
            let rows = praxis_report::read_number_rows(path, &names, names_joints)?;
            let mut full = vec![0.0; model.dof()];
            for row in rows {
                mask.expand(&row.values, model.rest_pose(), &mut full)?;
                emit(&full, &mut out)?;
            }
        }
    }
    out.flush()?;
    Ok(())
}

fn ik(a: &IkArgs) -> Result<()> {
    let model = load_robot(&a.robot.robot)?;
    let link = link_or_default(&model, &a.link)?;
    let mask = dof_mask(&model, &a.dof)?;
    if !(a.tolerance.is_finite() && a.tolerance > 0.0) {
        bail!("--tolerance must be a positive number, got {}", a.tolerance);
    }
    let p = Vector3::new(a.target[0], a.target[1], a.target[2]);
    let target = match &a.rpy {
        Some(rpy) => IkTarget::Pose(Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        )),
        None => IkTarget::Position(p),
    };
    let mut solver = IkSolverBuilder::new(&model)
        .link(link)
        .dof_mask(mask)
        .seed(a.seed)
        .restarts(a.restarts)
        .position_tolerance(a.tolerance)
        .build();
    let sol = solver.solve(&target)?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "converged: position error {:.2e} m, orientation error {:.2e} rad, {} iterations, {} restarts",
        sol.position_error, sol.orientation_error, sol.iterations, sol.restarts
    )?;
    for (i, v) in sol.q.iter().enumerate() {
        let j = model.actuated_joint(i);
        writeln!(
            out,
            "  {:<22} {:<16} {:>10.6}",
            j.name,
            j.alias.as_deref().unwrap_or(""),
            v
        )?;
    }
    let list: Vec<String> = sol.q.iter().map(|v| format!("{v:.6}")).collect();
    writeln!(out, "joints: {}", list.join(","))?;
    let checker = CollisionChecker::new(&model)?;
    let report = checker.check(&sol.q)?;
    if !report.is_free() {
        let c: Vec<String> = report.contacts.iter().map(|c| c.describe(&model)).collect();
        writeln!(out, "warning: the solution collides: {}", c.join("; "))?;
    }
    Ok(())
}

fn check(a: &CheckArgs) -> Result<()> {
    let model = load_robot(&a.robot.robot)?;
    let q = parse_joints(&model, &a.joints)?;
    let checker = CollisionChecker::new(&model)?;
    let report = checker.check(&q)?;
    let mut out = std::io::stdout().lock();
    if report.is_free() {
        writeln!(out, "free")?;
        return Ok(());
    }
    for c in &report.contacts {
        match c {
            praxis_robot::Contact::SelfCollision { .. } => {
                writeln!(out, "self-collision: {}", c.describe(&model))?
            }
            praxis_robot::Contact::Floor { .. } => writeln!(out, "floor: {}", c.describe(&model))?,
        }
    }
    Err(Negative(format!(
        "the pose collides ({} contacts)",
        report.contacts.len()
    ))
    .into())
}

fn demo(a: &DemoArgs) -> Result<()> {
    let model = bundled::panda();
    let mut out = std::io::stdout().lock();
    print_table(&model, "bundled", &mut out)?;
    let s = praxis_robot::survey::survey_poses(&model, &bundled::PANDA_ARM, a.targets, a.seed)?;
    let [x, y, z] = s.rest_tip;
    let ee = &model.link(model.end_effector()).name;
    writeln!(out, "\nrest pose: {ee} at ({x:.4}, {y:.4}, {z:.4}) m")?;
    let rest = if s.rest_free { "free" } else { "COLLIDES" };
    writeln!(out, "rest pose collision check: {rest}")?;
    let pct = |k: usize| 100.0 * k as f64 / s.poses.max(1) as f64;
    writeln!(
        out,
        "{} random arm poses (seed {}): {:.1}% collision-free, {:.1}% below the floor, {:.1}% self-colliding",
        s.poses,
        a.seed,
        pct(s.free),
        pct(s.floor),
        pct(s.self_colliding)
    )?;
    writeln!(
        out,
        "position IK to their grasp-target positions: {}/{} solved ({:.2}%), {:.1} iterations and {:.3} ms per solve, worst error {:.2e} m",
        s.ik_solved,
        s.poses,
        pct(s.ik_solved),
        s.ik_iterations,
        s.ik_ms,
        s.ik_worst_error
    )?;
    Ok(())
}
