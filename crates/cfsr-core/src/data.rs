//! [`Data`]: the workspace and results of evaluations on a [`crate::Model`] (as Pinocchio's
//! `Data`). Fixed-size, so no evaluation ever allocates. About 60 kB: keep one per model and
//! thread, reuse it across calls.

use nalgebra::{SMatrix, SVector};

use crate::{
    spatial::{ArticulatedInertia, Force, Motion, Se3, SpatialInertia},
    MAX_BODIES, MAX_FRAMES, MAX_NV,
};

/// A generalized vector; the first `nv` entries are used.
pub type VectorNv = SVector<f64, MAX_NV>;
/// A generalized matrix; the top-left `nv × nv` block is used.
pub type MatrixNv = SMatrix<f64, MAX_NV, MAX_NV>;
/// A 6 × nv Jacobian, rows `[linear (3); angular (3)]` (Pinocchio's order); the first `nv`
/// columns are used.
pub type Matrix6xNv = SMatrix<f64, 6, MAX_NV>;

/// Results and intermediates of the algorithms. Each field says which algorithm fills it;
/// body quantities are indexed by body (0 = base), in body coordinates unless stated.
#[derive(Clone, Debug)]
pub struct Data {
    /// Placement of each body relative to its parent body (the base: relative to the
    /// reference frame). Every algorithm taking `q`.
    pub joint_placements: [Se3; MAX_BODIES],
    /// Placement of each body relative to the reference frame. Forward kinematics, Jacobians
    /// and momenta; not the RNEA, ABA or CRBA, which work in body or base coordinates.
    pub placements: [Se3; MAX_BODIES],
    /// Placement of each frame relative to the reference frame. [`crate::kinematics::forward_kinematics`].
    pub frame_placements: [Se3; MAX_FRAMES],
    /// Spatial velocity of each body (body coordinates), including the root motion when one is
    /// given. RNEA, velocity kinematics.
    pub velocities: [Motion; MAX_BODIES],
    /// Spatial acceleration of each body (body coordinates). RNEA, velocity kinematics
    /// (there with zero `v̇`: the drift `J̇ v`).
    pub accelerations: [Motion; MAX_BODIES],
    /// Spatial force transmitted by each body's joint (body coordinates). RNEA.
    pub forces: [Force; MAX_BODIES],
    /// Composite (subtree) inertia of each body in base coordinates (about the base origin).
    /// CRBA.
    pub composite_inertias: [SpatialInertia; MAX_BODIES],
    /// Motion-subspace columns of every velocity coordinate in reference coordinates (spatial
    /// motions about the reference origin). [`crate::kinematics::compute_jacobian_columns`].
    pub jacobian_columns: [Motion; MAX_NV],
    /// Generalized force output (RNEA, bias).
    pub tau: VectorNv,
    /// Generalized acceleration output (ABA).
    pub ddq: VectorNv,
    /// Joint-space inertia H (CRBA), full symmetric, public velocity order.
    pub mass_matrix: MatrixNv,
    /// Coriolis matrix C with `C v = b` and `Ḣ − 2C` skew (docs/model.md#coriolis-matrix).
    pub coriolis_matrix: MatrixNv,
    /// The last frame / body-point Jacobian computed.
    pub jacobian: Matrix6xNv,
    /// Centroidal momentum matrix `A_G` (rows `[linear; angular]`, about the CoM, reference
    /// axes).
    pub centroidal_matrix: Matrix6xNv,
    pub(crate) base_relative: [Se3; MAX_BODIES],
    pub(crate) base_columns: [Motion; MAX_NV],
    pub(crate) articulated: [ArticulatedInertia; MAX_BODIES],
    pub(crate) articulated_bias: [Force; MAX_BODIES],
    pub(crate) aba_u: [Force; MAX_BODIES],
    pub(crate) aba_d_inv: [f64; MAX_BODIES],
    pub(crate) aba_u_scalar: [f64; MAX_BODIES],
    pub(crate) aba_c: [Motion; MAX_BODIES],
    pub(crate) aba_s: [Motion; MAX_BODIES],
    pub(crate) aba_v: [Motion; MAX_BODIES],
    pub(crate) aba_a: [Motion; MAX_BODIES],
    /// Free-coordinate block of H and its Cholesky factor (hybrid dynamics), kept here so
    /// that no call clears a large stack buffer.
    pub(crate) hybrid_factor: [[f64; MAX_NV]; MAX_NV],
}

impl Default for Data {
    fn default() -> Self {
        Self::new()
    }
}

impl Data {
    /// A zeroed workspace (fits any model within the capacity).
    pub fn new() -> Self {
        Self {
            joint_placements: [Se3::identity(); MAX_BODIES],
            placements: [Se3::identity(); MAX_BODIES],
            frame_placements: [Se3::identity(); MAX_FRAMES],
            velocities: [Motion::zero(); MAX_BODIES],
            accelerations: [Motion::zero(); MAX_BODIES],
            forces: [Force::zero(); MAX_BODIES],
            composite_inertias: [SpatialInertia::zero(); MAX_BODIES],
            jacobian_columns: [Motion::zero(); MAX_NV],
            tau: VectorNv::zeros(),
            ddq: VectorNv::zeros(),
            mass_matrix: MatrixNv::zeros(),
            coriolis_matrix: MatrixNv::zeros(),
            jacobian: Matrix6xNv::zeros(),
            centroidal_matrix: Matrix6xNv::zeros(),
            base_relative: [Se3::identity(); MAX_BODIES],
            base_columns: [Motion::zero(); MAX_NV],
            articulated: [ArticulatedInertia::default(); MAX_BODIES],
            articulated_bias: [Force::zero(); MAX_BODIES],
            aba_u: [Force::zero(); MAX_BODIES],
            aba_d_inv: [0.0; MAX_BODIES],
            aba_u_scalar: [0.0; MAX_BODIES],
            aba_c: [Motion::zero(); MAX_BODIES],
            aba_s: [Motion::zero(); MAX_BODIES],
            aba_v: [Motion::zero(); MAX_BODIES],
            aba_a: [Motion::zero(); MAX_BODIES],
            hybrid_factor: [[0.0; MAX_NV]; MAX_NV],
        }
    }
}
