//! The one error type of the URDF loader: a single line naming the culprit.

use std::fmt;
use std::path::PathBuf;

/// What a [`UrdfError`] is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UrdfSubject {
    /// The document as a whole (not XML, not a `<robot>`, ...).
    Document,
    /// A file that could not be read.
    File(PathBuf),
    /// The robot as a whole (no links, several roots), by its `<robot name>`.
    Robot(String),
    /// A `<link>`, by name.
    Link(String),
    /// A `<joint>`, by name.
    Joint(String),
    /// A resource URI such as `package://pkg/meshes/a.stl`.
    Resource(String),
}

/// Why a URDF could not be loaded (or a resource not resolved).
///
/// Displays as one line that names the offending link or joint, for example
/// ``URDF link `forearm`: inertia is not positive definite``.
#[derive(Debug)]
pub struct UrdfError {
    subject: UrdfSubject,
    message: String,
    source: Option<Box<dyn std::error::Error + Send + Sync + 'static>>,
}

impl UrdfError {
    pub(crate) fn new(subject: UrdfSubject, message: impl Into<String>) -> Self {
        Self { subject, message: message.into(), source: None }
    }

    pub(crate) fn with_source(mut self, source: impl std::error::Error + Send + Sync + 'static) -> Self {
        self.source = Some(Box::new(source));
        self
    }

    pub(crate) fn link(name: &str, message: impl Into<String>) -> Self {
        Self::new(UrdfSubject::Link(name.to_owned()), message)
    }

    pub(crate) fn joint(name: &str, message: impl Into<String>) -> Self {
        Self::new(UrdfSubject::Joint(name.to_owned()), message)
    }

    pub(crate) fn robot(name: &str, message: impl Into<String>) -> Self {
        Self::new(UrdfSubject::Robot(name.to_owned()), message)
    }

    /// A cfsr-core error raised while building `subject`, reworded without repeating the name.
    pub(crate) fn core(subject: UrdfSubject, error: cfsr_core::Error) -> Self {
        Self::new(subject, describe_core(&error)).with_source(error)
    }

    /// What the error is about.
    pub fn subject(&self) -> &UrdfSubject {
        &self.subject
    }

    /// The link the error names, if it is about a link.
    pub fn link_name(&self) -> Option<&str> {
        match &self.subject {
            UrdfSubject::Link(n) => Some(n),
            _ => None,
        }
    }

    /// The joint the error names, if it is about a joint.
    pub fn joint_name(&self) -> Option<&str> {
        match &self.subject {
            UrdfSubject::Joint(n) => Some(n),
            _ => None,
        }
    }

    /// The message without the subject prefix.
    pub fn message(&self) -> &str {
        &self.message
    }
}

/// The message of a cfsr-core error, worded for a URDF element that the prefix already names.
fn describe_core(error: &cfsr_core::Error) -> String {
    use cfsr_core::Error as E;
    match *error {
        E::InvalidMass { mass, .. } if mass < 0.0 => format!("mass {mass} kg is negative"),
        E::InvalidMass { mass, .. } => format!("mass {mass} kg is not a finite number > 0"),
        E::InvalidInertia { defect, .. } => format!("inertia {defect}"),
        E::InvalidAxis { .. } => "axis is zero or not finite".to_owned(),
        E::InvalidLimits { .. } => {
            "inconsistent limits (lower > upper, or a negative or NaN velocity, effort or damping)".to_owned()
        }
        E::InvalidPlacement { .. } => "origin is not finite (xyz or rpy holds NaN or infinity)".to_owned(),
        E::CapacityExceeded { what, max } => {
            let constant = if what == "frames" { "MAX_FRAMES" } else { "MAX_JOINTS" };
            format!("too many {what}: cfsr-core holds at most {max} (cfsr_core::{constant})")
        }
        E::NameTooLong { len } => {
            format!("name is {len} bytes long; cfsr-core stores at most {} bytes", cfsr_core::NAME_CAPACITY)
        }
        E::DuplicateName { name } => format!("name `{name}` is used twice"),
        ref other => other.to_string(),
    }
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.subject {
            UrdfSubject::Document => write!(f, "URDF: {}", self.message),
            UrdfSubject::File(p) => write!(f, "URDF file `{}`: {}", p.display(), self.message),
            UrdfSubject::Robot(n) => write!(f, "URDF robot `{n}`: {}", self.message),
            UrdfSubject::Link(n) => write!(f, "URDF link `{n}`: {}", self.message),
            UrdfSubject::Joint(n) => write!(f, "URDF joint `{n}`: {}", self.message),
            UrdfSubject::Resource(u) => write!(f, "URDF resource `{u}`: {}", self.message),
        }
    }
}

impl std::error::Error for UrdfError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source.as_deref().map(|e| e as &(dyn std::error::Error + 'static))
    }
}
