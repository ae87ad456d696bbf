//! A robot model from Python: joint table, batched FK, Jacobians, IK, collision checks.
//! Batched calls run on rayon with the GIL released.

use nalgebra::{Point3, Vector3};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use praxis_robot::{
    CollisionChecker, DofMask, IkError, IkSolverBuilder, IkTarget, Jacobian, KinematicTree, LinkId,
    RobotModel, bundled,
};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::{PraxisError, guard, model_err, value_err};

/// What `Robot.ik` returns: the joint vectors and which solves converged.
type IkResult<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

/// A robot: `praxis.Robot.panda()`, `praxis.Robot.from_urdf(path)`.
///
/// Joint vectors have one value per actuated joint, in `joint_names` order; batched calls
/// take `n × dof` arrays.
#[pyclass(name = "Robot", module = "praxis._praxis", frozen)]
pub struct PyRobot {
    model: RobotModel,
    kinematics: KinematicTree,
    /// The collision checker, or why it cannot be built (a URDF without usable shapes).
    checker: Result<CollisionChecker, String>,
}

impl PyRobot {
    fn new(model: RobotModel) -> PyRobot {
        PyRobot {
            kinematics: KinematicTree::new(&model),
            checker: CollisionChecker::new(&model).map_err(|e| e.to_string()),
            model,
        }
    }

    fn link(&self, link: Option<&str>) -> PyResult<LinkId> {
        match link {
            None => Ok(self.model.end_effector()),
            Some(name) => self
                .model
                .link_id(name)
                .map_err(|e| value_err(format!("link: {e}"))),
        }
    }

    fn mask(&self, dof: Option<Vec<String>>) -> PyResult<DofMask> {
        match dof {
            None => Ok(DofMask::all(&self.model)),
            Some(names) => {
                DofMask::from_names(&self.model, &names).map_err(|e| value_err(format!("dof: {e}")))
            }
        }
    }

    /// The rows of `q` (n × dof), checked for shape and finiteness.
    fn rows<'a>(&self, q: &'a PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<&'a [f64]> {
        let shape = q.shape();
        let d = self.model.dof();
        if shape[1] != d {
            return Err(value_err(format!(
                "{what} has {} columns; {} has {d} joints ({})",
                shape[1],
                self.model.name(),
                self.joint_names().join(", ")
            )));
        }
        let s = q.as_slice().map_err(|e| value_err(e.to_string()))?;
        if let Some(k) = s.iter().position(|v| !v.is_finite()) {
            return Err(value_err(format!(
                "{what}[{}, {}] is not finite",
                k / d.max(1),
                k % d.max(1)
            )));
        }
        Ok(s)
    }
}

/// The robot loader of a call from Python: its package folders are those of
/// `PRAXIS_PACKAGE_PATH` at the time of the call (the environment is read here, at the
/// edge; the libraries take the loader).
pub(crate) fn robot_loader() -> praxis_robot::RobotLoader {
    praxis_robot::RobotLoader::new()
        .with_path_list(std::env::var_os(praxis_robot::PACKAGE_PATH_VAR).as_deref())
}

#[pymethods]
impl PyRobot {
    /// The bundled Franka Panda (9 DoF: 7 arm joints and 2 fingers).
    #[staticmethod]
    fn panda() -> PyRobot {
        PyRobot::new(bundled::panda())
    }

    /// A bundled robot by name (`panda`, `pitcher`) or a URDF file path
    /// (`package://` meshes are also looked up in `PRAXIS_PACKAGE_PATH`'s folders).
    #[staticmethod]
    fn load(spec: &str) -> PyResult<PyRobot> {
        guard(|| Ok(PyRobot::new(robot_loader().load(spec).map_err(model_err)?)))
    }

    /// A robot from a URDF file (`package://` and relative mesh paths resolve against the
    /// file's folder, then `PRAXIS_PACKAGE_PATH`'s folders). Raises `UrdfError` naming
    /// file, line and element.
    #[staticmethod]
    fn from_urdf(path: std::path::PathBuf) -> PyResult<PyRobot> {
        guard(|| {
            Ok(PyRobot::new(
                robot_loader()
                    .urdf_file_with_warnings(&path)
                    .map_err(model_err)?
                    .0,
            ))
        })
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Number of actuated joints.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Actuated joint names, in joint-vector order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        (0..self.model.dof())
            .map(|i| self.model.actuated_joint(i).name.clone())
            .collect()
    }

