//! Python bindings of cfsr: the `cfsr._cfsr` native module behind the `cfsr` package.
//!
//! Thin wrappers only: every quantity is computed by `cfsr-core` (loading by `cfsr::urdf`);
//! this crate converts arguments, picks the right block of the core's fixed-size results and
//! maps errors onto Python exceptions. No call panics across the boundary: every fallible core
//! call returns a `Result` that becomes a `ValueError`/`KeyError`/`OSError`.

mod actuation;
mod batch;
mod campaign;
mod cli;
mod convert;
mod mission;
mod render;
mod sim;

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use cfsr_core::actuation::{add_reaction_wheels, WheelSet};
use cfsr_core::dynamics::{self, ExternalForces, RootMotion};
use cfsr_core::kinematics::{self, ReferenceFrame};
use cfsr_core::report::{paper_model, PaperModel};
use cfsr_core::spatial::Force;
use cfsr_core::{config, Data, JointKind, Model, MAX_NQ, MAX_NV};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use batch::{detached_rows, row_of};
use convert::{array1, array2, array2_from_vec, array3_from_vec, contiguous_vector, core_err, matrix, vector};

/// A floating-base robot (spacecraft base + tree of arms) and a workspace to evaluate it.
///
/// Conventions (Pinocchio's free-flyer layout, SI units throughout):
///
/// * ``q`` (nq,) = [p (3, m, base origin in the reference frame), quaternion x, y, z, w
///   (Hamilton, base -> reference), joint positions (rad or m; a continuous joint takes two
///   entries, cos and sin)].
/// * ``v`` (nv,) = [base linear velocity (3, m/s), base angular velocity (3, rad/s), joint
///   rates], the base twist relative to the reference frame expressed in base axes.
/// * ``tau`` (nv,) = [base force (3, N), base moment about the base origin (3, N m), joint
///   efforts (N m or N)], base part in base axes.
/// * 6-vectors and 6-row Jacobians are ordered [linear (3); angular (3)].
/// * The reference frame is treated as inertial and there is no gravity (free flight).
///
/// Every array argument accepts anything convertible to float64 (lists, int arrays, strided
/// views); results are new float64 numpy arrays. Wrong shapes or lengths, NaN/Inf and a
/// non-unit base quaternion raise ``ValueError``; an unknown frame name raises ``KeyError``.
///
/// Single calls are serialised on an internal workspace (safe to share between threads);
/// the ``*_batch`` methods release the GIL and evaluate rows in parallel on all cores (a
/// persistent worker pool, one workspace per worker).
#[pyclass(frozen, module = "cfsr")]
struct Robot {
    model: Box<Model>,
    /// Its reaction wheels (the last joints), if any.
    wheels: Option<WheelSet>,
    data: Mutex<Box<Data>>,
    /// Workspaces of the batch methods' tasks.
    workspaces: batch::Workspaces,
}

impl Robot {
    fn new(model: Model) -> Self {
        Self {
            model: Box::new(model),
            wheels: None,
            data: Mutex::new(Box::new(Data::new())),
            workspaces: Default::default(),
        }
    }

    /// The workspace (a panic cannot happen inside the core, but a poisoned lock is recovered
    /// anyway: the workspace holds no invariant between calls).
    #[inline]
    fn data(&self) -> MutexGuard<'_, Box<Data>> {
        self.data.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn nq(&self) -> usize {
        self.model.nq()
    }

    fn nv(&self) -> usize {
        self.model.nv()
    }

    fn frame(&self, name: &str) -> PyResult<usize> {
        self.model.frame_index(name).map_err(core_err)
    }

