//! Rendering (feature `viz`, on by default): a robot with its URDF visuals, configurations
//! from text, single frames, PNG sequences of a run, and the `cfsr render` / `cfsr figure4`
//! commands. The drawing itself is [`cfsr_viz`].

use std::path::{Path, PathBuf};

use cfsr_core::{config, kinematics::forward_kinematics, robots::default_servicer, spatial::Se3, Data, Model};
use cfsr_viz::{
    end_effector_frame, robot_scene, Camera, Image, Renderer, RobotVisuals, SceneOptions, Shape, Target, TriMesh, View,
    Visual, VizError, DEFAULT_FOV_Y,
};
use nalgebra::Vector3;

pub use cfsr_viz;

mod error;

pub use error::RenderError;

use crate::urdf::{self, Geometry, LinkGeometry};

/// A robot ready to draw: its model, the shapes of its bodies, and notes on URDF geometry that
/// could not be used (a mesh that is missing or in an unsupported format).
#[derive(Clone, Debug)]
pub struct RenderRobot {
    /// The model.
    pub model: Model,
    /// Shapes of every body.
    pub visuals: RobotVisuals,
    /// One line per geometry element replaced by a fallback.
    pub notes: Vec<String>,
}

impl RenderRobot {
    /// The built-in default servicer (shapes derived from its model: [`cfsr_viz::derived_shapes`]).
    pub fn default_servicer() -> Result<Self, RenderError> {
        let model = default_servicer()?;
        let visuals = RobotVisuals::from_model(&model)?;
        Ok(RenderRobot { model, visuals, notes: Vec::new() })
    }

    /// A URDF file with its visuals (see [`visuals_from_geometry`]).
    pub fn from_urdf_file(path: &Path) -> Result<Self, RenderError> {
        let (model, links) = urdf::load_file_with_geometry(path)?;
        Self::from_geometry(model, &links, path.parent())
    }

    /// URDF text with its visuals; mesh paths are relative to `base_dir`.
    pub fn from_urdf_str(xml: &str, base_dir: Option<&Path>) -> Result<Self, RenderError> {
        let (model, links) = urdf::load_str_with_geometry(xml, base_dir)?;
        Self::from_geometry(model, &links, base_dir)
    }

    /// The URDF file if given, else the default servicer.
    pub fn load(urdf: Option<&Path>) -> Result<Self, RenderError> {
        urdf.map_or_else(Self::default_servicer, Self::from_urdf_file)
    }

    /// `model` drawn with the shapes of `links` ([`visuals_from_geometry`]).
    fn from_geometry(model: Model, links: &[LinkGeometry], base_dir: Option<&Path>) -> Result<Self, RenderError> {
        let (visuals, notes) = visuals_from_geometry(links, base_dir);
        let visuals = RobotVisuals::new(&model, visuals)?;
        Ok(RenderRobot { model, visuals, notes })
    }
}

/// The shapes of URDF links: each link's `<visual>` elements; where one of them cannot be
/// drawn (a mesh that is missing, unreadable or not Collada/STL/OBJ: [`crate::mesh`]), the link's
/// `<collision>` elements instead; where those cannot be drawn either, nothing, so that a
/// body left without any shape gets the capsules derived from its model
/// ([`cfsr_viz::derived_shapes`]). Meshes are resolved by [`urdf::package_path`] (set
/// `CFSR_PACKAGE_PATH` or `ROS_PACKAGE_PATH` for `package://` URIs). Returns the shapes and a
/// note per replaced element.
pub fn visuals_from_geometry(links: &[LinkGeometry], base_dir: Option<&Path>) -> (Vec<Visual>, Vec<String>) {
    let mut visuals = Vec::new();
    let mut notes = Vec::new();
    for link in links {
        let convert = |elements: &[(Se3, Geometry)]| -> Result<Vec<Visual>, RenderError> {
            elements
                .iter()
                .map(|(placement, g)| Ok(Visual { body: link.body, placement: *placement, shape: shape(g, base_dir)? }))
                .collect()
        };
        match convert(&link.visuals) {
            Ok(v) if !v.is_empty() => visuals.extend(v),
            first => {
                let why = first.err().map_or_else(|| "no <visual>".to_owned(), |e| e.to_string());
                match convert(&link.collisions) {
                    Ok(c) if !c.is_empty() => {
                        if !link.visuals.is_empty() {
                            notes.push(format!("link `{}`: {why}; drawing its <collision> geometry", link.link));
                        }
                        visuals.extend(c);
                    }
                    other => {
                        let also = other.err().map_or(String::new(), |e| format!(" (collision: {e})"));
                        notes.push(format!("link `{}`: {why}{also}; drawn from its model", link.link));
                    }
                }
            }
        }
    }
    (visuals, notes)
}

