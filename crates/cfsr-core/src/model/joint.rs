use nalgebra::{Matrix3, Vector3};

use crate::spatial::{Force, Motion, Se3};

/// Kind of a one-degree-of-freedom joint (URDF `revolute`, `continuous`, `prismatic`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (rad), bounded by its limits.
    Revolute,
    /// Unbounded rotation about the axis, stored in `q` as `(cos θ, sin θ)` (Pinocchio's
    /// `RevoluteUnbounded` layout): two configuration entries, one velocity entry.
    Continuous,
    /// Translation along the axis (m).
    Prismatic,
}

/// Direction of a joint's unit axis, classified once when the model is built (the builder
/// stores it next to the joint): the algorithms pick the code for an axis along x, y or z,
/// where only two rotation columns mix and `S` is a unit column, without comparing floats per
/// call (Pinocchio's `JointModelRevolute{X,Y,Z}`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum AxisDirection {
    /// Exactly `e_x`.
    X,
    /// Exactly `e_y`.
    Y,
    /// Exactly `e_z`.
    Z,
    /// Any other unit axis.
    General,
}

impl AxisDirection {
    /// The direction of the unit `axis`.
    pub(crate) fn of(axis: &Vector3<f64>) -> Self {
        match (axis.x, axis.y, axis.z) {
            (x, y, z) if x == 1.0 && y == 0.0 && z == 0.0 => AxisDirection::X,
            (x, y, z) if x == 0.0 && y == 1.0 && z == 0.0 => AxisDirection::Y,
            (x, y, z) if x == 0.0 && y == 0.0 && z == 1.0 => AxisDirection::Z,
            _ => AxisDirection::General,
        }
    }

    /// `axis s` for the unit `axis` of this direction: the scaled unit column for a coordinate
    /// axis (zeros exact).
    #[inline]
    pub(crate) fn scale(self, axis: &Vector3<f64>, s: f64) -> Vector3<f64> {
        match self {
            AxisDirection::X => Vector3::new(s, 0.0, 0.0),
            AxisDirection::Y => Vector3::new(0.0, s, 0.0),
            AxisDirection::Z => Vector3::new(0.0, 0.0, s),
            AxisDirection::General => axis * s,
        }
    }

    /// `axisᵀ x` for the unit `axis` of this direction: one component for a coordinate axis.
    #[inline]
    pub(crate) fn dot(self, axis: &Vector3<f64>, x: &Vector3<f64>) -> f64 {
        match self {
            AxisDirection::X => x.x,
            AxisDirection::Y => x.y,
            AxisDirection::Z => x.z,
            AxisDirection::General => axis.dot(x),
        }
    }

    /// `m × (axis s)` for the unit `axis` of this direction, without the products by its zero
    /// entries for a coordinate axis.
    #[inline]
    pub(crate) fn cross_scaled(self, axis: &Vector3<f64>, m: &Vector3<f64>, s: f64) -> Vector3<f64> {
        match self {
            AxisDirection::X => Vector3::new(0.0, m.z * s, -(m.y * s)),
            AxisDirection::Y => Vector3::new(-(m.z * s), 0.0, m.x * s),
            AxisDirection::Z => Vector3::new(m.y * s, -(m.x * s), 0.0),
            AxisDirection::General => m.cross(&(axis * s)),
        }
    }

    /// `r axis` for the unit `axis` of this direction: a column of `r` for a coordinate axis.
    #[inline]
    pub(crate) fn rotate(self, r: &Matrix3<f64>, axis: &Vector3<f64>) -> Vector3<f64> {
        match self {
            AxisDirection::X => Vector3::new(r.m11, r.m21, r.m31),
            AxisDirection::Y => Vector3::new(r.m12, r.m22, r.m32),
            AxisDirection::Z => Vector3::new(r.m13, r.m23, r.m33),
            AxisDirection::General => r * axis,
        }
    }
}

/// Joint limits in joint units (rad or m; rad/s or m/s; N m or N). Unbounded positions are
/// ±∞; absent velocity/effort limits are +∞.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Velocity limit (magnitude).
    pub velocity: f64,
    /// Effort limit (magnitude).
    pub effort: f64,
}

impl JointLimits {
    /// No limits at all.
    pub const UNBOUNDED: JointLimits =
        JointLimits { lower: f64::NEG_INFINITY, upper: f64::INFINITY, velocity: f64::INFINITY, effort: f64::INFINITY };
}

/// A joint connecting a parent body to its child body (docs/model.md#robot-description, docs/model.md#spatial-algebra).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Joint kind.
    pub kind: JointKind,
    /// Parent body index (always smaller than the child's).
    pub parent: usize,
    /// Joint frame at zero position, relative to the parent body frame (URDF `<origin>`:
    /// rotation `R^J = Rz(y) Ry(p) Rx(r)`, translation `p_k`).
    pub placement: Se3,
    /// Unit axis in the joint frame (URDF `<axis>`), positive by the right-hand rule.
    pub axis: Vector3<f64>,
    /// Position, velocity and effort limits.
    pub limits: JointLimits,
    /// Viscous damping coefficient (N m s/rad or N s/m), reported for controllers; the rigid
    /// body algorithms do not apply it.
    pub damping: f64,
}

