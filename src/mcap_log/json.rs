//! The JSON text of the Foxglove messages written at every logged step (`/tf`, `/markers`,
//! `/trail`, `/arrows`), written straight into the log's message buffer: the keys are literal
//! bytes, the numbers and strings go through serde_json's own formatter (shortest round-trip
//! floats, `null` for a non-finite number, the same string escapes), so the text is byte for
//! byte what serde_json writes for the types' `Serialize` implementations (checked by the tests
//! below), without serde's per-field key escaping. Lists that the step messages leave empty
//! (metadata, cubes, cylinders, models) are written by serde.

use serde::Serialize;

use super::foxglove::{
    ArrowPrimitive, Color, Duration, FrameTransform, FrameTransforms, LinePrimitive, Pose, Quaternion, SceneEntity,
    SceneUpdate, SpherePrimitive, Time, Vector3,
};

/// A message that writes its own JSON text (the same bytes as `serde_json::to_writer`).
pub trait WriteJson {
    /// Appends the JSON text of `self` to `out`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error>;
}

/// Appends `value` as serde_json writes it (numbers, strings, booleans, rarely filled lists).
fn value<T: Serialize + ?Sized>(out: &mut Vec<u8>, value: &T) -> Result<(), serde_json::Error> {
    value.serialize(&mut serde_json::Serializer::new(out))
}

/// Appends `[item, item, ...]`.
fn list<T: WriteJson>(out: &mut Vec<u8>, items: &[T]) -> Result<(), serde_json::Error> {
    out.push(b'[');
    for (k, item) in items.iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        item.write_json(out)?;
    }
    out.push(b']');
    Ok(())
}

/// `WriteJson` for a struct of numbers, written `{"first":…,"second":…}` in the field order
/// given (the order of the struct's `Serialize`).
macro_rules! number_object {
    ($type:ty { $first:ident $(, $rest:ident)* }) => {
        impl WriteJson for $type {
            fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
                out.extend_from_slice(concat!("{\"", stringify!($first), "\":").as_bytes());
                value(out, &self.$first)?;
                $(
                    out.extend_from_slice(concat!(",\"", stringify!($rest), "\":").as_bytes());
                    value(out, &self.$rest)?;
                )*
                out.push(b'}');
                Ok(())
            }
        }
    };
}

number_object!(Time { sec, nsec });
number_object!(Duration { sec, nsec });
number_object!(Vector3 { x, y, z });
number_object!(Quaternion { x, y, z, w });
number_object!(Color { r, g, b, a });

