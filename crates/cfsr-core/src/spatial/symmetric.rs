use core::ops::AddAssign;
use nalgebra::{Matrix3, Vector3};

/// A symmetric 3 × 3 matrix stored as its lower triangle by rows, `[xx, yx, yy, zx, zy, zz]`
/// (units those of the matrix it holds): the blocks of the articulated inertia, so that the
/// ABA's rank-one updates and sums touch six entries instead of nine.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Symmetric3(pub [f64; 6]);

impl Symmetric3 {
    /// The lower triangle of `m` (assumed symmetric).
    #[inline]
    pub fn from_lower(m: &Matrix3<f64>) -> Self {
        Self([m[(0, 0)], m[(1, 0)], m[(1, 1)], m[(2, 0)], m[(2, 1)], m[(2, 2)]])
    }

    /// `d E3`.
    #[inline]
    pub fn from_diagonal_element(d: f64) -> Self {
        Self([d, 0.0, d, 0.0, 0.0, d])
    }

    /// The full matrix.
    pub fn to_matrix(&self) -> Matrix3<f64> {
        let [xx, yx, yy, zx, zy, zz] = self.0;
        Matrix3::new(xx, yx, zx, yx, yy, zy, zx, zy, zz)
    }

    /// `S v`.
    #[inline]
    pub fn mul_vec(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let [xx, yx, yy, zx, zy, zz] = self.0;
        Vector3::new(xx * v.x + yx * v.y + zx * v.z, yx * v.x + yy * v.y + zy * v.z, zx * v.x + zy * v.y + zz * v.z)
    }

    /// `S − a bᵀ` on the lower triangle (a symmetric result when `a bᵀ` is, as for `b ∝ a`).
    #[inline]
    pub fn sub_outer(&mut self, a: &Vector3<f64>, b: &Vector3<f64>) {
        let s = &mut self.0;
        s[0] -= a.x * b.x;
        s[1] -= a.y * b.x;
        s[2] -= a.y * b.y;
        s[3] -= a.z * b.x;
        s[4] -= a.z * b.y;
        s[5] -= a.z * b.z;
    }
}

impl AddAssign for Symmetric3 {
    #[inline]
    fn add_assign(&mut self, o: Symmetric3) {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a += b;
        }
    }
}
