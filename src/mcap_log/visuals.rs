//! The URDF's `<visual>` geometry as Foxglove primitives: meshes as `ModelPrimitive`s with
//! the triangles embedded as binary STL (every format the mesh loader reads — Collada, STL,
//! OBJ — goes through [`crate::mesh::load_triangles`], so Foxglove needs no file access),
//! boxes, cylinders and spheres as the matching primitives.
//!
//! A body is drawn from its visuals only when every visual of it converts (a capsule or a
//! mesh that does not load keeps the body's inertia shapes of [`super::scene`]).

use std::path::{Path, PathBuf};

use super::foxglove::{
    base64, Color, CubePrimitive, CylinderPrimitive, ModelPrimitive, Pose, Quaternion, SceneEntity, SpherePrimitive,
    Vector3,
};
use crate::core::spatial::Se3;
use crate::urdf::{Geometry, LinkGeometry};

/// A mesh file a visual uses: its URI as the URDF writes it and the file it resolves to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshFile {
    /// The URI in the URDF (`package://…`, `file://…` or a path).
    pub uri: String,
    /// The resolved file.
    pub path: PathBuf,
}

/// The visuals of one body, converted.
#[derive(Clone, Debug, Default)]
pub struct BodyVisuals {
    /// Embedded meshes.
    pub models: Vec<ModelPrimitive>,
    /// Boxes.
    pub cubes: Vec<CubePrimitive>,
    /// Cylinders.
    pub cylinders: Vec<CylinderPrimitive>,
    /// Spheres.
    pub spheres: Vec<SpherePrimitive>,
    /// The mesh files used.
    pub meshes: Vec<MeshFile>,
}

impl BodyVisuals {
    /// Moves the primitives into `entity` (replacing none of its other lists).
    pub fn fill(self, entity: &mut SceneEntity) {
        entity.models = self.models;
        entity.cubes = self.cubes;
        entity.cylinders = self.cylinders;
        entity.spheres = self.spheres;
    }
}

/// The pose of a shape placed at `m` in its body frame.
fn pose_of(m: &Se3) -> Pose {
    Pose { position: Vector3::from(&m.translation), orientation: Quaternion::from_rotation(&m.rotation) }
}

/// Converts the visuals of body `body` (all links merged into it) with `color`; `None` if the
/// body has no visual or one of them does not convert. `urdf_dir` resolves relative mesh URIs.
pub fn body_visuals(links: &[LinkGeometry], body: usize, urdf_dir: Option<&Path>, color: Color) -> Option<BodyVisuals> {
    let mut out = BodyVisuals::default();
    let visuals = links.iter().filter(|l| l.body == body).flat_map(|l| l.visuals.iter());
    let mut any = false;
    for (m, geometry) in visuals {
        any = true;
        let pose = pose_of(m);
        match geometry {
            Geometry::Box { size } => out.cubes.push(CubePrimitive { pose, size: Vector3::from(*size), color }),
            Geometry::Sphere { radius } => {
                let d = 2.0 * radius;
                out.spheres.push(SpherePrimitive { pose, size: Vector3 { x: d, y: d, z: d }, color });
            }
            Geometry::Cylinder { radius, length } => out.cylinders.push(CylinderPrimitive {
                pose,
                size: Vector3 { x: 2.0 * radius, y: 2.0 * radius, z: *length },
                bottom_scale: 1.0,
                top_scale: 1.0,
                color,
            }),
            Geometry::Capsule { .. } => return None,
            Geometry::Mesh { filename, scale } => {
                let path = crate::urdf::package_path(filename, urdf_dir, &[]).ok()?;
                let mesh = crate::mesh::load_triangles(&path, [1.0; 3]).ok()?;
                out.models.push(ModelPrimitive {
                    pose,
                    scale: Vector3::from(*scale),
                    color,
                    override_color: true,
                    url: String::new(),
                    media_type: "model/stl".into(),
                    data: base64(&mesh.to_binary_stl()),
                });
                out.meshes.push(MeshFile { uri: filename.clone(), path });
            }
        }
    }
    any.then_some(out)
}
