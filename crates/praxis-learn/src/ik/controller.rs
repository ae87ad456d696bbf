use std::path::Path;

use praxis_nn::{Activation, Mlp, Workspace};
use praxis_robot::{DofMask, RobotModel};

use super::IkLearnError;

/// The box of thesis Eq 2.4 the targets come from; the network's inputs are normalised by
/// it to [−1, 1].
pub use praxis_robot::{TARGET_HIGH, TARGET_LOW};

/// How the network's outputs become joint values (`mid`, `half`: centre and half range of
/// each enabled joint's limits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutputMap {
    /// `q = mid + half · tanh(y)`: always within the limits (the black-box controller).
    #[default]
    Tanh,
    /// `q = clamp(mid + half · y)`: the thesis's linear output layer with the joints
    /// normalised to [−1, 1] (the supervised controller).
    Linear,
}

impl OutputMap {
    /// The name in `controller.txt`.
    pub fn as_str(self) -> &'static str {
        match self {
            OutputMap::Tanh => "tanh",
            OutputMap::Linear => "linear",
        }
    }

    /// The normalised joint value (in [−1, 1]) of an output, and its derivative.
    pub fn apply(self, y: f64) -> (f64, f64) {
        match self {
            OutputMap::Tanh => {
                let t = y.tanh();
                (t, 1.0 - t * t)
            }
            OutputMap::Linear if y.abs() <= 1.0 => (y, 1.0),
            OutputMap::Linear => (y.signum(), 0.0),
        }
    }
}

/// An IK controller: a target (x, y, z) → the network → joint values of the enabled joints.
///
/// Inputs are normalised to [−1, 1] over an input box (by default the target box of
/// Eq 2.4); outputs become joint values through the [`OutputMap`].
#[derive(Debug, Clone)]
pub struct IkController {
    /// The network (3 → hidden… → enabled DoFs; sigmoid hidden, linear output).
    pub net: Mlp,
    model: RobotModel,
    mask: DofMask,
    dof_names: Vec<String>,
    mid: Vec<f64>,
    half: Vec<f64>,
    input_low: [f64; 3],
    input_high: [f64; 3],
    output: OutputMap,
}

impl IkController {
    /// A randomly initialised controller for the named joints of `model` (sigmoid hidden
    /// layers, the thesis's).
    pub fn new(
        model: &RobotModel,
        dof: &[String],
        hidden: &[usize],
        seed: u64,
    ) -> Result<IkController, IkLearnError> {
        Self::with_activation(model, dof, hidden, Activation::Sigmoid, seed)
    }

    /// A randomly initialised controller whose hidden layers use `activation`.
    pub fn with_activation(
        model: &RobotModel,
        dof: &[String],
        hidden: &[usize],
        activation: Activation,
        seed: u64,
    ) -> Result<IkController, IkLearnError> {
        let mask = DofMask::from_names(model, dof)?;
        if mask.count() == 0 {
            return Err(IkLearnError::Config {
                field: "dof",
                why: "enable at least one joint".into(),
            });
        }
        if hidden.contains(&0) {
            return Err(IkLearnError::Config {
                field: "hidden",
                why: format!("layer sizes must be positive, got {hidden:?}"),
            });
        }
        let mut sizes = vec![3];
        sizes.extend_from_slice(hidden);
        sizes.push(mask.count());
        let net = Mlp::new(&sizes, activation, Activation::Identity, seed);
        Ok(Self::with_net(model, mask, dof.to_vec(), net))
    }

    /// Normalise inputs over the box `low..high` instead of Eq 2.4's target box.
    pub fn with_input_box(mut self, low: [f64; 3], high: [f64; 3]) -> Self {
        self.input_low = low;
        self.input_high = high;
        self
    }

    /// Use `output` to turn network outputs into joint values.
    pub fn with_output(mut self, output: OutputMap) -> Self {
        self.output = output;
        self
    }

    /// The output map.
    pub fn output(&self) -> OutputMap {
        self.output
    }

    /// The enabled joints' names as given.
    pub fn dof_names(&self) -> &[String] {
        &self.dof_names
    }

    fn with_net(
        model: &RobotModel,
        mask: DofMask,
        dof_names: Vec<String>,
        net: Mlp,
    ) -> IkController {
        let (mid, half) = mask
            .indices()
            .iter()
            .map(|&i| {
                let (lo, hi) = model.sampling_range(i);
                (0.5 * (lo + hi), 0.5 * (hi - lo))
            })
            .unzip();
        IkController {
            net,
            model: model.clone(),
            mask,
            dof_names,
            mid,
            half,
            input_low: TARGET_LOW,
            input_high: TARGET_HIGH,
            output: OutputMap::Tanh,
        }
    }

