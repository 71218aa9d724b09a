//! The figures of a run (`cfsr run --plot`) and of the three-mode comparison
//! (`cfsr compare-modes`), built from [`RunRecord`]s (docs/cli.md#run-outputs).

use cfsr_core::Model;

use super::{LimitsSpec, RunRecord};
use crate::plot::{Figure, Panel, Series};

/// Colour of limit lines.
const LIMIT_COLOR: &str = "#555555";

/// `(t, column)` points of a record (empty when the column does not exist).
fn points(record: &RunRecord, column: &str, scale: f64) -> Vec<(f64, f64)> {
    let t = record.column("t_s").unwrap_or_default();
    let y = record.column(column).unwrap_or_default();
    t.into_iter().zip(y).map(|(t, y)| (t, scale * y)).collect()
}

/// The Euclidean norm of three columns over time.
fn norm_points(record: &RunRecord, prefix: &str, unit: &str) -> Vec<(f64, f64)> {
    let t = record.column("t_s").unwrap_or_default();
    let c: Vec<Vec<f64>> =
        ["x", "y", "z"].iter().map(|a| record.column(&format!("{prefix}_{a}_{unit}")).unwrap_or_default()).collect();
    t.iter()
        .enumerate()
        .map(|(i, &t)| (t, (0..3).map(|k| c[k].get(i).map_or(f64::NAN, |x| x * x)).sum::<f64>().sqrt()))
        .collect()
}

/// Dashed horizontal lines at each of `ys` over the record's time span (one legend entry).
fn limit_line(name: &str, record: &RunRecord, ys: &[f64]) -> Series {
    let t = record.column("t_s").unwrap_or_default();
    let (t0, t1) = (t.first().copied().unwrap_or(0.0), t.last().copied().unwrap_or(1.0));
    let points = ys.iter().flat_map(|&y| [(t0, y), (t1, y), (f64::NAN, f64::NAN)]).collect();
    Series::new(name, points).dashed(LIMIT_COLOR)
}

/// The figure of one run: base position (LVLH), base rotation and attitude error,
/// end-effector error on a log axis, base force and torque magnitudes and the joint torques,
/// each with its limit (the scenario's, and each joint's URDF effort) where one is set.
pub fn run_figure(title: &str, model: &Model, limits: &LimitsSpec, record: &RunRecord) -> Figure {
    let t_label = "t (s)";
    let xyz = |prefix: &str, unit: &str, scale: f64| -> Vec<Series> {
        ["x", "y", "z"].iter().map(|a| Series::new(a, points(record, &format!("{prefix}_{a}_{unit}"), scale))).collect()
    };
    let position = Panel::new(
        "base position in LVLH (x radial, y along-track, z orbit normal)",
        t_label,
        "m",
        xyz("base_r_T", "m", 1.0),
    );
    let mut attitude = xyz("base_attitude_error_B", "rad", 180.0 / std::f64::consts::PI);
    for s in &mut attitude {
        s.name = format!("error {}", s.name);
    }
    attitude.insert(
        0,
        Series::new("rotation from start", points(record, "base_rotation_rad", 180.0 / std::f64::consts::PI)),
    );
    let attitude = Panel::new("base attitude", t_label, "deg", attitude);
    let ee = Panel::new(
        "end effector to grasp point",
        t_label,
        "m (log)",
        vec![Series::new("distance", points(record, "ee_to_grasp_m", 1.0))],
    )
    .log_y();
    let with_limit = |name: &str, prefix: &str, unit: &str, limit: Option<f64>| {
        let mut series = vec![Series::new(name, norm_points(record, prefix, unit))];
        series.extend(limit.filter(|l| l.is_finite()).map(|l| limit_line("limit", record, &[l])));
        series
    };
    let force =
        Panel::new("base force (thrusters)", t_label, "N", with_limit("|F|", "base_force_B", "N", limits.base_force));
    let torque =
        Panel::new("base torque", t_label, "N m", with_limit("|n|", "base_torque_B", "Nm", limits.base_torque));
    let mut joints = Vec::new();
    let mut joint_limits: Vec<f64> = Vec::new();
    for (joint, name) in model.joints().iter().zip(&record.joint_names) {
        let unit = if joint.kind == cfsr_core::JointKind::Prismatic { "N" } else { "Nm" };
        joints.push(Series::new(name, points(record, &format!("joint_{name}_torque_{unit}"), 1.0)));
        let limit = limits.joint_torque.unwrap_or(f64::INFINITY).min(joint.limits.effort);
        if limit.is_finite() && !joint_limits.iter().any(|l| (l - limit).abs() <= 1e-12 * limit.abs()) {
            joint_limits.push(limit);
        }
    }
    for l in joint_limits {
        joints.push(limit_line(&format!("limit ±{l}"), record, &[l, -l]));
    }
    let joints = Panel::new("joint torques", t_label, "N m (N)", joints);
    Figure::new(title, vec![position, attitude, ee, force, torque, joints])
}

/// The three-mode comparison: end-effector error on a log axis, base displacement, base
/// rotation and base force magnitude, one series per mode.
pub fn compare_figure(title: &str, runs: &[(&str, &RunRecord)]) -> Figure {
    let panel = |title: &str, y: &str, column: &str, scale: f64| {
        let series = runs.iter().map(|(mode, r)| Series::new(mode, points(r, column, scale))).collect();
        Panel::new(title, "t (s)", y, series)
    };
    let force = runs.iter().map(|(mode, r)| Series::new(mode, norm_points(r, "base_force_B", "N"))).collect();
    Figure::new(
        title,
        vec![
            panel("end effector to grasp point", "m (log)", "ee_to_grasp_m", 1.0).log_y(),
            panel("base displacement from start", "m", "base_displacement_m", 1.0),
            panel("base rotation from start", "deg", "base_rotation_rad", 180.0 / std::f64::consts::PI),
            Panel::new("base force", "t (s)", "N", force),
        ],
    )
}
