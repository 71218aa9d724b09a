//! Every logged quantity of a run, step by step, for tables (`cfsr run --series`, Parquet or
//! CSV) and figures (`cfsr run --plot`, `cfsr compare-modes`): what a [`StepSample`] holds,
//! copied, with column names that carry frame and unit (docs/cli.md#run-outputs).

use cfsr_core::{JointKind, Model};
use nalgebra::{UnitQuaternion, Vector3};

use super::StepSample;

/// One logged step (frames and units as in [`StepSample`] and docs/model.md#state-layout).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedStep {
    /// Time (s).
    pub t_s: f64,
    /// Mode in force.
    pub mode: &'static str,
    /// Configuration `q`.
    pub q: Vec<f64>,
    /// Velocity `v`.
    pub v: Vec<f64>,
    /// Commanded generalised force `tau` (after saturation).
    pub tau: Vec<f64>,
    /// Whether a limit clipped the command.
    pub saturated: bool,
    /// Base position error (m, LVLH).
    pub base_position_error_t_m: [f64; 3],
    /// Base attitude error (rad, base axes).
    pub base_attitude_error_b_rad: [f64; 3],
    /// Largest joint tracking error (rad or m).
    pub joint_error_max: f64,
    /// End-effector position (m, LVLH).
    pub r_ee_t_m: [f64; 3],
    /// Grasp point (m, LVLH).
    pub r_grasp_t_m: [f64; 3],
    /// Target CoM position (m, LVLH; zero for a prescribed target, whose CoM is the origin).
    pub r_target_t_m: [f64; 3],
    /// Target attitude, target → LVLH, `[x, y, z, w]`.
    pub q_target_xyzw: [f64; 4],
    /// Arm reaction on the base: force (N), moment about the base origin (N m), base axes.
    pub arm_reaction_b: [f64; 6],
    /// Compliant grasp's wrench on the target, force (N) and moment about the end-effector
    /// origin (N m), LVLH axes; zero while the grasp is not compliant.
    pub grasp_wrench_t: [f64; 6],
}

impl RecordedStep {
    /// The step of `s`.
    pub fn of(s: &StepSample) -> Self {
        let a = s.target_attitude.coords;
        let c = s.control;
        let nv = s.v.len();
        RecordedStep {
            t_s: s.t,
            mode: s.mode,
            q: s.q.to_vec(),
            v: s.v.to_vec(),
            tau: c.tau.get(..nv).unwrap_or(&c.tau).to_vec(),
            saturated: c.saturated,
            base_position_error_t_m: c.base_position_error_t.into(),
            base_attitude_error_b_rad: c.base_attitude_error_b.into(),
            joint_error_max: c.joint_error,
            r_ee_t_m: s.end_effector_t.into(),
            r_grasp_t_m: s.grasp_point_t.into(),
            r_target_t_m: s.target.as_ref().map_or([0.0; 3], |b| b.position_t().into()),
            q_target_xyzw: [a.x, a.y, a.z, a.w],
            arm_reaction_b: s.arm_reaction_b,
            grasp_wrench_t: s.grasp_wrench.map_or([0.0; 6], |w| {
                let (f, n) = (w.force_t, w.torque_t);
                [f.x, f.y, f.z, n.x, n.y, n.z]
            }),
        }
    }

    /// End-effector to grasp-point distance (m).
    pub fn ee_error_m(&self) -> f64 {
        (Vector3::from(self.r_grasp_t_m) - Vector3::from(self.r_ee_t_m)).norm()
    }

    /// Base position (m, LVLH).
    pub fn r_base_t_m(&self) -> Vector3<f64> {
        Vector3::new(self.q[0], self.q[1], self.q[2])
    }

    /// Base attitude, base → LVLH (normalised).
    pub fn base_attitude(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(self.q[6], self.q[3], self.q[4], self.q[5]))
    }
}