    /// The network input of a target (each coordinate normalised to [−1, 1] over the
    /// input box), appended to `x`.
    pub fn encode(&self, target: &[f64; 3], x: &mut Vec<f32>) {
        for ((t, lo), hi) in target.iter().zip(&self.input_low).zip(&self.input_high) {
            let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            x.push(((t - c) / h) as f32);
        }
    }

    /// The network output (before the output map) that commands the enabled joints' values
    /// `q`: the supervised learner's label.
    pub fn label(&self, q: &[f64], y: &mut Vec<f32>) {
        for (k, &v) in q.iter().enumerate() {
            let n = ((v - self.mid[k]) / self.half[k]).clamp(-1.0, 1.0);
            y.push(match self.output {
                OutputMap::Linear => n,
                OutputMap::Tanh => n.clamp(-0.999_999, 0.999_999).atanh(),
            } as f32);
        }
    }

    /// The enabled joint `k`'s value `mid + half · y` for network output `y` ignoring the
    /// limits (the task-space loss's training view of a linear output), and dq/dy.
    pub fn decode_unclamped(&self, k: usize, y: f64) -> (f64, f64) {
        match self.output {
            OutputMap::Linear => (self.mid[k] + self.half[k] * y, self.half[k]),
            OutputMap::Tanh => self.decode(k, y),
        }
    }

    /// The enabled joint `k`'s value for network output `y`, and dq/dy.
    pub fn decode(&self, k: usize, y: f64) -> (f64, f64) {
        let (n, dn) = self.output.apply(y);
        (self.mid[k] + self.half[k] * n, self.half[k] * dn)
    }

    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The input box's low corner (targets are mapped from the box to [−1, 1]).
    pub fn input_low(&self) -> [f64; 3] {
        self.input_low
    }

    /// The input box's high corner.
    pub fn input_high(&self) -> [f64; 3] {
        self.input_high
    }

    /// The enabled joints.
    pub fn mask(&self) -> &DofMask {
        &self.mask
    }

    /// Full joint vectors for a batch of targets, computed with `params` (the network's
    /// shape, other values), appended to `out` (one vector per target).
    pub fn joints_with(
        &self,
        params: &[f32],
        targets: &[[f64; 3]],
        ws: &mut Workspace,
        out: &mut Vec<Vec<f64>>,
    ) {
        let mut x = Vec::with_capacity(3 * targets.len());
        for t in targets {
            self.encode(t, &mut x);
        }
        let y = self.net.forward_with(params, &x, targets.len(), ws);
        let n = self.mask.count();
        for row in y.chunks_exact(n) {
            let mut q = self.model.rest_pose().to_vec();
            for (k, &i) in self.mask.indices().iter().enumerate() {
                q[i] = self.decode(k, row[k] as f64).0;
            }
            out.push(q);
        }
    }

