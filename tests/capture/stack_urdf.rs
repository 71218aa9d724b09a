//! The rigid stack after capture equals a model loaded from a URDF of servicer + target (the
//! target a link on a fixed joint at the grasped placement): mass matrix and forward dynamics.

use cfsr::core::{
    config::neutral,
    dynamics::{aba, crba, RootMotion},
    kinematics::forward_kinematics,
    spatial::Se3,
    target::{rigidify, BodyState, TargetBody},
    Data,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::common::{servicer, servicer_urdf};

#[test]
fn rigid_stack_equals_the_urdf_of_servicer_and_target() {
    let (model, tool) = servicer();
    let inertia = Matrix3::new(90.0, 2.0, -1.0, 2.0, 120.0, 3.0, -1.0, 3.0, 140.0);
    let target = TargetBody::new(250.0, &inertia, None).unwrap();
    let mut q = vec![0.0; model.nq()];
    neutral(&model, &mut q).unwrap();
    let q_tb = UnitQuaternion::from_euler_angles(0.1, -0.3, 0.25);
    q[..3].copy_from_slice(&[1.5, -2.0, 0.7]);
    q[3..7].copy_from_slice(q_tb.coords.as_slice());
    q[7..10].copy_from_slice(&[0.4, -0.7, 1.1]);
    let (xyz, rpy) = ([0.9, 0.05, -0.1], [0.3, -0.2, 0.7]);
    let mut data = Data::new();
    forward_kinematics(&model, &mut data, &q).unwrap();
    let link3 = model.body_index("link3").unwrap();
    let x_bc = Se3::new(cfsr::urdf::rpy_to_matrix(&rpy), Vector3::from(xyz));
    let x_tc = data.placements[link3] * x_bc;
    let q_tc = UnitQuaternion::from_matrix(&x_tc.rotation);
    let s =
        BodyState::from_lvlh(&x_tc.translation, &q_tc, &Vector3::new(0.01, 0.0, -0.02), &Vector3::new(0.0, 0.03, 0.01));
    let stack = rigidify(&model, &mut data, &q, &vec![0.0; model.nv()], tool, &target, &s).unwrap();

    let extra = format!(
        r#"  <link name="target"><inertial><mass value="250"/>
    <inertia ixx="90" ixy="2" ixz="-1" iyy="120" iyz="3" izz="140"/></inertial></link>
  <joint name="grasp" type="fixed"><parent link="link3"/><child link="target"/>
    <origin xyz="{} {} {}" rpy="{:e} {:e} {:e}"/></joint>
"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    );
    let reference = cfsr::urdf::load_str(&servicer_urdf(&extra), None).unwrap();
    assert_eq!(reference.nv(), stack.model.nv());
    let nv = reference.nv();
    let h_ref = crba(&reference, &mut data, &q).unwrap().into_owned();
    let h = crba(&stack.model, &mut data, &q).unwrap().into_owned();
    let scale = h_ref.abs().max();
    let diff = (&h - &h_ref).abs().max() / scale;
    assert!(diff < 1e-12, "mass matrices differ by {diff:e} (relative)");

    let v: Vec<f64> = (0..nv).map(|i| 0.05 * ((i as f64) * 1.3).sin()).collect();
    let tau: Vec<f64> = (0..nv).map(|i| 3.0 * ((i as f64) * 0.7 + 0.2).cos()).collect();
    let root = RootMotion::rotating(Vector3::new(0.0, 0.0, 1.1e-3), Vector3::zeros());
    let a_ref = aba(&reference, &mut data, &q, &v, &tau, &root, None).unwrap().to_vec();
    let a = aba(&stack.model, &mut data, &q, &v, &tau, &root, None).unwrap().to_vec();
    let a_scale = a_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let a_diff = a.iter().zip(&a_ref).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / a_scale;
    assert!(a_diff < 1e-12, "forward dynamics differ by {a_diff:e} (relative)");
}
