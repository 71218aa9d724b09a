//! The Foxglove message types cfsr writes, as serde structs whose JSON matches the Foxglove
//! SDK's `foxglove.*` JSON Schemas (field names, nesting, every required field present).

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3 as NVector3};
use serde::{Serialize, Serializer};

use crate::core::spatial::Se3;

/// A timestamp (`time`): whole seconds and nanoseconds, as Foxglove's `Time`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, `0..1_000_000_000`.
    pub nsec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after the log origin.
    pub fn from_nanos(ns: u64) -> Self {
        Self { sec: (ns / 1_000_000_000) as u32, nsec: (ns % 1_000_000_000) as u32 }
    }
}

/// A duration (`duration`); zero means "forever" for a scene entity's lifetime.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, `0..1_000_000_000`.
    pub nsec: u32,
}

/// `foxglove.Vector3` (also `foxglove.Point3`, same fields).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Vector3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

impl From<&NVector3<f64>> for Vector3 {
    fn from(v: &NVector3<f64>) -> Self {
        Self { x: v.x, y: v.y, z: v.z }
    }
}

impl From<[f64; 3]> for Vector3 {
    fn from(v: [f64; 3]) -> Self {
        Self { x: v[0], y: v[1], z: v[2] }
    }
}

/// `foxglove.Quaternion`, Hamilton, `[x, y, z, w]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Quaternion {
    /// x (i) component.
    pub x: f64,
    /// y (j) component.
    pub y: f64,
    /// z (k) component.
    pub z: f64,
    /// w (scalar) component.
    pub w: f64,
}

impl Quaternion {
    /// The identity rotation.
    pub const IDENTITY: Quaternion = Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 };

    /// The unit quaternion of an orthonormal rotation matrix (child → parent components).
    pub fn from_rotation(r: &Matrix3<f64>) -> Self {
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
        let c = q.quaternion().coords; // [i, j, k, w]
        Self { x: c[0], y: c[1], z: c[2], w: c[3] }
    }
}

/// `foxglove.Pose`: position and orientation of a primitive in its entity's frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pose {
    /// Position (m).
    pub position: Vector3,
    /// Orientation (primitive axes → frame axes).
    pub orientation: Quaternion,
}

impl Pose {
    /// A pose at `position` with identity orientation.
    pub fn at(position: Vector3) -> Self {
        Self { position, orientation: Quaternion::IDENTITY }
    }
}

/// `foxglove.Color`, components in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha (1 = opaque).
    pub a: f64,
}

/// `foxglove.FrameTransform`: the pose of `child_frame_id` in `parent_frame_id` (translation =
/// child origin in parent components, rotation = child axes → parent axes).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameTransform {
    /// Time of the transform.
    pub timestamp: Time,
    /// Parent frame name.
    pub parent_frame_id: String,
    /// Child frame name.
    pub child_frame_id: String,
    /// Child origin in the parent frame (m).
    pub translation: Vector3,
    /// Child orientation in the parent frame.
    pub rotation: Quaternion,
}

impl FrameTransform {
    /// The transform of a placement `parent_M_child` at `timestamp`.
    pub fn from_placement(timestamp: Time, parent: &str, child: &str, m: &Se3) -> Self {
        Self {
            timestamp,
            parent_frame_id: parent.to_owned(),
            child_frame_id: child.to_owned(),
            translation: Vector3::from(&m.translation),
            rotation: Quaternion::from_rotation(&m.rotation),
        }
    }

    /// Moves the transform to the placement `parent_M_child` at `timestamp` (frames unchanged).
    pub fn set_placement(&mut self, timestamp: Time, m: &Se3) {
        self.timestamp = timestamp;
        self.translation = Vector3::from(&m.translation);
        self.rotation = Quaternion::from_rotation(&m.rotation);
    }
}

/// `foxglove.FrameTransforms`: a batch of transforms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameTransforms {
    /// The transforms.
    pub transforms: Vec<FrameTransform>,
}

