//! [`RenderError`]: why a robot could not be prepared for drawing or a configuration could
//! not be read, as one line.

use std::fmt;

use cfsr_viz::VizError;

use crate::mesh::MeshError;
use crate::urdf::UrdfError;

/// Why a robot, a shape or a configuration could not be prepared for drawing.
#[derive(Debug)]
pub enum RenderError {
    /// The dynamics core refused the model or configuration.
    Core(cfsr_core::Error),
    /// The renderer refused the shapes.
    Viz(VizError),
    /// The URDF could not be loaded, or a mesh path not resolved.
    Urdf(UrdfError),
    /// A geometry dimension that is not a positive finite number.
    NotPositive {
        /// Which dimension, e.g. `radius`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A mesh file could not be read or parsed.
    Mesh(MeshError),
    /// Degrees given with a full `q` (they apply to joint positions only).
    DegreesOnFullQ,
    /// A configuration of neither `nq` nor one-per-joint numbers.
    ConfigurationLength {
        /// Numbers given.
        got: usize,
        /// The full `q` length.
        nq: usize,
        /// The joint count.
        n_joints: usize,
    },
    /// A word that is not a finite number.
    NotANumber {
        /// What was being read (e.g. `--camera`).
        what: String,
        /// The word.
        word: String,
    },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Core(e) => write!(f, "{e}"),
            Self::Viz(e) => write!(f, "{e}"),
            Self::Urdf(e) => write!(f, "{e}"),
            Self::NotPositive { what, value } => write!(f, "{what} {value} is not positive"),
            Self::Mesh(e) => write!(f, "{e}"),
            Self::DegreesOnFullQ => {
                f.write_str("degrees apply to joint positions only (give one number per joint), not to a full q")
            }
            Self::ConfigurationLength { got, nq, n_joints } => {
                write!(f, "configuration has {got} numbers; expected {nq} (the full q) or {n_joints} (one per joint)")
            }
            Self::NotANumber { what, word } => write!(f, "{what}: `{word}` is not a finite number"),
        }
    }
}

impl std::error::Error for RenderError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Core(e) => Some(e),
            Self::Viz(e) => Some(e),
            Self::Urdf(e) => Some(e),
            Self::Mesh(e) => Some(e),
            _ => None,
        }
    }
}

impl From<cfsr_core::Error> for RenderError {
    /// The core refused the model or configuration.
    fn from(e: cfsr_core::Error) -> Self {
        Self::Core(e)
    }
}

impl From<VizError> for RenderError {
    /// The renderer refused the shapes.
    fn from(e: VizError) -> Self {
        Self::Viz(e)
    }
}

impl From<MeshError> for RenderError {
    /// A mesh file failed.
    fn from(e: MeshError) -> Self {
        Self::Mesh(e)
    }
}

impl From<UrdfError> for RenderError {
    /// The URDF or a mesh path failed.
    fn from(e: UrdfError) -> Self {
        Self::Urdf(e)
    }
}

#[cfg(test)]
mod tests {
    use super::RenderError;
    use crate::render::{parse_configuration, parse_numbers};

    #[test]
    fn bad_configurations_name_what_is_wrong() {
        let model = cfsr_core::robots::default_servicer().unwrap();
        let (nq, n) = (model.nq(), model.n_joints());
        let err = parse_numbers("1, [2] nan", "--q").unwrap_err();
        assert!(matches!(&err, RenderError::NotANumber { word, .. } if word == "nan"), "{err:?}");
        assert_eq!(err.to_string(), "--q: `nan` is not a finite number");
        let err = parse_configuration(&model, "1 2", false).unwrap_err();
        assert!(matches!(err, RenderError::ConfigurationLength { got: 2, .. }), "{err:?}");
        assert_eq!(
            err.to_string(),
            format!("configuration has 2 numbers; expected {nq} (the full q) or {n} (one per joint)")
        );
        let full = vec!["0"; nq].join(" ");
        assert!(matches!(parse_configuration(&model, &full, true), Err(RenderError::DegreesOnFullQ)));
        // A full q whose base quaternion is zero: refused by the core (the error's source).
        let err = parse_configuration(&model, &full, false).unwrap_err();
        assert!(matches!(err, RenderError::Core(_)), "{err:?}");
        assert!(std::error::Error::source(&err).is_some());
        let joints = vec!["90"; n].join(",");
        let q = parse_configuration(&model, &joints, true).unwrap();
        assert!((q[nq - 1] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