impl Joint {
    /// Number of configuration entries: 2 for a continuous joint, 1 otherwise.
    #[inline]
    pub fn nq(&self) -> usize {
        if self.kind == JointKind::Continuous {
            2
        } else {
            1
        }
    }

    /// Placement of the child body relative to the parent body for the joint's configuration
    /// entries `q` (`[θ]`, `[cos θ, sin θ]` or `[x]`, length [`Joint::nq`]):
    /// `placement * Rot(axis, θ)` or `placement * Trans(axis x)`.
    #[inline]
    pub fn child_placement(&self, q: &[f64]) -> Se3 {
        self.child_placement_along(AxisDirection::of(&self.axis), q)
    }

    /// [`Joint::child_placement`] for the joint's axis direction `direction` (classified when
    /// the model was built).
    #[inline]
    pub(crate) fn child_placement_along(&self, direction: AxisDirection, q: &[f64]) -> Se3 {
        let rotate = |c: f64, s: f64| Se3 {
            rotation: rotate_about_axis(&self.placement.rotation, &self.axis, direction, c, s),
            translation: self.placement.translation,
        };
        match (self.kind, q) {
            (JointKind::Revolute, &[theta]) => {
                let (s, c) = libm::sincos(theta);
                rotate(c, s)
            }
            (JointKind::Continuous, &[c, s]) => rotate(c, s),
            (JointKind::Prismatic, &[x]) => Se3 {
                rotation: self.placement.rotation,
                translation: self.placement.translation + self.placement.rotation * (self.axis * x),
            },
            // A `q` of the wrong length (ruled out by validation): the joint at its zero position.
            _ => self.placement,
        }
    }

    /// Motion subspace `S` in child-body coordinates: `[a; 0]` (revolute) or `[0; a]` (prismatic).
    #[inline]
    pub fn motion_subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => Motion::new(self.axis, Vector3::zeros()),
            JointKind::Prismatic => Motion::new(Vector3::zeros(), self.axis),
        }
    }

    /// `Sᵀ f`: the generalized force this joint feels from the spatial force `f` (child coords).
    #[inline]
    pub fn project_force(&self, f: &Force) -> f64 {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => self.axis.dot(&f.angular),
            JointKind::Prismatic => self.axis.dot(&f.linear),
        }
    }

    /// `S qd`: the joint's own twist contribution (child coords).
    #[inline]
    pub fn motion(&self, qd: f64) -> Motion {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => Motion::new(self.axis * qd, Vector3::zeros()),
            JointKind::Prismatic => Motion::new(Vector3::zeros(), self.axis * qd),
        }
    }

    /// Whether the joint position is bounded by limits (revolute and prismatic joints).
    pub fn is_bounded(&self) -> bool {
        self.kind != JointKind::Continuous
    }
}

/// `r * Rot(axis, θ)`; for an axis along x, y or z (most URDF joints) only two columns of `r`
/// mix, as in Pinocchio's `JointModelRevolute{X,Y,Z}`.
#[inline]
fn rotate_about_axis(r: &Matrix3<f64>, axis: &Vector3<f64>, direction: AxisDirection, c: f64, s: f64) -> Matrix3<f64> {
    let mix = |i: usize, j: usize| {
        // Columns i, j rotate within their plane; the axis column stays.
        let mut out = *r;
        // Called with column indices below 3: the `min` states it to the optimiser; columns
        // copied entry by entry (nalgebra's `into_owned` goes through a fallible iterator).
        let (i, j) = (i.min(2), j.min(2));
        let column = |k: usize| Vector3::new(r[(0, k)], r[(1, k)], r[(2, k)]);
        let (ci, cj) = (column(i), column(j));
        out.set_column(i, &(ci * c + cj * s));
        out.set_column(j, &(cj * c - ci * s));
        out
    };
    match direction {
        AxisDirection::X => mix(1, 2),
        AxisDirection::Y => mix(2, 0),
        AxisDirection::Z => mix(0, 1),
        AxisDirection::General => r * axis_rotation_cs(axis, c, s),
    }
}

/// Rodrigues' rotation `Rot(a, θ) = E3 + sin θ [a]× + (1 − cos θ) [a]×²` (docs/model.md#robot-description),
/// from `c = cos θ`, `s = sin θ`, in the equivalent form `c E3 + s [a]× + (1 − c) a aᵀ`.
#[inline]
pub fn axis_rotation_cs(axis: &Vector3<f64>, c: f64, s: f64) -> Matrix3<f64> {
    let (x, y, z) = (axis.x, axis.y, axis.z);
    let k = 1.0 - c;
    Matrix3::new(
        c + k * x * x,
        k * x * y - s * z,
        k * x * z + s * y,
        k * x * y + s * z,
        c + k * y * y,
        k * y * z - s * x,
        k * x * z - s * y,
        k * y * z + s * x,
        c + k * z * z,
    )
}
