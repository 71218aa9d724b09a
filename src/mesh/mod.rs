//! Mesh files of URDF geometry — Collada (`.dae`), STL (binary or ASCII) and Wavefront OBJ —
//! read by one loader (the `mesh-loader` crate) for every consumer: the renderer, the
//! Foxglove log and the browser page. A file becomes one indexed [`TriangleMesh`] in the
//! mesh's own frame (m): Collada node transforms and `<unit meter>` are applied (its
//! `<up_axis>` is not), all sub-meshes of a file are merged, normals, colours and textures are
//! dropped (the consumers shade by body class). URIs resolve with
//! [`crate::urdf::package_path`] (see docs/rendering.md#meshes).

mod error;

use std::path::Path;

pub use error::MeshError;

/// Extensions (lower case) that [`load_triangles`] reads.
pub const MESH_EXTENSIONS: [&str; 3] = ["dae", "stl", "obj"];

/// A triangle mesh in its own frame: vertex positions (m, after the URDF `scale`) and
/// counter-clockwise triangles as indices into them (the loader may repeat a position once
/// per triangle corner).
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (m).
    pub vertices_m: Vec<[f32; 3]>,
    /// Triangles: three indices into `vertices_m` each.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// The corners of every triangle (m), in order.
    pub fn corners_m(&self) -> impl Iterator<Item = [[f64; 3]; 3]> + '_ {
        self.triangles.iter().map(|t| t.map(|i| self.vertices_m[i as usize].map(f64::from)))
    }

    /// The axis-aligned bounds (m) of the vertices that triangles use: `(min, max)`.
    pub fn bounds_m(&self) -> ([f64; 3], [f64; 3]) {
        self.corners_m().flatten().fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(lo, hi), p| {
            (core::array::from_fn(|k| lo[k].min(p[k])), core::array::from_fn(|k| hi[k].max(p[k])))
        })
    }

    /// The triangle corners flattened as `x y z` per corner, 9 numbers per triangle (m): the
    /// layout a GPU vertex buffer (or a JavaScript `Float32Array`) takes.
    pub fn corner_positions_m(&self) -> Vec<f32> {
        self.triangles.iter().flat_map(|t| t.iter().flat_map(|&i| self.vertices_m[i as usize])).collect()
    }

    /// The mesh as a binary STL file (80-byte header, triangle count, face normal and three
    /// corners per triangle, little-endian `f32`), e.g. for a Foxglove `ModelPrimitive`.
    pub fn to_binary_stl(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(84 + 50 * self.triangles.len());
        let mut header = [0u8; 80];
        header[..16].copy_from_slice(b"cfsr binary STL ");
        out.extend(header);
        out.extend(u32::try_from(self.triangles.len()).unwrap_or(u32::MAX).to_le_bytes());
        for c in self.corners_m().take(u32::MAX as usize) {
            let e1 = [c[1][0] - c[0][0], c[1][1] - c[0][1], c[1][2] - c[0][2]];
            let e2 = [c[2][0] - c[0][0], c[2][1] - c[0][1], c[2][2] - c[0][2]];
            let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let n = if len > 0.0 { n.map(|x| x / len) } else { [0.0; 3] };
            for x in n.iter().chain(c.iter().flatten()) {
                out.extend((*x as f32).to_le_bytes());
            }
            out.extend([0u8; 2]);
        }
        out
    }
}

/// Whether `path` has an extension [`load_triangles`] reads (`.dae`, `.stl`, `.obj`, any case).
pub fn is_mesh_file(path: &Path) -> bool {
    extension(path).is_some_and(|e| MESH_EXTENSIONS.contains(&e.as_str()))
}

/// The lower-case extension of `path`.
fn extension(path: &Path) -> Option<String> {
    path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase)
}

/// Reads the mesh file at `path` (format from its extension) and scales it per axis (URDF
/// `<mesh scale>`).
pub fn load_triangles(path: &Path, scale: [f64; 3]) -> Result<TriangleMesh, MeshError> {
    if !is_mesh_file(path) {
        return Err(MeshError::Unsupported { path: path.to_owned(), extension: extension(path).unwrap_or_default() });
    }
    let bytes = std::fs::read(path).map_err(|source| MeshError::Read { path: path.to_owned(), source })?;
    parse_triangles(&bytes, path, scale)
}

