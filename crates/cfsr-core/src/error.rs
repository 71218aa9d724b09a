//! The one error type of cfsr-core: every fallible call returns `Result<T, Error>`.

use core::fmt;

use crate::{name::NameTooLong, Name};

/// What went wrong, precisely enough to name the offending input. Field names say what they
/// hold (`what`: the argument, `index`: the entry, `body`/`joint`/`name`: the culprit).
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Error {
    /// A vector argument has the wrong length (`what` names it: "q", "v", "tau", ...).
    WrongLength { what: &'static str, expected: usize, got: usize },
    /// An argument holds NaN or ±Inf at `index`.
    NonFinite { what: &'static str, index: usize },
    /// A quaternion (`what`: the base attitude `q[3..7]`, ...) is farther than
    /// [`crate::QUATERNION_NORM_TOLERANCE`] from unit norm, or not finite.
    QuaternionNotUnit { what: &'static str, norm: f64 },
    /// The `(cos θ, sin θ)` pair of a continuous joint in `q` is far from unit norm.
    ContinuousJointNotUnit { joint: Name, norm: f64 },
    /// The model would exceed a compile-time capacity (`what`: "bodies", "frames").
    CapacityExceeded { what: &'static str, max: usize },
    /// A body's mass is not a finite positive number.
    InvalidMass { body: Name, mass: f64 },
    /// A body's rotational inertia is not physical.
    InvalidInertia { body: Name, defect: InertiaDefect },
    /// A joint axis is zero or not finite.
    InvalidAxis { joint: Name },
    /// A joint's limits are inconsistent (`lower > upper`, negative velocity/effort limit or
    /// damping).
    InvalidLimits { joint: Name },
    /// A placement (origin or rotation) holds NaN/Inf or a rotation is not orthonormal.
    InvalidPlacement { name: Name },
    /// A body index does not exist in the model.
    UnknownBody { index: usize },
    /// A joint index does not exist in the model.
    UnknownJoint { index: usize },
    /// A frame index does not exist in the model.
    UnknownFrame { index: usize },
    /// No frame, body or joint has this name.
    UnknownName { name: Name },
    /// Two bodies, joints or frames share a name.
    DuplicateName { name: Name },
    /// A name is longer than [`crate::NAME_CAPACITY`] bytes.
    NameTooLong { len: usize },
    /// Orbital elements out of range (a ≤ 0, e outside [0, 1) or μ ≤ 0).
    InvalidOrbit,
    /// A trajectory or controller setting is inconsistent (`what` says which).
    InvalidTrajectory { what: &'static str },
    /// An environment-model parameter is out of range (negative, or zero where it must be
    /// positive): `what` names the group, `index` the parameter within it.
    InvalidEnvironment { what: &'static str, index: usize },
    /// Integration settings out of range (t1 ≤ t0, non-positive step or tolerances).
    InvalidIntegrationSettings,
    /// The adaptive integrator could not meet its tolerances (step too small or too many
    /// steps) at time `t`.
    StepSizeUnderflow { t: f64 },
    /// A matrix that must be positive definite is not (numerically): `what` names it.
    NotPositiveDefinite { what: &'static str },
    /// A target-body or grasp setting is out of range (`what` names it, docs/capture.md).
    InvalidCapture { what: &'static str },
    /// A model blob (docs/onboard.md#model-blob) is truncated, corrupted or malformed at byte
    /// `offset`; `what` says how.
    InvalidBlob { offset: usize, what: &'static str },
    /// Thruster `index` of a layout has an out-of-range `key` (docs/actuators.md#thrusters):
    /// `reason` says what the key must be.
    InvalidThruster { index: usize, key: &'static str, reason: &'static str },
    /// Reaction wheel `index` has an out-of-range `key` (docs/actuators.md#reaction-wheels):
    /// `reason` says what the key must be.
    InvalidWheel { index: usize, key: &'static str, reason: &'static str },
    /// The thruster layout cannot produce a commanded wrench axis in both signs
    /// (`axis`: 0..3 force x, y, z; 3..6 moment x, y, z, base axes).
    UnreachableAxis { axis: usize },
}

/// Why a rotational inertia was rejected (validation on load, docs/model.md#robot-description).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InertiaDefect {
    /// An entry is NaN or ±Inf.
    NonFinite,
    /// The matrix is not symmetric.
    NotSymmetric,
    /// A principal moment is zero or negative.
    NotPositiveDefinite,
    /// The principal moments violate `I1 + I2 >= I3`.
    TriangleInequality,
}

impl fmt::Display for InertiaDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InertiaDefect::NonFinite => "has a non-finite entry",
            InertiaDefect::NotSymmetric => "is not symmetric",
            InertiaDefect::NotPositiveDefinite => "is not positive definite",
            InertiaDefect::TriangleInequality => {
                "violates the triangle inequality of principal moments (I1 + I2 >= I3)"
            }
        })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::WrongLength { what, expected, got } => {
                write!(f, "`{what}` has length {got}, expected {expected}")
            }
            Error::NonFinite { what, index } => write!(f, "`{what}[{index}]` is not finite"),
            Error::QuaternionNotUnit { what, norm } => {
                write!(f, "{what} has norm {norm}, expected 1 within {}", crate::QUATERNION_NORM_TOLERANCE)
            }
            Error::ContinuousJointNotUnit { joint, norm } => write!(
                f,
                "(cos, sin) entries of continuous joint `{joint}` in q have norm {norm}, expected 1 within {}",
                crate::QUATERNION_NORM_TOLERANCE
            ),
            Error::CapacityExceeded { what, max } => {
                write!(f, "too many {what}: cfsr-core holds at most {max}")
            }
            Error::InvalidMass { body, mass } => {
                write!(f, "body `{body}` has mass {mass} kg; a moving body needs a finite mass > 0")
            }
            Error::InvalidInertia { body, defect } => {
                write!(f, "inertia of body `{body}` {defect}")
            }
            Error::InvalidAxis { joint } => write!(f, "joint `{joint}` has a zero or non-finite axis"),
            Error::InvalidLimits { joint } => write!(
                f,
                "joint `{joint}` has inconsistent limits (lower > upper, or a negative velocity, effort or damping)"
            ),
            Error::InvalidPlacement { name } => {
                write!(f, "placement of `{name}` is not finite or its rotation is not orthonormal")
            }
            Error::UnknownBody { index } => write!(f, "no body with index {index}"),
            Error::UnknownJoint { index } => write!(f, "no joint with index {index}"),
            Error::UnknownFrame { index } => write!(f, "no frame with index {index}"),
            Error::UnknownName { name } => write!(f, "no frame, body or joint named `{name}`"),
            Error::DuplicateName { name } => write!(f, "name `{name}` is used twice"),
            Error::NameTooLong { len } => {
                write!(f, "name of {len} bytes is longer than the {} bytes cfsr-core stores", crate::NAME_CAPACITY)
            }
            Error::InvalidOrbit => f.write_str("orbital elements out of range: need a > 0, 0 <= e < 1 and mu > 0"),
            Error::InvalidTrajectory { what } => f.write_str(what),
            Error::InvalidEnvironment { what, index } => {
                write!(f, "{what}: parameter {index} is out of range (negative, or zero where it must be positive)")
            }
            Error::InvalidThruster { index, key, reason } => {
                write!(f, "thruster {index}: `{key}` must be {reason}")
            }
            Error::InvalidWheel { index, key, reason } => {
                write!(f, "reaction wheel {index}: `{key}` must be {reason}")
            }
            Error::UnreachableAxis { axis } => write!(
                f,
                "the thruster layout cannot produce the base {} in both signs",
                ["force x", "force y", "force z", "moment x", "moment y", "moment z"]
                    .get(*axis)
                    .copied()
                    .unwrap_or("axis")
            ),
            Error::InvalidIntegrationSettings => f.write_str(
                "integration settings out of range: need t1 > t0, h0 > 0 and non-negative, non-zero tolerances",
            ),
            Error::StepSizeUnderflow { t } => {
                write!(
                    f,
                    "adaptive integration cannot meet its tolerances at t = {t} s (step too small or too many steps)"
                )
            }
            Error::NotPositiveDefinite { what } => write!(f, "{what} is not positive definite"),
            Error::InvalidCapture { what } => write!(f, "capture setting out of range: {what}"),
            Error::InvalidBlob { offset, what } => write!(f, "model blob is invalid at byte {offset}: {what}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

impl From<NameTooLong> for Error {
    /// [`Error::NameTooLong`] with the rejected length.
    fn from(e: NameTooLong) -> Self {
        Error::NameTooLong { len: e.len }
    }
}

/// Result with the cfsr-core [`Error`].
pub type Result<T> = core::result::Result<T, Error>;
