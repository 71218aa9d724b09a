//! [`MeshError`]: why a mesh file gave no triangles.

use std::fmt;
use std::path::PathBuf;

/// Why a mesh file could not be read or gave no usable triangles (each names the file).
#[derive(Debug)]
pub enum MeshError {
    /// The file could not be read.
    Read {
        /// The mesh file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Neither `.dae`, `.stl` nor `.obj` (the extension, lower case, empty if none).
    Unsupported {
        /// The mesh file.
        path: PathBuf,
        /// Its extension.
        extension: String,
    },
    /// The loader rejected the content (its message says where).
    Parse {
        /// The mesh file.
        path: PathBuf,
        /// The loader's error.
        source: std::io::Error,
    },
    /// The file holds no triangles.
    NoTriangles {
        /// The mesh file.
        path: PathBuf,
    },
    /// A face names a vertex the mesh does not have.
    FaceIndex {
        /// The mesh file.
        path: PathBuf,
    },
    /// A coordinate (after scaling) is NaN or infinite.
    NonFinite {
        /// The mesh file.
        path: PathBuf,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { path, source } => write!(f, "mesh `{}` cannot be read: {source}", path.display()),
            Self::Unsupported { path, extension } => write!(
                f,
                "mesh `{}`: format `{extension}` is not supported (Collada .dae, STL and OBJ are)",
                path.display()
            ),
            Self::Parse { path, source } => write!(f, "mesh `{}`: {source}", path.display()),
            Self::NoTriangles { path } => write!(f, "mesh `{}` has no triangles", path.display()),
            Self::FaceIndex { path } => write!(f, "mesh `{}`: a face index is out of range", path.display()),
            Self::NonFinite { path } => write!(f, "mesh `{}` has non-finite coordinates", path.display()),
        }
    }
}

impl std::error::Error for MeshError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Read { source, .. } | Self::Parse { source, .. } => Some(source),
            _ => None,
        }
    }
}
