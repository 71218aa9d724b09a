//! The free target without the servicer: torque-free axisymmetric Euler motion in free space,
//! and small-amplitude gravity-gradient pitch libration on a circular orbit.

use cfsr::core::{
    orbit::{Environment, RelativeGravity, TargetOrbit, EARTH_RADIUS},
    target::{BodyState, TargetBody},
    Data,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Axisymmetric body (I1 = I2): body rates `ω1 + i ω2 = (ω1₀ + i ω2₀) e^{iλt}` with
/// `λ = (I3 − I1) ω3 / I1`, `ω3` constant; the angular momentum is fixed in the reference
/// frame; the CoM does not move.
#[test]
fn torque_free_axisymmetric_body_follows_the_euler_closed_form() {
    let (i1, i3) = (120.0, 200.0);
    let target = TargetBody::new(300.0, &Matrix3::from_diagonal(&Vector3::new(i1, i1, i3)), None).unwrap();
    let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5);
    let w0_c = Vector3::new(0.02, -0.01, 0.05);
    let mut s = BodyState::from_lvlh(&Vector3::zeros(), &q0, &Vector3::zeros(), &(q0 * w0_c));
    let inertia = target.inertia_com_c();
    let l0_t = q0 * (inertia * w0_c);
    let lambda = (i3 - i1) * w0_c.z / i1;
    let (h, steps) = (0.05, 4000);
    let mut data = Data::new();
    let mut worst = (0.0f64, 0.0f64);
    for k in 1..=steps {
        s = target.step(&mut data, (k - 1) as f64 * h, h, &s).unwrap();
        let t = k as f64 * h;
        let (c, si) = ((lambda * t).cos(), (lambda * t).sin());
        let expected = Vector3::new(w0_c.x * c - w0_c.y * si, w0_c.x * si + w0_c.y * c, w0_c.z);
        let w_c = Vector3::new(s.v[3], s.v[4], s.v[5]);
        let l_t = s.attitude_tc() * (inertia * w_c);
        worst.0 = worst.0.max((w_c - expected).norm() / w0_c.norm());
        worst.1 = worst.1.max((l_t - l0_t).norm() / l0_t.norm());
    }
    assert!(worst.0 < 1e-10, "body rates off the closed form by {:e} (relative)", worst.0);
    assert!(worst.1 < 1e-10, "angular momentum in the reference frame drifts by {:e} (relative)", worst.1);
    assert!(s.position_t().norm() < 1e-15 && s.velocity_t().norm() < 1e-15, "the CoM moved");
}

/// Pitch libration about the orbit normal (Hill z, x radial) of a body with principal axes
/// along LVLH: `θ̈ = −3 n² (I_y − I_x)/I_z θ` for small θ, so `θ = θ₀ cos(ω t)` with
/// `ω = n √(3 (I_y − I_x)/I_z)`. Linear differential gravity keeps the CoM at the origin.
#[test]
fn gravity_gradient_pitch_libration_matches_the_linearised_frequency() {
    let (ix, iy, iz) = (100.0, 250.0, 300.0);
    let orbit = TargetOrbit::circular(EARTH_RADIUS + 500e3).unwrap();
    let n = orbit.mean_motion();
    let env = Environment::new(orbit, RelativeGravity::Linear, true);
    let mut target = TargetBody::new(300.0, &Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)), Some(&env)).unwrap();
    let theta0 = 1e-4;
    let q0 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta0);
    let mut s = BodyState::from_lvlh(&Vector3::zeros(), &q0, &Vector3::zeros(), &Vector3::zeros());
    let omega = n * (3.0 * (iy - ix) / iz).sqrt();
    let (h, steps) = (5.0, 3000); // about 1.8 libration periods
    let mut data = Data::new();
    let mut worst = 0.0f64;
    for k in 1..=steps {
        s = target.step(&mut data, (k - 1) as f64 * h, h, &s).unwrap();
        target.advance_environment(k as f64 * h);
        let t = k as f64 * h;
        let theta = 2.0 * s.q[5].atan2(s.q[6]);
        worst = worst.max((theta - theta0 * (omega * t).cos()).abs() / theta0);
    }
    // Non-linear terms are O(θ₀²) ~ 1e-8 relative; RK4 at ω h ≈ 0.008 is far below that.
    assert!(worst < 1e-6, "pitch angle off θ₀ cos(ωt) by {:e} of the amplitude", worst);
    assert!(s.position_t().norm() < 1e-9, "the CoM left the origin: {:e} m", s.position_t().norm());
}
