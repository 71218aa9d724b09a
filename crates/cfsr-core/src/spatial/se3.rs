use core::ops::Mul;
use nalgebra::{Matrix3, Vector3};

use super::{Force, Motion};

/// A rigid placement: frame B relative to frame A.
///
/// `rotation = R_AB` maps B components to A components; `translation` is B's origin in A
/// components (m). In docs/model.md#spatial-algebra terms the Plücker transform A → B is `X(R_ABᵀ, translation)`:
/// [`Se3::act_inv_motion`] applies it, [`Se3::act_force`] applies its force transpose B → A.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// `R_AB`, B components → A components.
    pub rotation: Matrix3<f64>,
    /// Origin of B in A components (m).
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity placement.
    pub fn identity() -> Self {
        Self { rotation: Matrix3::identity(), translation: Vector3::zeros() }
    }

    /// A placement from `R_AB` and B's origin in A.
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self { rotation, translation }
    }

    /// The inverse placement (A relative to B).
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 { rotation: rt, translation: -(rt * self.translation) }
    }

    /// A point given in B, in A components.
    #[inline]
    pub fn act_point(&self, p_b: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p_b + self.translation
    }

    /// A point given in A, in B components.
    #[inline]
    pub fn act_inv_point(&self, p_a: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(&(p_a - self.translation))
    }

    /// A motion given in B coordinates, in A coordinates (`X_{A←B} m`).
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion { linear: self.rotation * m.linear + self.translation.cross(&w), angular: w }
    }

    /// The pure rotation `[a; 0]` (rad/s, B coordinates) in A coordinates: [`Se3::act_motion`]
    /// without the products by the zero linear part (a revolute joint's motion subspace).
    #[inline]
    pub fn act_angular(&self, a: &Vector3<f64>) -> Motion {
        let w = self.rotation * a;
        Motion { linear: self.translation.cross(&w), angular: w }
    }

    /// The pure translation `[0; a]` (m/s, B coordinates) in A coordinates: [`Se3::act_motion`]
    /// without the products by the zero angular part (a prismatic joint's motion subspace).
    #[inline]
    pub fn act_linear(&self, a: &Vector3<f64>) -> Motion {
        Motion { linear: self.rotation * a, angular: Vector3::zeros() }
    }

    /// A motion given in A coordinates, in B coordinates (`X(R_ABᵀ, r) m`, docs/model.md#spatial-algebra).
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.rotation.tr_mul(&m.angular),
            linear: self.rotation.tr_mul(&(m.linear - self.translation.cross(&m.angular))),
        }
    }

    /// A force given in B coordinates, in A coordinates (`Xᵀ f`, moment moved to A's origin).
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force { angular: self.rotation * f.angular + self.translation.cross(&lin), linear: lin }
    }

    /// A force given in A coordinates, in B coordinates.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force {
            angular: self.rotation.tr_mul(&(f.angular - self.translation.cross(&f.linear))),
            linear: self.rotation.tr_mul(&f.linear),
        }
    }
}

impl Mul for Se3 {
    type Output = Se3;
    /// Composition `A_M_C = A_M_B * B_M_C`.
    #[inline]
    fn mul(self, o: Se3) -> Se3 {
        Se3 { rotation: self.rotation * o.rotation, translation: self.translation + self.rotation * o.translation }
    }
}

impl Mul for &Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, o: &Se3) -> Se3 {
        *self * *o
    }
}