/// The drawable shape of URDF geometry `g` (meshes resolved from `base_dir`).
fn shape(g: &Geometry, base_dir: Option<&Path>) -> Result<Shape, RenderError> {
    let positive = |value: f64, what: &'static str| {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(RenderError::NotPositive { what, value })
        }
    };
    Ok(match g {
        Geometry::Box { size } => {
            for s in size {
                positive(*s, "box size")?;
            }
            Shape::Box { size: Vector3::from(*size) }
        }
        Geometry::Cylinder { radius, length } => {
            Shape::Cylinder { radius: positive(*radius, "radius")?, length: positive(*length, "length")? }
        }
        Geometry::Capsule { radius, length } => {
            let h = 0.5 * positive(*length, "length")?;
            Shape::Capsule {
                a: Vector3::new(0.0, 0.0, -h),
                b: Vector3::new(0.0, 0.0, h),
                radius: positive(*radius, "radius")?,
            }
        }
        Geometry::Sphere { radius } => Shape::Sphere { radius: positive(*radius, "radius")? },
        Geometry::Mesh { filename, scale } => {
            let path = urdf::package_path(filename, base_dir, &[])?;
            let mesh = crate::mesh::load_triangles(&path, *scale)?;
            Shape::Mesh(std::sync::Arc::new(TriMesh {
                triangles: mesh.corners_m().map(|c| c.map(Vector3::from)).collect(),
            }))
        }
    })
}

/// Parses a configuration for `model` from text: numbers separated by spaces and/or commas
/// (brackets allowed), either the full `q` (nq numbers, docs/model.md#state-layout) or the joint
/// positions only (one per joint, rad or m — deg for rotations when `degrees`), with the
/// base at the reference origin and identity attitude.
pub fn parse_configuration(model: &Model, text: &str, degrees: bool) -> Result<Vec<f64>, RenderError> {
    let numbers = parse_numbers(text, "configuration")?;
    let mut q = vec![0.0; model.nq()];
    config::neutral(model, &mut q)?;
    if numbers.len() == model.nq() {
        if degrees {
            return Err(RenderError::DegreesOnFullQ);
        }
        q.copy_from_slice(&numbers);
    } else if numbers.len() == model.n_joints() {
        for (k, x) in numbers.iter().enumerate() {
            let rotation = model.joints()[k].kind != cfsr_core::JointKind::Prismatic;
            let x = if degrees && rotation { x.to_radians() } else { *x };
            config::set_joint_position(model, k, x, &mut q)?;
        }
    } else {
        return Err(RenderError::ConfigurationLength {
            got: numbers.len(),
            nq: model.nq(),
            n_joints: model.n_joints(),
        });
    }
    config::base_placement(model, &q)?;
    Ok(q)
}

/// Numbers separated by spaces and/or commas, brackets ignored; all finite.
pub fn parse_numbers(text: &str, what: &str) -> Result<Vec<f64>, RenderError> {
    text.split(|c: char| c.is_whitespace() || c == ',' || c == '[' || c == ']')
        .filter(|s| !s.is_empty())
        .map(|s| match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(RenderError::NotANumber { what: what.to_owned(), word: s.to_owned() }),
        })
        .collect()
}

/// How to frame and decorate images.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameOptions {
    /// Image width (pixels).
    pub width: u32,
    /// Image height (pixels).
    pub height: u32,
    /// Viewing direction of the fitted camera.
    pub view: View,
    /// A fixed camera instead of the fitted one.
    pub camera: Option<Camera>,
    /// Markers, target, background.
    pub scene: SceneOptions,
}

impl Default for FrameOptions {
    fn default() -> Self {
        FrameOptions { width: 960, height: 720, view: View::Iso, camera: None, scene: SceneOptions::default() }
    }
}

/// Fraction of the image the fitted camera fills.
const FIT_MARGIN: f64 = 0.9;

/// One image of `robot` at configuration `q`.
pub fn render_configuration(
    renderer: &Renderer,
    robot: &RenderRobot,
    q: &[f64],
    options: &FrameOptions,
) -> Result<Image, VizError> {
    let mut data = Box::new(Data::new());
    let scene = robot_scene(&robot.model, &mut data, &robot.visuals, q, &options.scene)?;
    let camera = match options.camera {
        Some(c) => c,
        None => Camera::fit(
            options.view,
            &scene.bounding_points(),
            options.width,
            options.height,
            DEFAULT_FOV_Y,
            FIT_MARGIN,
        )?,
    };
    renderer.render(&scene, &camera, options.width, options.height)
}