    /// Aliases of the actuated joints (the thesis's SHOULDER, ELBOW, …; `None` where none).
    #[getter]
    fn aliases(&self) -> Vec<Option<String>> {
        (0..self.model.dof())
            .map(|i| self.model.actuated_joint(i).alias.clone())
            .collect()
    }

    /// Link names, parents first.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.model.links().iter().map(|l| l.name.clone()).collect()
    }

    /// The end-effector link (the default of `fk`, `jacobian` and `ik`).
    #[getter]
    fn end_effector(&self) -> String {
        self.model.link(self.model.end_effector()).name.clone()
    }

    /// The rest pose.
    #[getter]
    fn rest_pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.model.rest_pose())
    }

    /// Joint limits as a `dof × 4` array: lower, upper, velocity, effort (NaN where a joint
    /// has none, e.g. continuous joints' positions).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.model.dof();
        let mut v = Vec::with_capacity(4 * d);
        for i in 0..d {
            match self.model.actuated_joint(i).limits {
                Some(l) => v.extend([l.lower, l.upper, l.velocity, l.effort]),
                None => v.extend([f64::NAN; 4]),
            }
        }
        PyArray1::from_vec(py, v).reshape([d, 4])
    }

    /// The DoF mask of these joints (names or aliases) as a `bool` array over the joints.
    fn dof_mask<'py>(
        &self,
        py: Python<'py>,
        names: Vec<String>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let m = self.mask(Some(names))?;
        Ok(PyArray1::from_vec(
            py,
            (0..self.model.dof()).map(|i| m.is_enabled(i)).collect(),
        ))
    }

    /// Full joint vectors from values of the enabled joints `dof` (`n × len(dof)`); the
    /// other joints stay at the rest pose.
    fn expand<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        dof: Vec<String>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mask = self.mask(Some(dof))?;
        let shape = q.shape();
        if shape[1] != mask.count() {
            return Err(value_err(format!(
                "q has {} columns for {} enabled joints",
                shape[1],
                mask.count()
            )));
        }
        let s = q.as_slice().map_err(|e| value_err(e.to_string()))?;
        let d = self.model.dof();
        let mut out = vec![0.0; shape[0] * d];
        for (row, o) in s.chunks(mask.count().max(1)).zip(out.chunks_mut(d)) {
            mask.expand(row, self.model.rest_pose(), o)
                .map_err(|e| value_err(e.to_string()))?;
        }
        PyArray1::from_vec(py, out).reshape([shape[0], d])
    }

    /// Forward kinematics of `link` (default the end effector) for `n × dof` joint vectors:
    /// `n × 3` positions, or `n × 7` poses (x, y, z, qx, qy, qz, qw) with `pose=True`.
    #[pyo3(signature = (q, link=None, pose=false))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        link: Option<&str>,
        pose: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let link = self.link(link)?;
            let s = self.rows(&q, "q")?;
            let (n, d, w) = (q.shape()[0], self.model.dof(), if pose { 7 } else { 3 });
            let mut out = vec![0.0; n * w];
            py.detach(|| {
                out.par_chunks_mut(w)
                    .zip(s.par_chunks(d.max(1)))
                    .try_for_each_init(
                        || self.kinematics.frames_buffer(),
                        |frames, (o, row)| {
                            let f = self.kinematics.forward_link(row, link, frames)?;
                            o[..3].copy_from_slice(f.translation.as_slice());
                            if pose {
                                let r = f.quaternion();
                                o[3..].copy_from_slice(&[r.i, r.j, r.k, r.w]);
                            }
                            Ok::<_, praxis_robot::LookupError>(())
                        },
                    )
            })
            .map_err(|e| value_err(e.to_string()))?;
            PyArray1::from_vec(py, out).reshape([n, w])
        })
    }

    /// Geometric Jacobians of `link`'s origin (default the end effector): `n × 6 × dof`,
    /// rows linear x, y, z then angular x, y, z (world frame).
    #[pyo3(signature = (q, link=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
        link: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        guard(|| {
            let link = self.link(link)?;
            let s = self.rows(&q, "q")?;
            let (n, d) = (q.shape()[0], self.model.dof());
            let mut out = vec![0.0; n * 6 * d];
            py.detach(|| {
                out.par_chunks_mut((6 * d).max(1))
                    .zip(s.par_chunks(d.max(1)))
                    .try_for_each_init(
                        || (self.kinematics.frames_buffer(), Jacobian::zeros(d)),
                        |(frames, jac), (o, row)| {
                            self.kinematics
                                .jacobian(row, link, &Point3::origin(), frames, jac)?;
                            for r in 0..6 {
                                for c in 0..d {
                                    o[r * d + c] = jac.get(r, c);
                                }
                            }
                            Ok::<_, praxis_robot::LookupError>(())
                        },
                    )
            })
            .map_err(|e| value_err(e.to_string()))?;
            PyArray1::from_vec(py, out).reshape([n, 6, d])
        })
    }

    /// Position IK (damped least squares with seeded random restarts, as `praxis robot
    /// ik`) for `n × 3` targets: `(q, converged)`, `q` the full joint vectors (the best
    /// found where a solve did not converge). Target `i` uses seed `seed + i`, so results
    /// do not depend on the thread count.
    #[pyo3(signature = (targets, link=None, dof=None, seed=0, restarts=50, tolerance=1e-4))]
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        targets: PyReadonlyArray2<'py, f64>,
        link: Option<&str>,
        dof: Option<Vec<String>>,
        seed: u64,
        restarts: usize,
        tolerance: f64,
    ) -> PyResult<IkResult<'py>> {
        guard(|| {
            let link = self.link(link)?;
            let mask = self.mask(dof)?;
            if !(tolerance.is_finite() && tolerance > 0.0) {
                return Err(value_err(format!(
                    "tolerance must be a positive number, got {tolerance}"
                )));
            }
            let t = crate::convert::targets(&targets)?;
            let (n, d) = (t.len(), self.model.dof());
            let results: Vec<(Vec<f64>, bool)> = py
                .detach(|| {
                    t.par_iter()
                        .enumerate()
                        .map(|(i, p)| {
                            let mut solver = IkSolverBuilder::new(&self.model)
                                .link(link)
                                .dof_mask(mask.clone())
                                .seed(seed.wrapping_add(i as u64))
                                .restarts(restarts)
                                .position_tolerance(tolerance)
                                .build();
                            match solver.solve(&IkTarget::Position(Vector3::new(p[0], p[1], p[2])))
                            {
                                Ok(sol) => Ok((sol.q, true)),
                                Err(IkError::NotConverged { best, .. }) => Ok((best, false)),
                                Err(e) => Err(e),
                            }
                        })
                        .collect::<Result<_, _>>()
                })
                .map_err(|e| value_err(e.to_string()))?;
            let mut q = Vec::with_capacity(n * d);
            let mut ok = Vec::with_capacity(n);
            for (row, c) in results {
                q.extend(row);
                ok.push(c);
            }
            Ok((
                PyArray1::from_vec(py, q).reshape([n, d])?,
                PyArray1::from_vec(py, ok),
            ))
        })
    }

    /// Whether each pose (`n × dof`) collides with itself or the floor.
    fn check_collision<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        guard(|| {
            let checker = self
                .checker
                .as_ref()
                .map_err(|e| PraxisError::new_err(e.clone()))?;
            let s = self.rows(&q, "q")?;
            let d = self.model.dof().max(1);
            let hits: Vec<bool> = py
                .detach(|| {
                    s.par_chunks(d)
                        .map(|row| checker.check(row).map(|r| !r.is_free()))
                        .collect::<Result<_, _>>()
                })
                .map_err(|e| value_err(e.to_string()))?;
            Ok(PyArray1::from_vec(py, hits))
        })
    }

    /// The contacts of one pose (`dof` values), described as `praxis robot check` does.
    fn contacts(&self, q: Vec<f64>) -> PyResult<Vec<String>> {
        guard(|| {
            let checker = self
                .checker
                .as_ref()
                .map_err(|e| PraxisError::new_err(e.clone()))?;
            self.model
                .check_joint_vector(&q, false)
                .map_err(|e| value_err(e.to_string()))?;
            let r = checker.check(&q).map_err(|e| value_err(e.to_string()))?;
            Ok(r.contacts.iter().map(|c| c.describe(&self.model)).collect())
        })
    }

    /// `<praxis._praxis.Robot NAME, N DoF>`.
    fn __repr__(&self) -> String {
        format!(
            "<praxis._praxis.Robot {}, {} DoF>",
            self.model.name(),
            self.model.dof()
        )
    }
}
