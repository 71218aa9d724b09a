use core::ops::{Add, AddAssign};
use nalgebra::{Matrix3, Matrix6, Vector3};

use super::{skew, Force, Motion, Se3, Symmetric3};

/// Spatial inertia of a rigid body about the origin of the frame its components are taken in
/// (docs/model.md#spatial-algebra): `I_sp = [[I_O, [h]×], [[h]×ᵀ, m E3]]` with `h = m c` (kg m) and `I_O` the
/// rotational inertia about the origin (kg m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass m (kg).
    pub mass: f64,
    /// First moment `h = m c` (kg m), c the centre of mass.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the frame origin (kg m²), symmetric.
    pub inertia_origin: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl SpatialInertia {
    /// The inertia of nothing.
    pub fn zero() -> Self {
        Self { mass: 0.0, first_moment: Vector3::zeros(), inertia_origin: Matrix3::zeros() }
    }

    /// From mass (kg), centre of mass `c` (m) and the inertia about the CoM (kg m²), all in the
    /// body frame: `I_O = I_c - m [c]×²`.
    pub fn from_mass_com_inertia(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let cx = skew(com);
        Self { mass, first_moment: com * mass, inertia_origin: inertia_com - cx * cx * mass }
    }

    /// Centre of mass (m); the origin for a massless body.
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass (kg m²).
    pub fn inertia_com(&self) -> Matrix3<f64> {
        if self.mass > 0.0 {
            let hx = skew(&self.first_moment);
            self.inertia_origin + hx * hx / self.mass
        } else {
            self.inertia_origin
        }
    }

    /// `I_sp * m`: the momentum of a body moving with twist `m`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            angular: self.inertia_origin * m.angular + self.first_moment.cross(&m.linear),
            linear: m.linear * self.mass - self.first_moment.cross(&m.angular),
        }
    }

    /// Kinetic energy `½ mᵀ I_sp m` (J) of the body moving with twist `m`.
    #[inline]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.mul_motion(m))
    }

    /// This inertia (given in frame B) expressed in frame A, where `placement` is B relative
    /// to A: `X_{B←A}ᵀ I X_{B←A}`. With `h' = R h` and `t` the translation, the parallel-axis
    /// shift is `I_A = R I_O Rᵀ + (m|t|² + 2 t·h') E3 − m t tᵀ − h' tᵀ − t h'ᵀ`.
    #[inline]
    pub fn act(&self, placement: &Se3) -> SpatialInertia {
        let r = &placement.rotation;
        let t = &placement.translation;
        let h_rot = r * self.first_moment;
        let mt = t * self.mass + h_rot;
        let diag = self.mass * t.norm_squared() + 2.0 * t.dot(&h_rot);
        // R I_O Rᵀ is symmetric: form I_O Rᵀ, then only the lower triangle of R (I_O Rᵀ).
        let irt = self.inertia_origin * r.transpose();
        let mut i = Matrix3::zeros();
        for a in 0..3 {
            for b in 0..=a {
                let rot = r[(a, 0)] * irt[(0, b)] + r[(a, 1)] * irt[(1, b)] + r[(a, 2)] * irt[(2, b)];
                // −(m t + h') tᵀ − t h'ᵀ, symmetrised (the sum is symmetric).
                let shift = mt[a] * t[b] + t[a] * h_rot[b];
                let value = rot - shift + if a == b { diag } else { 0.0 };
                i[(a, b)] = value;
                i[(b, a)] = value;
            }
        }
        SpatialInertia { mass: self.mass, first_moment: h_rot + t * self.mass, inertia_origin: i }
    }

    /// The same inertia as a general articulated inertia.
    pub fn to_articulated(&self) -> ArticulatedInertia {
        ArticulatedInertia {
            angular: Symmetric3::from_lower(&self.inertia_origin),
            coupling: skew(&self.first_moment),
            linear: Symmetric3::from_diagonal_element(self.mass),
        }
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            inertia_origin: self.inertia_origin + o.inertia_origin,
        }
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.inertia_origin += o.inertia_origin;
    }
}