/// What a column holds; the table and the figures read values through it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quantity {
    /// Time.
    Time,
    /// `q[i]`.
    Q(usize),
    /// `v[i]`.
    V(usize),
    /// `tau[i]`.
    Tau(usize),
    /// Base position error component.
    BasePositionError(usize),
    /// Base attitude error component.
    BaseAttitudeError(usize),
    /// Largest joint error.
    JointError,
    /// End-effector position component.
    EndEffector(usize),
    /// Grasp point component.
    Grasp(usize),
    /// End-effector to grasp distance.
    EeError,
    /// Target CoM position component.
    TargetPosition(usize),
    /// Target attitude component.
    Target(usize),
    /// Arm reaction component.
    ArmReaction(usize),
    /// Grasp wrench component.
    GraspWrench(usize),
    /// Base displacement from the first step.
    BaseDisplacement,
    /// Base rotation angle from the first step.
    BaseRotation,
}

/// The steps of one run and the names of its columns.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// Numeric columns: name and quantity, in table order (after `t_s` and `mode`).
    columns: Vec<(String, Quantity)>,
    /// Joint names, in model order.
    pub joint_names: Vec<String>,
    /// The steps.
    pub steps: Vec<RecordedStep>,
}

/// `name` with three axis suffixes and a unit: `r_T_x_m`, `r_T_y_m`, `r_T_z_m`.
fn xyz(prefix: &str, unit: &str, quantity: fn(usize) -> Quantity) -> Vec<(String, Quantity)> {
    ["x", "y", "z"].iter().enumerate().map(|(k, a)| (format!("{prefix}_{a}_{unit}"), quantity(k))).collect()
}

impl RunRecord {
    /// An empty record for runs of `model`.
    pub fn new(model: &Model) -> Self {
        let mut c: Vec<(String, Quantity)> = vec![("t_s".into(), Quantity::Time)];
        c.extend(xyz("base_r_T", "m", Quantity::Q));
        c.extend(["x", "y", "z", "w"].iter().enumerate().map(|(k, a)| (format!("base_q_TB_{a}"), Quantity::Q(3 + k))));
        let names: Vec<String> = model.joint_names().iter().map(|n| n.as_str().to_owned()).collect();
        let (mut iq, mut iv) = (7, 6);
        let mut rates = Vec::new();
        let mut efforts = Vec::new();
        for (joint, name) in model.joints().iter().zip(&names) {
            let (pos, rate, effort) = match joint.kind {
                JointKind::Prismatic => ("m", "mps", "N"),
                _ => ("rad", "radps", "Nm"),
            };
            if joint.kind == JointKind::Continuous {
                c.push((format!("joint_{name}_cos"), Quantity::Q(iq)));
                c.push((format!("joint_{name}_sin"), Quantity::Q(iq + 1)));
            } else {
                c.push((format!("joint_{name}_{pos}"), Quantity::Q(iq)));
            }
            iq += joint.nq();
            rates.push((format!("joint_{name}_rate_{rate}"), Quantity::V(iv)));
            efforts.push((format!("joint_{name}_torque_{effort}"), Quantity::Tau(iv)));
            iv += 1;
        }
        c.extend(xyz("base_v_B", "mps", Quantity::V));
        c.extend(xyz("base_w_B", "radps", |k| Quantity::V(3 + k)));
        c.extend(rates);
        c.extend(xyz("base_force_B", "N", Quantity::Tau));
        c.extend(xyz("base_torque_B", "Nm", |k| Quantity::Tau(3 + k)));
        c.extend(efforts);
        c.extend(xyz("base_position_error_T", "m", Quantity::BasePositionError));
        c.extend(xyz("base_attitude_error_B", "rad", Quantity::BaseAttitudeError));
        c.push(("joint_error_max_rad_or_m".into(), Quantity::JointError));
        c.extend(xyz("ee_r_T", "m", Quantity::EndEffector));
        c.extend(xyz("grasp_r_T", "m", Quantity::Grasp));
        c.push(("ee_to_grasp_m".into(), Quantity::EeError));
        c.extend(xyz("target_r_T", "m", Quantity::TargetPosition));
        c.extend(
            ["x", "y", "z", "w"].iter().enumerate().map(|(k, a)| (format!("target_q_TL_{a}"), Quantity::Target(k))),
        );
        c.extend(xyz("arm_reaction_force_B", "N", Quantity::ArmReaction));
        c.extend(xyz("arm_reaction_torque_B", "Nm", |k| Quantity::ArmReaction(3 + k)));
        c.extend(xyz("grasp_force_T", "N", Quantity::GraspWrench));
        c.extend(xyz("grasp_torque_T", "Nm", |k| Quantity::GraspWrench(3 + k)));
        c.push(("base_displacement_m".into(), Quantity::BaseDisplacement));
        c.push(("base_rotation_rad".into(), Quantity::BaseRotation));
        RunRecord { columns: c, joint_names: names, steps: Vec::new() }
    }