/// `foxglove.KeyValuePair`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `foxglove.CubePrimitive`: a box centred at `pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CubePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Edge lengths along the box axes (m).
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.SpherePrimitive`: an ellipsoid centred at `pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpherePrimitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Diameters along the axes (m).
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`: a cylinder along its local z axis, centred at `pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CylinderPrimitive {
    /// Centre and orientation (flat faces perpendicular to local z).
    pub pose: Pose,
    /// Bounding box: diameters along x, y and the length along z (m).
    pub size: Vector3,
    /// Bottom-face diameter as a fraction of the bounding box (1 = cylinder).
    pub bottom_scale: f64,
    /// Top-face diameter as a fraction of the bounding box (1 = cylinder).
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.LinePrimitive` (`type` 0 = strip, 1 = loop, 2 = list).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinePrimitive {
    /// Line type: 0 strip, 1 loop, 2 list.
    #[serde(rename = "type")]
    pub line_type: u8,
    /// Origin of the points.
    pub pose: Pose,
    /// Thickness (m, or px when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in screen pixels.
    pub scale_invariant: bool,
    /// The points (m).
    pub points: Vec<Vector3>,
    /// Colour of the whole line.
    pub color: Color,
    /// Per-point colours (empty: `color` for all).
    pub colors: Vec<Color>,
    /// Indices into `points` (empty: all in order).
    pub indices: Vec<u32>,
}

/// `foxglove.ArrowPrimitive`: an arrow from `pose.position` along the pose's local +x axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ArrowPrimitive {
    /// Tail position and orientation (the arrow points along local +x).
    pub pose: Pose,
    /// Shaft length (m).
    pub shaft_length: f64,
    /// Shaft diameter (m).
    pub shaft_diameter: f64,
    /// Head length (m).
    pub head_length: f64,
    /// Head diameter (m).
    pub head_diameter: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.ModelPrimitive` with embedded data (JSON: base64 text).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelPrimitive {
    /// Origin of the model in the entity frame.
    pub pose: Pose,
    /// Scale along the model axes.
    pub scale: Vector3,
    /// Colour used when `override_color`.
    pub color: Color,
    /// Whether `color` replaces the model's own materials.
    pub override_color: bool,
    /// URL of the model (empty: `data` is embedded).
    pub url: String,
    /// Media type of `data` (`model/stl`, `model/obj`, `model/gltf-binary`).
    pub media_type: String,
    /// The model file, base64-encoded.
    pub data: String,
}

/// The standard base64 encoding (RFC 4648, with padding) of `bytes`, as JSON carries `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (k, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> shift) as usize & 63] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A list the schema requires but cfsr never fills (deletions, triangles, texts): always
/// serialises as `[]`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EmptyList;

impl Serialize for EmptyList {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        s.serialize_seq(Some(0))?.end()
    }
}

/// `foxglove.SceneEntity`: primitives sharing one frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneEntity {
    /// Time of the entity.
    pub timestamp: Time,
    /// Frame the primitives are expressed in.
    pub frame_id: String,
    /// Identifier; an entity replaces an earlier one with the same id on the same topic.
    pub id: String,
    /// Lifetime (zero: until replaced).
    pub lifetime: Duration,
    /// Whether the entity follows `frame_id` as it moves (true) or stays where it was drawn.
    pub frame_locked: bool,
    /// Extra key/value information shown by Foxglove.
    pub metadata: Vec<KeyValuePair>,
    /// Arrow primitives.
    pub arrows: Vec<ArrowPrimitive>,
    /// Cube primitives.
    pub cubes: Vec<CubePrimitive>,
    /// Sphere primitives.
    pub spheres: Vec<SpherePrimitive>,
    /// Cylinder primitives.
    pub cylinders: Vec<CylinderPrimitive>,
    /// Line primitives.
    pub lines: Vec<LinePrimitive>,
    /// Triangle-list primitives (none).
    pub triangles: EmptyList,
    /// Text primitives (none).
    pub texts: EmptyList,
    /// Model primitives.
    pub models: Vec<ModelPrimitive>,
}

impl SceneEntity {
    /// A permanent, frame-locked entity without primitives.
    pub fn new(timestamp: Time, frame_id: &str, id: &str) -> Self {
        Self {
            timestamp,
            frame_id: frame_id.to_owned(),
            id: id.to_owned(),
            lifetime: Duration::default(),
            frame_locked: true,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: EmptyList,
            texts: EmptyList,
            models: Vec::new(),
        }
    }
}

/// `foxglove.SceneUpdate`: entities to add or replace.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Deletions (none: entities are replaced by id).
    pub deletions: EmptyList,
    /// Entities to add or replace.
    pub entities: Vec<SceneEntity>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_of_a_rotation_about_z_by_90_degrees() {
        let r = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let q = Quaternion::from_rotation(&r);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((q.x).abs() < 1e-15 && (q.y).abs() < 1e-15);
        assert!((q.z.abs() - h).abs() < 1e-15 && (q.w.abs() - h).abs() < 1e-15 && q.z * q.w > 0.0);
    }

    #[test]
    fn base64_matches_rfc_4648_test_vectors() {
        let vectors =
            [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("fooba", "Zm9vYmE=")];
        for (plain, encoded) in vectors {
            assert_eq!(base64(plain.as_bytes()), encoded, "{plain}");
        }
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }

    #[test]
    fn time_splits_nanoseconds() {
        assert_eq!(Time::from_nanos(3_250_000_001), Time { sec: 3, nsec: 250_000_001 });
    }

    #[test]
    fn unfilled_lists_serialise_as_empty_arrays() {
        let e = SceneEntity::new(Time::from_nanos(0), "bus", "body/bus");
        let v = serde_json::to_value(&e).unwrap();
        for key in ["arrows", "triangles", "texts", "models", "cubes", "metadata"] {
            assert_eq!(v[key], serde_json::json!([]), "{key}");
        }
    }
}