    /// The full joint vectors the controller commands for a batch of targets (one forward
    /// pass).
    pub fn solve_batch(&self, targets: &[[f64; 3]]) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(targets.len());
        self.joints_with(
            self.net.params(),
            targets,
            &mut Workspace::default(),
            &mut out,
        );
        out
    }

    /// The full joint vector the controller commands for one target.
    pub fn solve(&self, target: [f64; 3]) -> Vec<f64> {
        let mut out = Vec::with_capacity(1);
        self.joints_with(
            self.net.params(),
            &[target],
            &mut Workspace::default(),
            &mut out,
        );
        out.pop().unwrap_or_else(|| self.model.rest_pose().to_vec())
    }

    /// Save the network (safetensors + config.json) and `controller.txt` (robot, DoFs,
    /// input box, output map; TOML).
    pub fn save(&self, dir: &Path) -> Result<(), IkLearnError> {
        self.net.save(dir)?;
        let source = self.model.source();
        let joints = (self.mask().indices().iter())
            .map(|&i| self.model.actuated_joint(i).name.clone())
            .collect();
        // The range each output maps onto (the joint limits; ±π for a continuous joint).
        let lower = self
            .mid
            .iter()
            .zip(&self.half)
            .map(|(m, h)| m - h)
            .collect();
        let upper = self
            .mid
            .iter()
            .zip(&self.half)
            .map(|(m, h)| m + h)
            .collect();
        let meta = ControllerMeta {
            robot: source
                .spec()
                .unwrap_or_else(|| self.model.name().to_owned()),
            urdf_sha256: source.sha256().map(str::to_owned),
            dof: self.dof_names.clone(),
            joints,
            lower,
            upper,
            input_low: self.input_low,
            input_high: self.input_high,
            output: self.output,
        };
        let text = format!(
            "# input: each coordinate mapped from input_low..input_high to [-1, 1]\n\
             # output: tanh: q = mid + half * tanh(y); linear: q = clamp(mid + half * y), over the joint limits\n{}",
            praxis_report::config_codec::to_text(&meta)?
        );
        praxis_report::write_atomic(&dir.join("controller.txt"), text.as_bytes())?;
        Ok(())
    }

    /// Load a trained controller from a run folder or its `model/` folder; the robot is the
    /// one `controller.txt` names (a bundled robot or a URDF path), loaded by `loader`.
    /// A run folder whose `status.txt` says it did not finish is refused.
    pub fn load_run(
        path: &Path,
        loader: &praxis_robot::RobotLoader,
    ) -> Result<IkController, IkLearnError> {
        let dir = if path.join("model").is_dir() {
            praxis_report::RunDir::open_complete(path)?;
            path.join("model")
        } else {
            path.to_owned()
        };
        let file = dir.join("controller.txt");
        let meta = ControllerMeta::read(&file)?;
        let model = loader.load(&meta.robot)?;
        if let (Some(saved), Some(now)) = (&meta.urdf_sha256, model.source().sha256())
            && saved != now
        {
            return Err(IkLearnError::BadModel {
                path: file,
                why: format!(
                    "the URDF {} has changed since the model was trained (SHA-256 {now}, the model's {saved})",
                    meta.robot
                ),
            });
        }
        Self::from_meta(&model, &dir, meta)
    }

    /// Load a controller saved by [`IkController::save`] for `model`.
    pub fn load(model: &RobotModel, dir: &Path) -> Result<IkController, IkLearnError> {
        let meta = ControllerMeta::read(&dir.join("controller.txt"))?;
        Self::from_meta(model, dir, meta)
    }

    /// The controller of the folder `dir` from its `controller.txt` (already read) and
    /// weights.
    fn from_meta(
        model: &RobotModel,
        dir: &Path,
        meta: ControllerMeta,
    ) -> Result<IkController, IkLearnError> {
        let path = dir.join("controller.txt");
        let ControllerMeta {
            dof,
            input_low,
            input_high,
            output,
            ..
        } = meta;
        let bad = |why: String| IkLearnError::BadModel {
            path: path.clone(),
            why,
        };
        if dof.is_empty() {
            return Err(bad("no 'dof' entry".into()));
        }
        let mask = DofMask::from_names(model, &dof)?;
        if input_low.iter().chain(&input_high).any(|x| !x.is_finite())
            || (0..3).any(|k| input_high[k] <= input_low[k])
        {
            return Err(bad(format!(
                "input_high {input_high:?} must exceed input_low {input_low:?}"
            )));
        }
        let net = Mlp::load(dir)?;
        if net.input_dim() != 3 || net.output_dim() != mask.count() {
            return Err(IkLearnError::BadModel {
                path: dir.join("weights.safetensors"),
                why: format!(
                    "network {:?} does not map 3 inputs to {} joints",
                    net.sizes(),
                    mask.count()
                ),
            });
        }
        Ok(Self::with_net(model, mask, dof, net)
            .with_input_box(input_low, input_high)
            .with_output(output))
    }
}

/// `controller.txt`: everything a saved IK network needs beside its weights to be run
/// anywhere: the robot's identity, the joints it drives with their limits, the input box
/// and the output map.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct ControllerMeta {
    /// The robot (a bundled name or a URDF path).
    robot: String,
    /// SHA-256 of the URDF (none for a bundled robot).
    #[serde(skip_serializing_if = "Option::is_none")]
    urdf_sha256: Option<String>,
    /// The enabled joints as given (names or aliases), in output order.
    dof: Vec<String>,
    /// Their URDF names.
    joints: Vec<String>,
    /// Their lower limits (rad or m): output k maps onto [lower[k], upper[k]].
    lower: Vec<f64>,
    /// Their upper limits.
    upper: Vec<f64>,
    /// The input box (mapped to [−1, 1]).
    input_low: [f64; 3],
    /// See `input_low`.
    input_high: [f64; 3],
    /// How outputs become joint values.
    output: OutputMap,
}

impl Default for ControllerMeta {
    fn default() -> Self {
        ControllerMeta {
            robot: "panda".into(),
            urdf_sha256: None,
            dof: Vec::new(),
            joints: Vec::new(),
            lower: Vec::new(),
            upper: Vec::new(),
            input_low: TARGET_LOW,
            input_high: TARGET_HIGH,
            output: OutputMap::Tanh,
        }
    }
}

impl ControllerMeta {
    /// Read it (TOML).
    fn read(path: &Path) -> Result<ControllerMeta, IkLearnError> {
        let text = std::fs::read_to_string(path).map_err(|e| IkLearnError::BadModel {
            path: path.to_owned(),
            why: format!("not a trained IK model: {e}"),
        })?;
        Ok(praxis_report::config_codec::from_text(
            &text,
            &path.display().to_string(),
        )?)
    }
}
