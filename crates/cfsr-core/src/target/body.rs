//! The free target body: a one-body floating model whose frame sits at the target CoM, moved
//! by the same environment as the servicer (docs/capture.md#target-body).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::{
    integrate::{rk4_step, ForceProvider},
    orbit::Environment,
    spatial::Se3,
    Body, Data, Model, Name, Result,
};

/// Name of the target's body and frame (also the frame added on the end-effector body at
/// rigidification).
pub const TARGET_FRAME: &str = "target";

/// The target's rigid body: mass, inertia about its CoM (target body axes C) and the
/// environment acting on it.
#[derive(Clone, Debug)]
pub struct TargetBody {
    model: Model,
    environment: Option<Environment>,
}

/// State of the target body relative to the reference frame T (LVLH with an orbit), in the
/// free-flyer layout of docs/model.md#state-layout with the body origin at the CoM:
/// `q = [r_CT_T (m), Q_TC (x, y, z, w)]`, `v = [v_C (m/s), ω_C (rad/s)]` in target body axes C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Configuration: CoM position in T (m), attitude C → T (xyzw).
    pub q: [f64; 7],
    /// CoM velocity and angular velocity relative to T, target body axes (m/s, rad/s).
    pub v: [f64; 6],
}

impl BodyState {
    /// The state from its CoM position `r_ct_t` (m, T), attitude `q_tc` (C → T), CoM velocity
    /// `v_ct_t` (m/s) and angular velocity `w_ct_t` (rad/s), both relative to T in T axes.
    pub fn from_lvlh(
        r_ct_t: &Vector3<f64>,
        q_tc: &UnitQuaternion<f64>,
        v_ct_t: &Vector3<f64>,
        w_ct_t: &Vector3<f64>,
    ) -> Self {
        let (vb, wb) = (q_tc.inverse_transform_vector(v_ct_t), q_tc.inverse_transform_vector(w_ct_t));
        let c = q_tc.coords;
        Self { q: [r_ct_t.x, r_ct_t.y, r_ct_t.z, c.x, c.y, c.z, c.w], v: [vb.x, vb.y, vb.z, wb.x, wb.y, wb.z] }
    }

    /// CoM position in T (m).
    pub fn position_t(&self) -> Vector3<f64> {
        Vector3::new(self.q[0], self.q[1], self.q[2])
    }

    /// Attitude C → T (unit quaternion; `q[3..7]` is its xyzw form).
    pub fn attitude_tc(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(self.q[6], self.q[3], self.q[4], self.q[5]))
    }

    /// Placement of the target body (CoM, axes C) relative to T.
    pub fn placement(&self) -> Se3 {
        Se3::new(self.attitude_tc().to_rotation_matrix().into_inner(), self.position_t())
    }

    /// CoM velocity relative to T, T axes (m/s).
    pub fn velocity_t(&self) -> Vector3<f64> {
        self.attitude_tc() * Vector3::new(self.v[0], self.v[1], self.v[2])
    }

    /// Angular velocity relative to T, T axes (rad/s).
    pub fn angular_velocity_t(&self) -> Vector3<f64> {
        self.attitude_tc() * Vector3::new(self.v[3], self.v[4], self.v[5])
    }

    /// Velocity relative to T of the target's material point at `point_t` (m, T), T axes (m/s).
    pub fn point_velocity_t(&self, point_t: &Vector3<f64>) -> Vector3<f64> {
        self.velocity_t() + self.angular_velocity_t().cross(&(point_t - self.position_t()))
    }
}

impl TargetBody {
    /// A target of mass `mass_kg` (kg) and inertia `inertia_com_c` about its CoM (kg m²,
    /// target axes C), validated like every body (docs/model.md#robot-description). With an
    /// `environment` (the servicer's), the target feels the same differential gravity,
    /// gravity gradient and J2; its drag and SRP are those the environment gives the target
    /// itself (its ballistic coefficient and area-to-mass ratio), acting at its CoM.
    pub fn new(mass_kg: f64, inertia_com_c: &Matrix3<f64>, environment: Option<&Environment>) -> Result<Self> {
        let name = Name::new(TARGET_FRAME)?;
        let body = Body::new(&name, mass_kg, Vector3::zeros(), *inertia_com_c)?;
        let model = Model::new(TARGET_FRAME, TARGET_FRAME, body)?;
        let environment = environment.map(|env| own_environment(env, mass_kg)).transpose()?;
        Ok(Self { model, environment })
    }

    /// The one-body model of the target (body frame at the CoM).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Mass (kg).
    pub fn mass_kg(&self) -> f64 {
        self.model.bodies()[0].mass()
    }

    /// Inertia about the CoM, target axes C (kg m²).
    pub fn inertia_com_c(&self) -> Matrix3<f64> {
        self.model.bodies()[0].inertia_com()
    }

    /// The environment acting on the target (`None`: free space).
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }

    /// Moves the environment's target-propagation checkpoint to `t` (s), as the simulator does
    /// for the servicer's at every step boundary.
    pub fn advance_environment(&mut self, t: f64) {
        if let Some(env) = self.environment.as_mut() {
            env.advance_target(t);
        }
    }

    /// Kinetic energy of the motion relative to T (J).
    pub fn kinetic_energy_j(&self, state: &BodyState) -> f64 {
        let v = Vector3::new(state.v[0], state.v[1], state.v[2]);
        let w = Vector3::new(state.v[3], state.v[4], state.v[5]);
        0.5 * self.mass_kg() * v.norm_squared() + 0.5 * w.dot(&(self.inertia_com_c() * w))
    }

    /// One RK4 step (docs/model.md#integrators) of the free target from `t` to `t + h` (s).
    pub fn step(&self, data: &mut Data, t: f64, h: f64, state: &BodyState) -> Result<BodyState> {
        let mut next = *state;
        let provider = self.environment.as_ref().map(|e| e as &dyn ForceProvider);
        let no_control = |_: f64, _: &[f64], _: &[f64], _: &mut [f64]| Ok(());
        rk4_step(&self.model, data, provider, t, h, &state.q, &state.v, no_control, &mut next.q, &mut next.v)?;
        Ok(next)
    }
}

/// The servicer's environment as the target feels it: the same orbit and gravity models, the
/// drag and SRP forces replaced by the target's own (coefficient × area = the target's
/// ballistic coefficient or area-to-mass ratio × its mass, at its CoM).
fn own_environment(env: &Environment, mass_kg: f64) -> Result<Environment> {
    let drag = env.drag().map(|d| crate::orbit::Drag {
        drag_coefficient: 1.0,
        area: d.target_ballistic_coefficient * mass_kg,
        center_of_pressure_b: Vector3::zeros(),
        ..*d
    });
    let srp = env.srp().map(|s| crate::orbit::SolarRadiation {
        reflectivity: 1.0,
        area: s.target_area_to_mass * mass_kg,
        center_of_pressure_b: Vector3::zeros(),
        ..*s
    });
    (*env).with_drag(drag)?.with_srp(srp)
}