/// Parses the bytes of a mesh file named `path` (the name gives the format and, for OBJ, the
/// directory of its material files, which are not needed) and scales it per axis.
pub fn parse_triangles(bytes: &[u8], path: &Path, scale: [f64; 3]) -> Result<TriangleMesh, MeshError> {
    let loader = mesh_loader::Loader::default();
    let parsed = match extension(path).as_deref() {
        Some("dae") => loader.load_collada_from_slice(bytes, path),
        Some("stl") => loader.load_stl_from_slice(bytes, path),
        Some("obj") => loader.load_obj_from_slice(bytes, path),
        other => {
            return Err(MeshError::Unsupported {
                path: path.to_owned(),
                extension: other.unwrap_or_default().to_owned(),
            })
        }
    };
    let scene = parsed.map_err(|source| MeshError::Parse { path: path.to_owned(), source })?;
    let mut mesh = TriangleMesh { vertices_m: Vec::new(), triangles: Vec::new() };
    for part in &scene.meshes {
        let offset =
            u32::try_from(mesh.vertices_m.len()).map_err(|_| MeshError::FaceIndex { path: path.to_owned() })?;
        let count = part.vertices.len();
        for face in &part.faces {
            if face.iter().any(|&i| i as usize >= count) {
                return Err(MeshError::FaceIndex { path: path.to_owned() });
            }
            let shifted = face.map(|i| i.checked_add(offset));
            match shifted {
                [Some(a), Some(b), Some(c)] => mesh.triangles.push([a, b, c]),
                _ => return Err(MeshError::FaceIndex { path: path.to_owned() }),
            }
        }
        mesh.vertices_m
            .extend(part.vertices.iter().map(|v| core::array::from_fn(|k| (f64::from(v[k]) * scale[k]) as f32)));
    }
    if mesh.triangles.is_empty() {
        return Err(MeshError::NoTriangles { path: path.to_owned() });
    }
    if !mesh.vertices_m.iter().flatten().all(|x| x.is_finite()) || !scale.iter().all(|s| s.is_finite()) {
        return Err(MeshError::NonFinite { path: path.to_owned() });
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One triangle per format with a known bound; binary and ASCII STL, OBJ polygons fanned.
    #[test]
    fn every_format_loads_through_one_loader() {
        let ascii = "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 2 0.5\n  endloop\n endfacet\nendsolid x\n";
        let stl = parse_triangles(ascii.as_bytes(), Path::new("a.STL"), [1.0, 1.0, 2.0]).unwrap();
        assert_eq!(stl.triangles.len(), 1);
        assert_eq!(stl.bounds_m(), ([0.0; 3], [1.0, 2.0, 1.0]));
        let binary = stl.to_binary_stl();
        assert_eq!(binary.len(), 84 + 50);
        let again = parse_triangles(&binary, Path::new("b.stl"), [1.0; 3]).unwrap();
        assert_eq!(again.corner_positions_m(), stl.corner_positions_m());
        // The face normal of the written STL: (1,0,0) x (0,2,1) = (0,-1,2)/sqrt(5).
        let nz = f32::from_le_bytes([binary[92], binary[93], binary[94], binary[95]]);
        assert!((f64::from(nz) - 2.0 / 5f64.sqrt()).abs() < 1e-6, "{nz}");
        let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 3\nf 1 2 3 4\n";
        let quad = parse_triangles(obj.as_bytes(), Path::new("q.obj"), [1.0; 3]).unwrap();
        assert_eq!(quad.triangles.len(), 2);
        assert_eq!(quad.bounds_m(), ([0.0; 3], [1.0, 1.0, 3.0]));
    }

    /// The Collada fixture: a 10 cm cube written in centimetres, standing on z = 0, on a node
    /// turned 90° about x (then scaled 2 along z by the URDF scale).
    #[test]
    fn collada_units_and_node_transforms_apply() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/meshes/cube_cm.dae");
        let cube = load_triangles(&path, [1.0, 1.0, 2.0]).unwrap();
        assert_eq!(cube.triangles.len(), 12);
        let (lo, hi) = cube.bounds_m();
        let expected = ([-0.05, -0.1, -0.1], [0.05, 0.0, 0.1]);
        for k in 0..3 {
            assert!((lo[k] - expected.0[k]).abs() < 1e-7 && (hi[k] - expected.1[k]).abs() < 1e-7, "{lo:?} {hi:?}");
        }
    }

    #[test]
    fn unreadable_and_empty_meshes_are_errors() {
        let missing = std::env::temp_dir().join("cfsr_mesh_missing.stl");
        let err = load_triangles(&missing, [1.0; 3]).unwrap_err();
        assert!(matches!(err, MeshError::Read { .. }) && err.to_string().contains("cannot be read"), "{err}");
        assert!(std::error::Error::source(&err).is_some_and(|s| s.is::<std::io::Error>()));
        let err = load_triangles(Path::new("part.3ds"), [1.0; 3]).unwrap_err();
        assert!(matches!(&err, MeshError::Unsupported { extension, .. } if extension == "3ds"), "{err}");
        assert!(matches!(
            parse_triangles(b"v 0 0 0\n", Path::new("e.obj"), [1.0; 3]),
            Err(MeshError::NoTriangles { .. })
        ));
        assert!(matches!(
            parse_triangles(b"<COLLADA><bad", Path::new("x.dae"), [1.0; 3]),
            Err(MeshError::Parse { .. })
        ));
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        assert!(matches!(
            parse_triangles(obj, Path::new("s.obj"), [f64::NAN, 1.0, 1.0]),
            Err(MeshError::NonFinite { .. })
        ));
    }
}
