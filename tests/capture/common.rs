//! Shared helpers: an arm-on-a-base servicer written as URDF, and momentum sums computed from
//! per-body CoM velocities (not from the library's spatial-momentum routine).

use cfsr::core::{
    kinematics::{body_com_jacobian, forward_kinematics, ReferenceFrame},
    target::{BodyState, TargetBody},
    Data, Model,
};
use nalgebra::{DVector, Vector3};

/// A three-joint arm on a 400 kg base; `extra` is inserted before `</robot>`.
pub fn servicer_urdf(extra: &str) -> String {
    format!(
        r#"<robot name="servicer">
  <link name="base"><inertial><origin xyz="0.02 -0.01 0.03"/><mass value="400"/>
    <inertia ixx="60" ixy="1.5" ixz="-0.8" iyy="55" iyz="0.6" izz="48"/></inertial></link>
  <link name="link1"><inertial><origin xyz="0 0 0.2"/><mass value="12"/>
    <inertia ixx="0.4" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.05"/></inertial></link>
  <link name="link2"><inertial><origin xyz="0.4 0 0"/><mass value="9"/>
    <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial></link>
  <link name="link3"><inertial><origin xyz="0.3 0.01 0"/><mass value="6"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
    <origin xyz="0.5 0 0.6"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.4" rpy="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0.8 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="1"/></joint>
{extra}</robot>"#
    )
}

/// The servicer of [`servicer_urdf`] with its end-effector frame `tool` 0.6 m along link3's x.
pub fn servicer() -> (Model, usize) {
    let mut model = cfsr::urdf::load_str(&servicer_urdf(""), None).unwrap();
    let body = model.body_index("link3").unwrap();
    let placement = cfsr::core::spatial::Se3::new(nalgebra::Matrix3::identity(), Vector3::new(0.6, 0.0, 0.0));
    let frame = model.add_frame("tool", body, placement).unwrap();
    (model, frame)
}

/// Linear momentum (kg m/s) and angular momentum about the reference origin (kg m²/s) of a
/// multibody, reference axes: `Σ m_i ċ_i` and `Σ (c_i × m_i ċ_i + R_i I_i R_iᵀ ω_i)` with each
/// body's CoM velocity and angular velocity from its CoM Jacobian.
pub fn multibody_momentum(model: &Model, q: &[f64], v: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let mut data = Data::new();
    let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
    let vv = DVector::from_column_slice(v);
    for (i, b) in model.bodies().iter().enumerate() {
        let jac = body_com_jacobian(model, &mut data, q, i, ReferenceFrame::Aligned).unwrap().columns(0, model.nv());
        let twist = jac * &vv;
        let (c_dot, w) = (Vector3::new(twist[0], twist[1], twist[2]), Vector3::new(twist[3], twist[4], twist[5]));
        forward_kinematics(model, &mut data, q).unwrap();
        let x = data.placements[i];
        let c = x.act_point(&b.com());
        let inertia = x.rotation * b.inertia_com() * x.rotation.transpose();
        p += c_dot * b.mass();
        l += c.cross(&(c_dot * b.mass())) + inertia * w;
    }
    (p, l)
}

/// Linear and angular momentum (about the reference origin) of the free target, reference axes.
pub fn target_momentum(target: &TargetBody, s: &BodyState) -> (Vector3<f64>, Vector3<f64>) {
    let r = s.attitude_tc().to_rotation_matrix().into_inner();
    let p = s.velocity_t() * target.mass_kg();
    (p, s.position_t().cross(&p) + r * target.inertia_com_c() * r.transpose() * s.angular_velocity_t())
}

/// Kinetic energy `½ vᵀ H v` of a multibody from its mass matrix (J).
pub fn multibody_energy(model: &Model, q: &[f64], v: &[f64]) -> f64 {
    let mut data = Data::new();
    let h = cfsr::core::dynamics::crba(model, &mut data, q).unwrap().into_owned();
    let vv = DVector::from_column_slice(v);
    0.5 * vv.dot(&(h * &vv))
}