impl WriteJson for Pose {
    /// `{"position":…,"orientation":…}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"position\":");
        self.position.write_json(out)?;
        out.extend_from_slice(b",\"orientation\":");
        self.orientation.write_json(out)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for FrameTransform {
    /// `{"timestamp":…,"parent_frame_id":…,"child_frame_id":…,"translation":…,"rotation":…}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"timestamp\":");
        self.timestamp.write_json(out)?;
        out.extend_from_slice(b",\"parent_frame_id\":");
        value(out, &self.parent_frame_id)?;
        out.extend_from_slice(b",\"child_frame_id\":");
        value(out, &self.child_frame_id)?;
        out.extend_from_slice(b",\"translation\":");
        self.translation.write_json(out)?;
        out.extend_from_slice(b",\"rotation\":");
        self.rotation.write_json(out)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for FrameTransforms {
    /// `{"transforms":[…]}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"transforms\":");
        list(out, &self.transforms)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for SpherePrimitive {
    /// `{"pose":…,"size":…,"color":…}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"pose\":");
        self.pose.write_json(out)?;
        out.extend_from_slice(b",\"size\":");
        self.size.write_json(out)?;
        out.extend_from_slice(b",\"color\":");
        self.color.write_json(out)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for ArrowPrimitive {
    /// `{"pose":…,"shaft_length":…,"shaft_diameter":…,"head_length":…,"head_diameter":…,"color":…}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"pose\":");
        self.pose.write_json(out)?;
        out.extend_from_slice(b",\"shaft_length\":");
        value(out, &self.shaft_length)?;
        out.extend_from_slice(b",\"shaft_diameter\":");
        value(out, &self.shaft_diameter)?;
        out.extend_from_slice(b",\"head_length\":");
        value(out, &self.head_length)?;
        out.extend_from_slice(b",\"head_diameter\":");
        value(out, &self.head_diameter)?;
        out.extend_from_slice(b",\"color\":");
        self.color.write_json(out)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for LinePrimitive {
    /// `{"type":…,"pose":…,"thickness":…,"scale_invariant":…,"points":[…],"color":…,"colors":[…],"indices":[…]}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"type\":");
        value(out, &self.line_type)?;
        out.extend_from_slice(b",\"pose\":");
        self.pose.write_json(out)?;
        out.extend_from_slice(b",\"thickness\":");
        value(out, &self.thickness)?;
        out.extend_from_slice(b",\"scale_invariant\":");
        value(out, &self.scale_invariant)?;
        out.extend_from_slice(b",\"points\":");
        list(out, &self.points)?;
        out.extend_from_slice(b",\"color\":");
        self.color.write_json(out)?;
        out.extend_from_slice(b",\"colors\":");
        list(out, &self.colors)?;
        out.extend_from_slice(b",\"indices\":");
        value(out, &self.indices)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for SceneEntity {
    /// `{"timestamp":…,"frame_id":…,"id":…,"lifetime":…,"frame_locked":…,"metadata":[…],
    /// "arrows":[…],"cubes":[…],"spheres":[…],"cylinders":[…],"lines":[…],"triangles":[],
    /// "texts":[],"models":[…]}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"timestamp\":");
        self.timestamp.write_json(out)?;
        out.extend_from_slice(b",\"frame_id\":");
        value(out, &self.frame_id)?;
        out.extend_from_slice(b",\"id\":");
        value(out, &self.id)?;
        out.extend_from_slice(b",\"lifetime\":");
        self.lifetime.write_json(out)?;
        out.extend_from_slice(b",\"frame_locked\":");
        value(out, &self.frame_locked)?;
        out.extend_from_slice(b",\"metadata\":");
        value(out, &self.metadata)?;
        out.extend_from_slice(b",\"arrows\":");
        list(out, &self.arrows)?;
        out.extend_from_slice(b",\"cubes\":");
        value(out, &self.cubes)?;
        out.extend_from_slice(b",\"spheres\":");
        list(out, &self.spheres)?;
        out.extend_from_slice(b",\"cylinders\":");
        value(out, &self.cylinders)?;
        out.extend_from_slice(b",\"lines\":");
        list(out, &self.lines)?;
        out.extend_from_slice(b",\"triangles\":[],\"texts\":[],\"models\":");
        value(out, &self.models)?;
        out.push(b'}');
        Ok(())
    }
}

impl WriteJson for SceneUpdate {
    /// `{"deletions":[],"entities":[…]}`.
    fn write_json(&self, out: &mut Vec<u8>) -> Result<(), serde_json::Error> {
        out.extend_from_slice(b"{\"deletions\":[],\"entities\":");
        list(out, &self.entities)?;
        out.push(b'}');
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mcap_log::foxglove::{CubePrimitive, CylinderPrimitive, EmptyList, KeyValuePair, ModelPrimitive};

    /// The text of `m` by [`WriteJson`].
    fn text<T: WriteJson>(m: &T) -> String {
        let mut out = Vec::new();
        m.write_json(&mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    /// Numbers that exercise the float formatting: signed zero, integers, extremes, non-finite.
    const NUMBERS: [f64; 10] = [0.0, -0.0, 1.0, -2.5e-7, 1e300, 5e-324, 0.1 + 0.2, f64::NAN, f64::INFINITY, 123456.789];

    fn v(k: usize) -> Vector3 {
        Vector3 { x: NUMBERS[k % 10], y: NUMBERS[(k + 3) % 10], z: NUMBERS[(k + 7) % 10] }
    }

    fn color(k: usize) -> Color {
        Color { r: NUMBERS[k % 10], g: 0.5, b: NUMBERS[(k + 1) % 10], a: 1.0 }
    }

    fn pose(k: usize) -> Pose {
        let q = Quaternion { x: NUMBERS[k % 10], y: -0.5, z: NUMBERS[(k + 2) % 10], w: 0.75 };
        Pose { position: v(k), orientation: q }
    }

    #[test]
    fn frame_transforms_match_serde_json_byte_for_byte() {
        // Names with characters JSON escapes (quote, backslash, control characters) and non-ASCII.
        let names = ["lvlh", "a\"b\\c", "tab\there\nnl", "\u{1}\u{1f}\u{7f}", "ünïcødé ☄"];
        let transforms = (0..names.len())
            .map(|k| FrameTransform {
                timestamp: Time { sec: u32::MAX - k as u32, nsec: 999_999_999 - k as u32 },
                parent_frame_id: names[k].to_owned(),
                child_frame_id: names[(k + 1) % names.len()].to_owned(),
                translation: v(k),
                rotation: pose(k + 1).orientation,
            })
            .collect();
        for m in [FrameTransforms { transforms }, FrameTransforms { transforms: Vec::new() }] {
            assert_eq!(text(&m), serde_json::to_string(&m).unwrap());
        }
    }

    #[test]
    fn scene_updates_match_serde_json_byte_for_byte() {
        let stamp = Time { sec: 1_700_000_000, nsec: 20_000_000 };
        let mut full = SceneEntity::new(stamp, "base \"bus\"", "id/é");
        full.lifetime = Duration { sec: -3, nsec: 7 };
        full.frame_locked = false;
        full.metadata.push(KeyValuePair { key: "force_n".into(), value: "1.5\n".into() });
        full.arrows = (0..3)
            .map(|k| ArrowPrimitive {
                pose: pose(k),
                shaft_length: NUMBERS[k],
                shaft_diameter: 0.02,
                head_length: NUMBERS[k + 4],
                head_diameter: 0.05,
                color: color(k),
            })
            .collect();
        full.cubes.push(CubePrimitive { pose: pose(4), size: v(5), color: color(6) });
        full.spheres = (0..2).map(|k| SpherePrimitive { pose: pose(k), size: v(k + 1), color: color(k) }).collect();
        full.cylinders.push(CylinderPrimitive {
            pose: pose(7),
            size: v(8),
            bottom_scale: 1.0,
            top_scale: 0.25,
            color: color(9),
        });
        full.lines.push(LinePrimitive {
            line_type: 2,
            pose: pose(3),
            thickness: 2.0,
            scale_invariant: true,
            points: (0..12).map(v).collect(),
            color: color(2),
            colors: (0..4).map(color).collect(),
            indices: vec![0, 7, u32::MAX],
        });
        full.models.push(ModelPrimitive {
            pose: pose(5),
            scale: v(1),
            color: color(3),
            override_color: true,
            url: String::new(),
            media_type: "model/stl".into(),
            data: "c29saWQ=".into(),
        });
        let empty = SceneEntity::new(stamp, "lvlh", "grasp_point");
        for entities in [vec![full, empty], Vec::new()] {
            let update = SceneUpdate { deletions: EmptyList, entities };
            assert_eq!(text(&update), serde_json::to_string(&update).unwrap());
        }
    }
}