    /// `f_ext` (n_bodies, 6), rows `[force; moment]` in body axes → core external forces.
    fn external_forces(&self, f_ext: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Box<ExternalForces>>> {
        let Some(ob) = f_ext else { return Ok(None) };
        if ob.is_none() {
            return Ok(None);
        }
        let n = self.model.n_bodies();
        let m = matrix(ob, "f_ext", Some(n), 6)?;
        let rows = m.as_slice();
        let mut out = Box::new(ExternalForces::zero());
        for (i, r) in rows.chunks_exact(6).enumerate() {
            out.forces[i] = Force::new(Vector3::new(r[3], r[4], r[5]), Vector3::new(r[0], r[1], r[2]));
        }
        Ok(Some(out))
    }
}

fn load_error(e: cfsr::urdf::UrdfError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

#[pymethods]
impl Robot {
    /// Loads a URDF file on a free-flying base (Pinocchio's
    /// ``buildModelFromUrdf(path, JointModelFreeFlyer())``: same body, joint, frame and
    /// configuration order; fixed joints are merged).
    ///
    /// Raises ``FileNotFoundError``/``OSError`` if the file cannot be read and ``ValueError``
    /// (naming the link or joint) if it is not a valid robot.
    #[staticmethod]
    fn from_urdf(path: PathBuf) -> PyResult<Self> {
        // A missing file is a FileNotFoundError; a device, FIFO, directory or oversize file an
        // OSError, refused before it is read (docs/validation.md#limits).
        std::fs::metadata(&path)?;
        let xml = cfsr::urdf::read_file(&path).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))?;
        cfsr::urdf::load_str(&xml, path.parent()).map(Self::new).map_err(load_error)
    }

    /// Builds the robot from URDF text (see ``from_urdf``). Raises ``ValueError`` naming the
    /// offending link or joint for malformed text.
    #[staticmethod]
    fn from_urdf_string(text: &str) -> PyResult<Self> {
        cfsr::urdf::load_str(text, None).map(Self::new).map_err(load_error)
    }

    /// The built-in dual-arm servicer spacecraft (no file needed).
    #[staticmethod]
    fn default() -> PyResult<Self> {
        cfsr_core::robots::default_servicer().map(Self::new).map_err(core_err)
    }

    /// This robot with reaction wheels on its base (docs/actuators.md#reaction-wheels): each
    /// wheel is a dict with ``axis`` (unit, base axes), ``inertia`` (kg m², about the spin
    /// axis), ``max_torque`` (N m), ``max_speed`` (rad/s) and optionally ``viscous_friction``
    /// (N m s/rad) and ``coulomb_friction`` (N m). The wheels become the last joints (their
    /// speeds relative to the base are the last entries of ``v``, their motor torques those of
    /// ``tau``), and their rotors are moved out of the base, whose mass properties are taken as
    /// the locked-rotor ones. Raises ``ValueError`` naming the wheel and key.
    fn with_reaction_wheels(&self, wheels: Vec<Bound<'_, PyDict>>) -> PyResult<Self> {
        if self.wheels.is_some() {
            return Err(PyValueError::new_err("this robot already has reaction wheels"));
        }
        let wheels = actuation::reaction_wheels(&wheels)?;
        let mut model = (*self.model).clone();
        let set = add_reaction_wheels(&mut model, &wheels).map_err(core_err)?;
        Ok(Self { wheels: Some(set), ..Self::new(model) })
    }