/// A symmetric 6×6 articulated-body inertia in blocks, `[[angular, coupling], [couplingᵀ,
/// linear]]` (Featherstone order), used by the ABA (docs/model.md#aba); the symmetric diagonal
/// blocks are stored as their lower triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia {
    /// Angular–angular block (kg m²).
    pub angular: Symmetric3,
    /// Angular–linear block (kg m).
    pub coupling: Matrix3<f64>,
    /// Linear–linear block (kg).
    pub linear: Symmetric3,
}

impl Default for ArticulatedInertia {
    fn default() -> Self {
        Self { angular: Symmetric3::default(), coupling: Matrix3::zeros(), linear: Symmetric3::default() }
    }
}

impl ArticulatedInertia {
    /// `I_A * m`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            angular: self.angular.mul_vec(&m.angular) + self.coupling * m.linear,
            linear: self.coupling.tr_mul(&m.angular) + self.linear.mul_vec(&m.linear),
        }
    }

    /// `I_A - u uᵀ / d` for the force-like column `u`.
    #[inline]
    pub fn sub_rank_one(&mut self, u: &Force, inv_d: f64) {
        let ua = u.angular * inv_d;
        let ul = u.linear * inv_d;
        self.angular.sub_outer(&ua, &u.angular);
        self.coupling -= ua * u.linear.transpose();
        self.linear.sub_outer(&ul, &u.linear);
    }

    /// The motion `a` with `I_A a = f` (Cholesky of the 6×6 matrix, unrolled on fixed arrays:
    /// the ABA's base solve, docs/model.md#aba); `None` unless `I_A` is positive definite.
    pub fn solve(&self, f: &Force) -> Option<Motion> {
        // The lower triangle only (all the factorisation reads).
        let mut m = [[0.0; 6]; 6];
        let (angular, linear) = (&self.angular.0, &self.linear.0);
        for (r, offset) in [(0, 0), (1, 1), (2, 3)] {
            m[r][..=r].copy_from_slice(&angular[offset..=offset + r]);
            m[r + 3][3..=r + 3].copy_from_slice(&linear[offset..=offset + r]);
            let coupling_column = self.coupling.column(r);
            m[r + 3][..3].copy_from_slice(&[coupling_column[0], coupling_column[1], coupling_column[2]]);
        }
        let mut x = [f.angular.x, f.angular.y, f.angular.z, f.linear.x, f.linear.y, f.linear.z];
        cholesky_solve6(&mut m, &mut x)?;
        Some(Motion::new(Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5])))
    }

    /// The full 6×6 matrix, Featherstone order `[angular; linear]`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.angular.to_matrix());
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.coupling);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.coupling.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.linear.to_matrix());
        m
    }
}

impl AddAssign for ArticulatedInertia {
    #[inline]
    fn add_assign(&mut self, o: ArticulatedInertia) {
        self.angular += o.angular;
        self.coupling += o.coupling;
        self.linear += o.linear;
    }
}

/// Solves `m x = b` in place (`b` becomes `x`) for a symmetric positive-definite `m`, reading
/// its lower triangle, which becomes the Cholesky factor `L` (`m = L Lᵀ`). `None` when a
/// pivot is not positive and finite.
// Index loops with fixed bounds unroll completely here; the iterator form of the same sums
// costs about 300 more instructions per solve (callgrind).
#[allow(clippy::needless_range_loop)]
fn cholesky_solve6(m: &mut [[f64; 6]; 6], b: &mut [f64; 6]) -> Option<()> {
    // Each sum accumulates from zero in index order and is then subtracted.
    for j in 0..6 {
        let mut sum = 0.0;
        for k in 0..j {
            sum += m[j][k] * m[j][k];
        }
        let d = m[j][j] - sum;
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let ljj = crate::math::sqrt(d);
        m[j][j] = ljj;
        for r in j + 1..6 {
            let mut sum = 0.0;
            for k in 0..j {
                sum += m[r][k] * m[j][k];
            }
            m[r][j] = (m[r][j] - sum) / ljj;
        }
    }
    for i in 0..6 {
        let mut sum = 0.0;
        for k in 0..i {
            sum += m[i][k] * b[k];
        }
        b[i] = (b[i] - sum) / m[i][i];
    }
    for i in (0..6).rev() {
        let mut sum = 0.0;
        for k in i + 1..6 {
            sum += m[k][i] * b[k];
        }
        b[i] = (b[i] - sum) / m[i][i];
    }
    Some(())
}
