use nalgebra::{Matrix3, Vector3};

use crate::{spatial::SpatialInertia, Error, InertiaDefect, Name, Result};

/// A rigid body: its mass properties in its own frame (the URDF link frame; for a moving body
/// the frame of the joint that moves it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Spatial inertia about the body-frame origin, body axes.
    pub inertia: SpatialInertia,
}

impl Body {
    /// A body from mass (kg), CoM (m, body frame) and inertia about the CoM (kg m², body axes),
    /// validated as docs/model.md#robot-description says: finite mass > 0; inertia symmetric, positive definite
    /// and obeying the triangle inequality of principal moments.
    pub fn new(name: &Name, mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Result<Self> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(Error::InvalidMass { body: *name, mass });
        }
        if !com.iter().all(|x| x.is_finite()) {
            return Err(Error::InvalidPlacement { name: *name });
        }
        validate_inertia(&inertia_com).map_err(|defect| Error::InvalidInertia { body: *name, defect })?;
        Ok(Self { inertia: SpatialInertia::from_mass_com_inertia(mass, &com, &inertia_com) })
    }

    /// A body without mass (a link whose mass arrives only by merging fixed children).
    pub fn massless() -> Self {
        Self { inertia: SpatialInertia::zero() }
    }

    /// Mass (kg).
    pub fn mass(&self) -> f64 {
        self.inertia.mass
    }

    /// Centre of mass in the body frame (m).
    pub fn com(&self) -> Vector3<f64> {
        self.inertia.com()
    }

    /// Inertia about the centre of mass, body axes (kg m²).
    pub fn inertia_com(&self) -> Matrix3<f64> {
        self.inertia.inertia_com()
    }
}

/// Relative tolerance of the symmetry and triangle-inequality checks.
const INERTIA_TOLERANCE: f64 = 1e-9;

fn validate_inertia(i: &Matrix3<f64>) -> core::result::Result<(), InertiaDefect> {
    if !i.iter().all(|x| x.is_finite()) {
        return Err(InertiaDefect::NonFinite);
    }
    let scale = i.abs().max();
    if (i - i.transpose()).abs().max() > INERTIA_TOLERANCE * scale {
        return Err(InertiaDefect::NotSymmetric);
    }
    if i.cholesky().is_none() {
        return Err(InertiaDefect::NotPositiveDefinite);
    }
    // With principal moments a, b, c: a + b >= c (each pair) exactly when every eigenvalue
    // (a + b + c)/2 - λ of S = tr(I)/2 E - I (the mass distribution's second moment) is >= 0;
    // within the slack, S + slack/2 E must be positive definite.
    let trace = i.trace();
    let slack = INERTIA_TOLERANCE * trace;
    let second_moment = Matrix3::identity() * (0.5 * trace + 0.5 * slack) - i;
    if second_moment.cholesky().is_none() {
        return Err(InertiaDefect::TriangleInequality);
    }
    Ok(())
}