    /// The generalized force (nv,) of the wheel motors for ``command`` (N m, one per wheel) at
    /// the wheel speeds of ``v``: each motor torque within its ``max_torque``, none that drives
    /// a wheel past ``max_speed``, less the wheel's friction; zero elsewhere. Also returns
    /// whether a limit cut a command.
    fn reaction_wheel_torques<'py>(
        &self,
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
        command: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, bool)> {
        let set = self.wheels.as_ref().ok_or_else(|| PyValueError::new_err("this robot has no reaction wheels"))?;
        let (mut vb, mut cb) = ([0.0; MAX_NV], [0.0; MAX_NV]);
        let v = vector(v, "v", self.nv(), &mut vb)?;
        let command = vector(command, "command", set.len(), &mut cb)?;
        let mut tau = vec![0.0; self.nv()];
        let limited = set.apply(v, command, &mut tau).map_err(core_err)?;
        Ok((array1(py, &tau), limited))
    }

    /// The wheels' angular momentum relative to the base, ``h_w = Σ J Ω a`` (N m s, base
    /// axes), at the speeds of ``v``; the robot's total angular momentum is its locked-rotor
    /// momentum plus ``R_B h_w``.
    fn reaction_wheel_momentum<'py>(
        &self,
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let set = self.wheels.as_ref().ok_or_else(|| PyValueError::new_err("this robot has no reaction wheels"))?;
        let mut vb = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut vb)?;
        let h = set.momentum_b(v).map_err(core_err)?;
        Ok(array1(py, h.as_slice()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, nq={}, nv={}, bodies={}, frames={}, total_mass={} kg)",
            self.model.name(),
            self.nq(),
            self.nv(),
            self.model.n_bodies(),
            self.model.frames().len(),
            self.model.total_mass()
        )
    }

    /// Robot name (the URDF ``<robot name>`` attribute).
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Configuration dimension: 7 + one entry per joint (two per continuous joint).
    #[getter(nq)]
    fn py_nq(&self) -> usize {
        self.nq()
    }

    /// Velocity dimension: 6 + number of joints.
    #[getter(nv)]
    fn py_nv(&self) -> usize {
        self.nv()
    }

    /// Number of moving joints n (= nv - 6).
    #[getter]
    fn n_joints(&self) -> usize {
        self.model.n_joints()
    }

    /// Number of bodies, base included (= n + 1); the row count of ``f_ext``.
    #[getter]
    fn n_bodies(&self) -> usize {
        self.model.n_bodies()
    }

    /// Total mass of all bodies, base included (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Joint names, in velocity order: joint k drives ``v[6 + k]`` and moves body k + 1.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names().iter().map(|n| n.as_str().to_owned()).collect()
    }

    /// Body names (the URDF link carrying each body), base first: the row order of ``f_ext``.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.model.body_names().iter().map(|n| n.as_str().to_owned()).collect()
    }

    /// Names of all frames (every URDF link; fixed-joint children are frames of the body they
    /// are merged into), accepted by ``frame_pose``/``frame_jacobian``.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.as_str().to_owned()).collect()
    }

    /// Lower position limit of every ``q`` entry (nq,): -inf for the 7 base entries and for
    /// both entries of a continuous joint, the URDF lower limit (rad or m) otherwise.
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.position_limits(false))
    }

    /// Upper position limit of every ``q`` entry (nq,): +inf for the 7 base entries and for
    /// both entries of a continuous joint, the URDF upper limit (rad or m) otherwise.
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.position_limits(true))
    }

    /// Velocity limit of every ``v`` entry (nv,), +inf for the base and where URDF gives none.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut out = vec![f64::INFINITY; self.nv()];
        for (k, j) in self.model.joints().iter().enumerate() {
            out[6 + k] = j.limits.velocity;
        }
        array1(py, &out)
    }

    /// Effort limit of every ``tau`` entry (nv,), +inf for the base and where URDF gives none.
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut out = vec![f64::INFINITY; self.nv()];
        for (k, j) in self.model.joints().iter().enumerate() {
            out[6 + k] = j.limits.effort;
        }
        array1(py, &out)
    }

    /// The neutral configuration (nq,): base at the reference origin with identity attitude,
    /// every joint at 0 (or the nearest limit if 0 lies outside them).
    fn neutral<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut out = vec![0.0; self.nq()];
        config::neutral(&self.model, &mut out).map_err(core_err)?;
        Ok(array1(py, &out))
    }

    /// A reproducible random configuration (nq,) for the integer ``seed``: base position
    /// uniform in [-1, 1]^3 m, uniformly distributed attitude, joints uniform within their
    /// limits (within [-pi, pi] where a limit is infinite).
    fn random_configuration<'py>(&self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut out = vec![0.0; self.nq()];
        config::random_configuration(&self.model, seed, &mut out).map_err(core_err)?;
        Ok(array1(py, &out))
    }

    /// q (+) v dt (nq,): the configuration reached from ``q`` moving at constant ``v`` for
    /// ``dt`` seconds (the base along the SE(3) exponential of its body twist, as
    /// ``pinocchio.integrate(model, q, v * dt)``; joints by theta + theta_dot dt).
    fn integrate<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut v_buf)?;
        let mut out = [0.0; cfsr_core::MAX_NQ];
        let out = &mut out[..self.nq()];
        config::integrate(&self.model, q, v, dt, out).map_err(core_err)?;
        Ok(array1(py, out))
    }

    /// Joint-space inertia matrix H(q) (nv, nv), symmetric, in the public velocity order
    /// (kg, kg m, kg m^2 blocks). Composite-rigid-body algorithm.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut data = self.data();
        let h = dynamics::crba(&self.model, &mut data, q).map_err(core_err)?;
        let nv = self.nv();
        Ok(array2(py, nv, nv, |i, j| h[(i, j)]))
    }

    /// Bias forces b(q, v) = C(q, v) v (nv,): Coriolis and centrifugal generalized forces
    /// (N, N m), i.e. ``inverse_dynamics(q, v, 0)``; Pinocchio's ``nonLinearEffects`` with
    /// zero gravity.
    fn bias_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut v_buf)?;
        let mut data = self.data();
        let b = dynamics::bias_forces(&self.model, &mut data, q, v, &RootMotion::INERTIAL).map_err(core_err)?;
        Ok(array1(py, b))
    }

    /// Forward dynamics (nv,): the acceleration dv/dt solving
    /// H(q) dv/dt + b(q, v) = tau + sum_i J_i^T f_ext_i (articulated-body algorithm, O(n)).
    ///
    /// ``tau`` (nv,): base force (N) and moment about the base origin (N m) in base axes,
    /// then joint efforts. ``f_ext`` (n_bodies, 6) or None: one row per body (``body_names``
    /// order), [force (3, N); moment about the body origin (3, N m)] in the body's own axes
    /// (Pinocchio's ``fext`` in the joints' local frames). Result: base linear (m/s^2) and
    /// angular (rad/s^2) acceleration in base axes, then joint accelerations.
    #[pyo3(signature = (q, v, tau, f_ext=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.state_call(py, q, v, (tau, "tau"), f_ext, |model, data, q, v, tau, fext| {
            dynamics::aba(model, data, q, v, tau, &RootMotion::INERTIAL, fext)
        })
    }

    /// Inverse dynamics (nv,): the generalized force tau = H(q) a + b(q, v) - sum_i J_i^T
    /// f_ext_i producing acceleration ``a`` (recursive Newton-Euler). Layouts and ``f_ext`` as
    /// in ``forward_dynamics``.
    #[pyo3(signature = (q, v, a, f_ext=None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.state_call(py, q, v, (a, "a"), f_ext, |model, data, q, v, a, fext| {
            dynamics::rnea(model, data, q, v, a, &RootMotion::INERTIAL, fext)
        })
    }

    /// System centre of mass (3,) in the reference frame (m).
    fn center_of_mass<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut data = self.data();
        let c = kinematics::center_of_mass(&self.model, &mut data, q).map_err(core_err)?;
        Ok(array1(py, c.as_slice()))
    }

    /// Spatial momentum (6,) of the motion relative to the reference frame, reference axes:
    /// [linear momentum (3, kg m/s); angular momentum (3, kg m^2/s) about the reference
    /// origin, or about ``point`` (3,) given in the reference frame (m)].
    #[pyo3(signature = (q, v, point=None))]
    fn momentum<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        point: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut v_buf)?;
        let point = match point {
            Some(p) if !p.is_none() => {
                let mut p_buf = [0.0; 3];
                let p = vector(p, "point", 3, &mut p_buf)?;
                config::check_vector("point", p, 3).map_err(core_err)?;
                Some(Vector3::new(p[0], p[1], p[2]))
            }
            _ => None,
        };
        let mut data = self.data();
        let h = dynamics::momentum(&self.model, &mut data, q, v).map_err(core_err)?;
        let angular = match point {
            Some(c) => h.moment_about(&c),
            None => h.angular,
        };
        let out = [h.linear.x, h.linear.y, h.linear.z, angular.x, angular.y, angular.z];
        Ok(array1(py, &out))
    }

    /// Kinetic energy 1/2 v^T H(q) v (J) of the motion relative to the reference frame.
    fn kinetic_energy(&self, q: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<f64> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut v_buf)?;
        let mut data = self.data();
        dynamics::kinetic_energy(&self.model, &mut data, q, v).map_err(core_err)
    }

    /// Placement of frame ``name`` (4, 4): the homogeneous transform mapping frame
    /// coordinates to reference coordinates, [[R, p], [0, 1]] (p in m). ``KeyError`` for an
    /// unknown name.
    fn frame_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        name: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let frame = self.frame(name)?;
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut data = self.data();
        kinematics::forward_kinematics(&self.model, &mut data, q).map_err(core_err)?;
        let x = data.frame_placements[frame];
        Ok(array2(py, 4, 4, |i, j| match (i, j) {
            (3, 3) => 1.0,
            (3, _) => 0.0,
            (_, 3) => x.translation[i],
            _ => x.rotation[(i, j)],
        }))
    }

    /// Jacobian of frame ``name`` (6, nv), rows [linear (m/s); angular (rad/s)] per unit of
    /// each ``v`` entry: the frame origin's velocity and the frame's angular velocity relative
    /// to the reference frame are ``J @ v``. ``reference="aligned"``: reference-frame axes
    /// (Pinocchio's LOCAL_WORLD_ALIGNED); ``"local"``: the frame's own axes (LOCAL).
    #[pyo3(signature = (q, name, reference="aligned"))]
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        name: &str,
        reference: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rf = match reference {
            "aligned" => ReferenceFrame::Aligned,
            "local" => ReferenceFrame::Local,
            other => {
                return Err(PyValueError::new_err(format!(
                    "`reference` must be \"aligned\" or \"local\", got {other:?}"
                )))
            }
        };
        let frame = self.frame(name)?;
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut data = self.data();
        let j = kinematics::frame_jacobian(&self.model, &mut data, q, frame, rf).map_err(core_err)?;
        Ok(array2(py, 6, self.nv(), |r, c| j[(r, c)]))
    }

    /// Generalized Jacobian J* of frame ``name`` (6, n) (Umetani & Yoshida): the frame twist
    /// [linear; angular] in reference axes is ``J* @ theta_dot`` whenever the total spatial
    /// momentum is zero, J* = J_m - J_b H_bb^-1 H_bm.
    fn generalized_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        name: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let frame = self.frame(name)?;
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut data = self.data();
        let j = dynamics::generalized_jacobian(&self.model, &mut data, q, frame).map_err(core_err)?;
        Ok(array2(py, 6, self.model.n_joints(), |r, c| j[(r, c)]))
    }

    /// Centroidal momentum matrix A_G (6, nv) (Pinocchio's ``computeCentroidalMap``):
    /// h_G = A_G v, rows [linear (kg m/s); angular about the system CoM (kg m^2/s)] in
    /// reference axes.
    fn centroidal_momentum_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut data = self.data();
        let a = dynamics::centroidal_momentum_matrix(&self.model, &mut data, q).map_err(core_err)?;
        Ok(array2(py, 6, self.nv(), |r, c| a[(r, c)]))
    }

    /// The paper's block model (Seddaoui, Saaj & Nair 2021, corrected) in reference-aligned
    /// velocities nu_T = (p_dot, omega in reference axes, theta_dot), as a dict of arrays:
    ///
    /// * ``H_T`` (nv, nv): inertia in nu_T, symmetric, = [[D_sc, D_scm], [D_scm^T, D_m]];
    /// * ``D_sc`` (6, 6), ``D_scm`` (6, n), ``D_m`` (n, n): its blocks;
    /// * ``b_T`` (nv,): all velocity-product terms in nu_T form;
    /// * ``C_sc`` (nv,): the bias of the base motion alone, b_T(q, [nu_b, 0]);
    /// * ``C_xiB`` (nv,): the bias due to the arm motion, b_T - C_sc.
    fn paper_model<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut v_buf)?;
        let mut pm = Box::<PaperModel>::default();
        {
            let mut data = self.data();
            paper_model(&self.model, &mut data, q, v, &mut pm).map_err(core_err)?;
        }
        let (nv, n) = (self.nv(), self.model.n_joints());
        let d = PyDict::new(py);
        d.set_item("H_T", array2(py, nv, nv, |i, j| pm.h_t[(i, j)]))?;
        d.set_item("D_sc", array2(py, 6, 6, |i, j| pm.h_t[(i, j)]))?;
        d.set_item("D_scm", array2(py, 6, n, |i, j| pm.h_t[(i, 6 + j)]))?;
        d.set_item("D_m", array2(py, n, n, |i, j| pm.h_t[(6 + i, 6 + j)]))?;
        d.set_item("b_T", array1(py, &pm.b_t.as_slice()[..nv]))?;
        d.set_item("C_sc", array1(py, &pm.c_sc_xdot.as_slice()[..nv]))?;
        d.set_item("C_xiB", array1(py, &pm.c_xi_b.as_slice()[..nv]))?;
        Ok(d)
    }

    /// ``forward_dynamics`` for N states at once (N, nv): ``Q`` (N, nq), ``V`` and ``TAU``
    /// (N, nv), one state per row, no external forces. Releases the GIL and spreads the rows
    /// over all cores; the result equals a loop over ``forward_dynamics`` exactly. A bad row
    /// raises ``ValueError`` naming it.
    #[allow(non_snake_case)]
    #[pyo3(name = "forward_dynamics_batch", signature = (Q, V, TAU))]
    fn forward_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        V: &Bound<'py, PyAny>,
        TAU: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.state_batch(py, "forward_dynamics_batch", Q, V, (TAU, "TAU"), |model, data, q, v, tau| {
            dynamics::aba(model, data, q, v, tau, &RootMotion::INERTIAL, None)
        })
    }

    /// ``inverse_dynamics`` for N states at once (N, nv): ``Q`` (N, nq), ``V`` and ``A``
    /// (N, nv), no external forces. Releases the GIL, parallel over rows; equals the loop
    /// exactly.
    #[allow(non_snake_case)]
    #[pyo3(name = "inverse_dynamics_batch", signature = (Q, V, A))]
    fn inverse_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        V: &Bound<'py, PyAny>,
        A: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.state_batch(py, "inverse_dynamics_batch", Q, V, (A, "A"), |model, data, q, v, a| {
            dynamics::rnea(model, data, q, v, a, &RootMotion::INERTIAL, None)
        })
    }

    /// ``mass_matrix`` for N configurations at once (N, nv, nv) from ``Q`` (N, nq). Releases
    /// the GIL, parallel over rows; equals the loop exactly.
    #[allow(non_snake_case)]
    #[pyo3(name = "mass_matrix_batch", signature = (Q))]
    fn mass_matrix_batch<'py>(&self, py: Python<'py>, Q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (nq, nv) = (self.nq(), self.nv());
        let qm = matrix(Q, "Q", None, nq)?;
        let n = qm.rows;
        let qs = qm.as_slice();
        let model: &Model = &self.model;
        let out = detached_rows(py, &self.workspaces, "mass_matrix_batch", n, nv * nv, |data, i, block| {
            let h = dynamics::crba(model, data, row_of(qs, i, nq))?;
            for (r, row) in block.chunks_exact_mut(nv).enumerate() {
                for (c, x) in row.iter_mut().enumerate() {
                    *x = h[(r, c)];
                }
            }
            Ok(())
        })?;
        Ok(array3_from_vec(py, n, nv, out))
    }

    /// Renders the robot at ``q`` headless: a (height, width, 4) uint8 RGBA image, row 0 at the
    /// top. Bodies are coloured by class (base bus, arm links, end effector); ``com_markers``
    /// marks every body's CoM, ``lvlh_axes`` draws the reference axes (x red, y green, z blue),
    /// ``body_frames`` every body frame's axes; ``target_size`` (3,) draws the target as a box
    /// at the origin, ``grasp_point`` (3,) marks a point. The camera looks along ``view``
    /// ("iso", "radial", "along-track", "orbit-normal") and frames the scene, unless
    /// ``camera={"eye": (3,), "target": (3,), "up": (3,) = z, "fov_y": rad = 30 deg}`` fixes a
    /// pinhole camera (focal length (height/2)/tan(fov_y/2) pixels, centred). Shapes are
    /// derived from the model (box bus, capsule links); ``urdf`` takes the visuals of that
    /// file instead (the same robot). ``RuntimeError`` without a graphics adapter (install
    /// lavapipe: ``apt-get install mesa-vulkan-drivers libvulkan1``).
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (q, width=640, height=480, view="iso", camera=None, com_markers=true, lvlh_axes=true,
                        body_frames=false, target_size=None, grasp_point=None, urdf=None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        width: u32,
        height: u32,
        view: &str,
        camera: Option<&Bound<'py, PyDict>>,
        com_markers: bool,
        lvlh_axes: bool,
        body_frames: bool,
        target_size: Option<&Bound<'py, PyAny>>,
        grasp_point: Option<&Bound<'py, PyAny>>,
        urdf: Option<PathBuf>,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        let request = render::RenderRequest {
            width,
            height,
            view,
            camera,
            com_markers,
            lvlh_axes,
            body_frames,
            target_size,
            grasp_point,
            urdf,
        };
        render::render(self, py, q, request)
    }

    /// Renders the configurations ``qs`` (each (nq,), in time order) as an animation: an
    /// (n, height, width, 4) uint8 RGBA array of frames seen by one camera fitted to all of
    /// them, the end-effector trail growing; with ``gif`` also a looping animated GIF at
    /// ``fps`` frames per second there (in a notebook: ``IPython.display.Image(filename=gif)``).
    /// Shapes and ``urdf`` as in ``render``.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (qs, fps=10.0, width=480, height=360, view="iso", urdf=None, gif=None))]
    fn animate<'py>(
        &self,
        py: Python<'py>,
        qs: &Bound<'py, PyAny>,
        fps: f64,
        width: u32,
        height: u32,
        view: &str,
        urdf: Option<PathBuf>,
        gif: Option<PathBuf>,
    ) -> PyResult<Bound<'py, numpy::PyArray4<u8>>> {
        render::animate(self, py, qs, fps, width, height, view, urdf, gif)
    }
}