    /// Appends the step of `s`.
    pub fn push(&mut self, s: &StepSample) {
        self.steps.push(RecordedStep::of(s));
    }

    /// The numeric column names, in table order (`mode` and `saturated` are not numeric).
    pub fn column_names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|(n, _)| n.as_str())
    }

    /// The values of numeric column `name` over the steps (`None` if there is no such column).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let quantity = self.columns.iter().find(|(n, _)| n == name)?.1;
        Some(self.steps.iter().map(|s| self.value(s, quantity)).collect())
    }

    /// One value of `step`.
    fn value(&self, step: &RecordedStep, quantity: Quantity) -> f64 {
        let first = self.steps.first().unwrap_or(step);
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        match quantity {
            Quantity::Time => step.t_s,
            Quantity::Q(i) => at(&step.q, i),
            Quantity::V(i) => at(&step.v, i),
            Quantity::Tau(i) => at(&step.tau, i),
            Quantity::BasePositionError(k) => step.base_position_error_t_m[k],
            Quantity::BaseAttitudeError(k) => step.base_attitude_error_b_rad[k],
            Quantity::JointError => step.joint_error_max,
            Quantity::EndEffector(k) => step.r_ee_t_m[k],
            Quantity::Grasp(k) => step.r_grasp_t_m[k],
            Quantity::EeError => step.ee_error_m(),
            Quantity::TargetPosition(k) => step.r_target_t_m[k],
            Quantity::Target(k) => step.q_target_xyzw[k],
            Quantity::ArmReaction(k) => step.arm_reaction_b[k],
            Quantity::GraspWrench(k) => step.grasp_wrench_t[k],
            Quantity::BaseDisplacement => (step.r_base_t_m() - first.r_base_t_m()).norm(),
            Quantity::BaseRotation => first.base_attitude().angle_to(&step.base_attitude()),
        }
    }
}

#[cfg(feature = "table")]
mod table_file {
    use std::path::Path;

    use super::RunRecord;
    use crate::table::{Column, ColumnType, Format, TableError, TableFile, Value};

    impl RunRecord {
        /// Writes the record as a table at `path` (Parquet or CSV by its extension): `t_s`,
        /// `mode`, `saturated`, then every numeric column ([`RunRecord::column_names`]).
        pub fn write_table(&self, path: &Path) -> Result<(), TableError> {
            let format = Format::from_path(path)?;
            let mut columns = vec![Column::new("t_s", ColumnType::F64), Column::new("mode", ColumnType::Str)];
            columns.push(Column::new("saturated", ColumnType::Bool));
            columns.extend(self.columns.iter().skip(1).map(|(n, _)| Column::new(n.as_str(), ColumnType::F64)));
            let mut file = TableFile::create(path, format, &columns)?;
            for step in &self.steps {
                let mut row = vec![Value::F64(step.t_s), Value::Str(step.mode.to_owned()), Value::Bool(step.saturated)];
                row.extend(self.columns.iter().skip(1).map(|(_, q)| Value::F64(self.value(step, *q))));
                file.push_row(&row)?;
            }
            file.finish()
        }
    }
}

/// An observer that records every sample into a [`RunRecord`] and passes everything on.
pub struct Recorder<'a> {
    /// The record so far.
    pub record: RunRecord,
    /// The observer called first.
    pub inner: &'a mut dyn super::RunObserver,
}

impl super::RunObserver for Recorder<'_> {
    /// The inner observer's step callback.
    fn step(&mut self, k: usize, steps: usize, t: f64) -> Result<(), super::MissionError> {
        self.inner.step(k, steps, t)
    }

    /// The inner observer's sample callback, then the sample into the record.
    fn sample(&mut self, s: &StepSample) -> Result<(), super::MissionError> {
        self.inner.sample(s)?;
        self.record.push(s);
        Ok(())
    }

    /// The inner observer's poll.
    fn poll(&mut self, t: f64) -> Result<(), super::MissionError> {
        self.inner.poll(t)
    }

    /// Whether the inner observer wants the series.
    fn wants_series(&self) -> bool {
        self.inner.wants_series()
    }
}
