//! URDF mesh visuals for the page: the `<visual><mesh>` list of a URDF and the triangles of a
//! fetched mesh file, both through the facade (`cfsr::urdf` geometry, the `cfsr::mesh` loader
//! the PNG renderer and the Foxglove log use), flattened for JavaScript.

use std::path::Path;

use cfsr::urdf::{load_str_with_geometry, Geometry};
use js_sys::Float32Array;
use serde_json::json;
use wasm_bindgen::prelude::*;

/// The triangle corners of the mesh file `bytes` named `name` (its extension, `.dae`, `.stl`
/// or `.obj` in any case, gives the format), scaled per axis by `scale` (3, the URDF `<mesh
/// scale>`): `x y z` per corner, 9 numbers per triangle, in the mesh's own frame (m). Throws an
/// `Error` naming the file when it is of another format, malformed or holds no triangles.
#[wasm_bindgen]
pub fn mesh_triangles(bytes: &[u8], name: &str, scale: &[f64]) -> Result<Float32Array, JsError> {
    let scale: [f64; 3] =
        scale.try_into().map_err(|_| JsError::new(&format!("scale: expected 3 numbers, got {}", scale.len())))?;
    let mesh = cfsr::mesh::parse_triangles(bytes, Path::new(name), scale)?;
    Ok(Float32Array::from(mesh.corner_positions_m().as_slice()))
}

/// The `<visual>` meshes of the URDF `text`, in URDF link order, as an array of `{link, body,
/// filename, scale, placement}`: the carrying body's index (as in `Robot.from_urdf_string`),
/// the mesh URI as written (`package://`, `file://` or relative), its per-axis scale (3) and
/// its placement mesh → body (16, row-major 4 × 4, m). Other visual shapes are not listed.
#[wasm_bindgen]
pub fn urdf_mesh_visuals(text: &str) -> Result<JsValue, JsError> {
    let (_, links) = load_str_with_geometry(text, None)?;
    let mut out = Vec::new();
    for link in &links {
        for (x, geometry) in &link.visuals {
            if let Geometry::Mesh { filename, scale } = geometry {
                let mut placement = Vec::with_capacity(16);
                crate::robot::push_transform(&mut placement, x);
                out.push(json!({
                    "link": link.link, "body": link.body, "filename": filename, "scale": scale, "placement": placement,
                }));
            }
        }
    }
    js_sys::JSON::parse(&serde_json::Value::Array(out).to_string()).map_err(|_| JsError::new("visual list JSON"))
}