impl Robot {
    /// Shared body of the single-state `(q, v, x, f_ext)` -> (nv,) methods: checks `q` (nq,),
    /// `v` and `x` (nv,) (`x.1` names `x` in errors) and `f_ext`, then returns
    /// `f(model, data, q, v, x, f_ext)` evaluated on the shared workspace.
    fn state_call<'py, F>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        x: (&Bound<'py, PyAny>, &str),
        f_ext: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyArray1<f64>>>
    where
        F: for<'d> FnOnce(
            &Model,
            &'d mut Data,
            &[f64],
            &[f64],
            &[f64],
            Option<&ExternalForces>,
        ) -> cfsr_core::Result<&'d [f64]>,
    {
        // Fast path, no external forces and three contiguous float64 arrays of the right
        // lengths: the core reads the caller's buffers in place (no copy, no buffer cleared).
        if f_ext.is_none_or(|ob| ob.is_none()) {
            // SAFETY: no Python code runs while the slices live: only the core runs, on `self`'s
            // own workspace (locked); the result is copied out of that workspace afterwards.
            let fast = unsafe {
                (contiguous_vector(q, self.nq()), contiguous_vector(v, self.nv()), contiguous_vector(x.0, self.nv()))
            };
            if let (Some(q), Some(v), Some(x)) = fast {
                let mut data = self.data();
                let out = f(&self.model, &mut data, q, v, x, None).map_err(core_err)?;
                return Ok(array1(py, out));
            }
        }
        let mut q_buf = [0.0; MAX_NQ];
        let q = vector(q, "q", self.nq(), &mut q_buf)?;
        let mut v_buf = [0.0; MAX_NV];
        let v = vector(v, "v", self.nv(), &mut v_buf)?;
        let mut x_buf = [0.0; MAX_NV];
        let x = vector(x.0, x.1, self.nv(), &mut x_buf)?;
        let fext = self.external_forces(f_ext)?;
        let mut data = self.data();
        let out = f(&self.model, &mut data, q, v, x, fext.as_deref()).map_err(core_err)?;
        Ok(array1(py, out))
    }

    /// Shared body of the `(Q, V, X)` -> (N, nv) batch methods: checks `Q` (N, nq) and `V`,
    /// `X` (N, nv) (`x.1` names `X` in errors), then fills row `i` of the result with
    /// `f(model, data, q_i, v_i, x_i)` with the GIL released, parallel over rows (see
    /// `detached_rows`).
    fn state_batch<'py, F>(
        &self,
        py: Python<'py>,
        method: &str,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        x: (&Bound<'py, PyAny>, &str),
        f: F,
    ) -> PyResult<Bound<'py, PyArray2<f64>>>
    where
        F: for<'d> Fn(&Model, &'d mut Data, &[f64], &[f64], &[f64]) -> cfsr_core::Result<&'d [f64]> + Sync,
    {
        let (nq, nv) = (self.nq(), self.nv());
        let qm = matrix(q, "Q", None, nq)?;
        let n = qm.rows;
        let vm = matrix(v, "V", Some(n), nv)?;
        let xm = matrix(x.0, x.1, Some(n), nv)?;
        let (qs, vs, xs) = (qm.as_slice(), vm.as_slice(), xm.as_slice());
        let model: &Model = &self.model;
        let out = detached_rows(py, &self.workspaces, method, n, nv, |data, i, row| {
            row.copy_from_slice(f(model, data, row_of(qs, i, nq), row_of(vs, i, nv), row_of(xs, i, nv))?);
            Ok(())
        })?;
        Ok(array2_from_vec(py, n, nv, out))
    }

    fn position_limits(&self, upper: bool) -> Vec<f64> {
        let inf = if upper { f64::INFINITY } else { f64::NEG_INFINITY };
        let mut out = vec![inf; self.nq()];
        for (k, j) in self.model.joints().iter().enumerate() {
            if j.kind != JointKind::Continuous {
                out[self.model.q_index(k)] = if upper { j.limits.upper } else { j.limits.lower };
            }
        }
        out
    }
}

/// Native core of the ``cfsr`` package (import ``cfsr`` instead).
#[pymodule]
fn _cfsr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Robot>()?;
    sim::register(m)?;
    campaign::register(m)?;
    m.add_function(wrap_pyfunction!(mission::run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(mission::default_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(cli::cli_main, m)?)?;
    Ok(())
}