/// Images of the configurations `qs` (in time order), with the end-effector trail
/// ([`end_effector_frame`]) growing from frame to frame, all seen by one camera
/// (`options.camera`, or one fitted to every frame).
pub fn render_frames(
    renderer: &Renderer,
    robot: &RenderRobot,
    qs: &[Vec<f64>],
    options: &FrameOptions,
) -> Result<Vec<Image>, VizError> {
    render_posed_frames(renderer, robot, qs, &[], options)
}

/// [`render_frames`] with the target of frame `i` at `targets[i]` (a free target flying with
/// the robot); frames past the end of `targets` draw `options.scene.target`.
pub fn render_posed_frames(
    renderer: &Renderer,
    robot: &RenderRobot,
    qs: &[Vec<f64>],
    targets: &[Target],
    options: &FrameOptions,
) -> Result<Vec<Image>, VizError> {
    let model = &robot.model;
    let mut data = Box::new(Data::new());
    let ee = end_effector_frame(model);
    let mut trail = Vec::with_capacity(qs.len());
    for q in qs {
        forward_kinematics(model, &mut data, q)?;
        trail.push(data.frame_placements[ee].translation);
    }
    let scenes = (0..qs.len())
        .map(|i| {
            let target = targets.get(i).copied().or(options.scene.target);
            let scene = SceneOptions { trail: trail[..=i].to_vec(), target, ..options.scene.clone() };
            robot_scene(model, &mut data, &robot.visuals, &qs[i], &scene)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let camera = match options.camera {
        Some(c) => c,
        None => {
            let points: Vec<_> = scenes.iter().flat_map(|s| s.bounding_points()).collect();
            Camera::fit(options.view, &points, options.width, options.height, DEFAULT_FOV_Y, FIT_MARGIN)?
        }
    };
    scenes.iter().map(|scene| renderer.render(scene, &camera, options.width, options.height)).collect()
}

/// [`render_posed_frames`] written as `dir/frame_00000.png`, `frame_00001.png`, … (the
/// directory is created). Returns the paths.
///
/// For `cfsr run --frames DIR --fps N`: pick the recording's samples with [`frame_samples`],
/// pass their configurations here, and for an animation also
/// [`cfsr_viz::save_gif`]`(&render_frames(..)?, fps, path)`.
pub fn render_sequence(
    renderer: &Renderer,
    robot: &RenderRobot,
    qs: &[Vec<f64>],
    targets: &[Target],
    dir: &Path,
    options: &FrameOptions,
) -> Result<Vec<PathBuf>, VizError> {
    let images = render_posed_frames(renderer, robot, qs, targets, options)?;
    std::fs::create_dir_all(dir).map_err(|e| VizError::Image(format!("cannot create {}: {e}", dir.display())))?;
    images
        .iter()
        .enumerate()
        .map(|(i, image)| {
            let path = dir.join(format!("frame_{i:05}.png"));
            crate::output_file::write_file(&path, &image.encode_png()?).map_err(|e| VizError::Image(e.to_string()))?;
            Ok(path)
        })
        .collect()
}

/// Indices of the samples at times `t` (s, non-decreasing) to show at `fps` frames per second:
/// for each frame time `t0 + k / fps` up to the last sample, the first sample at or after it.
/// Every sample when `fps` is not a positive finite number.
pub fn frame_samples(t: &[f64], fps: f64) -> Vec<usize> {
    let Some(&t0) = t.first() else { return Vec::new() };
    if !(fps.is_finite() && fps > 0.0) {
        return (0..t.len()).collect();
    }
    let mut out = Vec::new();
    let mut frame = 0u64;
    for (i, &ti) in t.iter().enumerate() {
        if ti + 1e-9 / fps >= t0 + frame as f64 / fps {
            out.push(i);
            frame = ((ti - t0) * fps + 1e-9).floor() as u64 + 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configurations_parse_in_both_forms() {
        let model = default_servicer().unwrap();
        let q = parse_configuration(&model, "[0, 90 0 -45 0 0 0]", true).unwrap();
        assert_eq!(&q[..7], &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        assert!(
            (q[8] - std::f64::consts::FRAC_PI_2).abs() < 1e-15 && (q[10] + std::f64::consts::FRAC_PI_4).abs() < 1e-15
        );
        let full = "1 2 3 0 0 0 1 0.1 0.2 0.3 0.4 0.5 0.6 0.7";
        assert_eq!(parse_configuration(&model, full, false).unwrap()[7..], [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
        for bad in ["1 2", "0 0 0 0 0 0 2 0 0 0 0 0 0 0", "a b c", "0 0 0 0 0 0 nan"] {
            assert!(parse_configuration(&model, bad, false).is_err(), "{bad}");
        }
        assert!(parse_configuration(&model, full, true).is_err());
    }

    #[test]
    fn frame_samples_follow_the_frame_rate() {
        let t: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.01).collect();
        assert_eq!(frame_samples(&t, 10.0), (0..=10).map(|i| 10 * i).collect::<Vec<_>>());
        assert_eq!(frame_samples(&t, 0.0).len(), 101);
        assert_eq!(frame_samples(&[0.0, 0.3, 0.35, 1.0], 4.0), vec![0, 1, 3]);
        assert!(frame_samples(&[], 4.0).is_empty());
    }

    /// A sequence keeps one camera and grows the end-effector trail: the first frame has no
    /// trail pixel, the last has many; the PNG files decode to the same images.
    #[test]
    fn sequences_grow_the_trail() {
        let renderer = Renderer::new().unwrap_or_else(|e| panic!("{e}"));
        let robot = RenderRobot::default_servicer().unwrap();
        let qs: Vec<Vec<f64>> = (0..4)
            .map(|i| parse_configuration(&robot.model, &format!("0 {} 0 {} 0 0 0", 15 * i, 20 * i), true).unwrap())
            .collect();
        let scene = SceneOptions { lvlh_axes: false, ..SceneOptions::default() };
        let options = FrameOptions { width: 320, height: 240, scene, ..FrameOptions::default() };
        let dir = std::env::temp_dir().join(format!("cfsr_render_sequence_{}", std::process::id()));
        let paths = render_sequence(&renderer, &robot, &qs, &[], &dir, &options).unwrap();
        assert_eq!(paths.len(), 4);
        // Trail-coloured pixels (cyan, possibly blended with the background at its edges): a
        // red share under 0.13 and a green share over 0.3, which no other colour in the scene has.
        let is_trail = |p: &[u8]| {
            let s = f32::from(p[0]) + f32::from(p[1]) + f32::from(p[2]);
            s > 100.0 && f32::from(p[0]) / s < 0.13 && f32::from(p[1]) / s > 0.3
        };
        let count = |img: &Image| img.rgba().chunks_exact(4).filter(|p| is_trail(p)).count();
        let images: Vec<Image> = paths.iter().map(|p| Image::decode_png(&std::fs::read(p).unwrap()).unwrap()).collect();
        assert_eq!(count(&images[0]), 0);
        assert!(count(&images[3]) > 100, "{}", count(&images[3]));
        assert_eq!(images, render_frames(&renderer, &robot, &qs, &options).unwrap());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A link whose visual mesh is missing falls back to its collision mesh; a link whose
    /// meshes are all missing is drawn from its model, with a note each.
    #[test]
    fn mesh_fallbacks() {
        let dir = std::env::temp_dir().join(format!("cfsr_render_fallback_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("part.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let inertial =
            r#"<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>"#;
        let xml = format!(
            r#"<robot name="r">
  <link name="base">{inertial}<visual><geometry><mesh filename="part.dae"/></geometry></visual>
    <collision><geometry><mesh filename="part.obj" scale="2 2 2"/></geometry></collision></link>
  <link name="arm">{inertial}<visual><geometry><mesh filename="gone.stl"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#
        );
        let robot = RenderRobot::from_urdf_str(&xml, Some(&dir)).unwrap();
        assert_eq!(robot.notes.len(), 2, "{:?}", robot.notes);
        assert!(robot.notes[0].contains("part.dae") && robot.notes[0].contains("collision"), "{}", robot.notes[0]);
        let Shape::Mesh(mesh) = &robot.visuals.body(0)[0].1 else { panic!("{:?}", robot.visuals.body(0)) };
        assert_eq!(mesh.triangles[0][1], Vector3::new(2.0, 0.0, 0.0));
        // Drawn from its model: a leaf with its CoM at its origin is a sphere.
        assert!(matches!(robot.visuals.body(1)[0].1, Shape::Sphere { .. }), "{:?}", robot.visuals.body(1));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
