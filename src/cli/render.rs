//! `cfsr render`, `cfsr figure4` and the `--frames` of `cfsr run` (feature `viz`).

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};

use super::{emit, note, paths, CliError};
use crate::core::{config, spatial::Se3};
use crate::mission::{Scenario, StepSample};
use crate::render::cfsr_viz::{self, Image, Renderer, SceneOptions, Target, VizError};
use crate::render::{parse_configuration, parse_numbers, render_configuration, FrameOptions, RenderRobot};

/// Arguments of `cfsr render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// URDF of the robot (its visuals; Collada/STL/OBJ meshes, else collision shapes, else capsules);
    /// the built-in servicer if omitted.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// Configuration: the full q (nq numbers) or one number per joint (base at the origin),
    /// separated by spaces or commas; the neutral configuration if omitted.
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint angles in --q are in degrees.
    #[arg(long)]
    pub deg: bool,
    /// Output PNG file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image width (pixels).
    #[arg(long, default_value_t = 960)]
    pub width: u32,
    /// Image height (pixels).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Camera direction: iso, radial (from +x), along-track (from -y), orbit-normal (from -z).
    #[arg(long, default_value = "iso")]
    pub view: String,
    /// Leave out the body CoM markers.
    #[arg(long)]
    pub no_com: bool,
    /// Leave out the LVLH axes.
    #[arg(long)]
    pub no_axes: bool,
    /// Draw every body frame's axes.
    #[arg(long)]
    pub body_frames: bool,
    /// Draw the target spacecraft at the LVLH origin as a box with these edge lengths "X,Y,Z" (m).
    #[arg(long)]
    pub target: Option<String>,
    /// Mark the grasp point "X,Y,Z" (m, reference frame).
    #[arg(long, allow_hyphen_values = true)]
    pub grasp: Option<String>,
}

/// Arguments of `cfsr figure4`.
#[derive(clap::Args, Debug)]
pub struct Figure4Args {
    /// Output PNG file.
    #[arg(short, long)]
    output: PathBuf,
    /// Width of each of the 3 x 2 panels (pixels).
    #[arg(long, default_value_t = 480)]
    panel_width: u32,
    /// Height of each panel (pixels).
    #[arg(long, default_value_t = 400)]
    panel_height: u32,
}

/// One logged step kept for rendering: time (s), configuration, target attitude (target →
/// LVLH, `[x, y, z, w]`) and CoM (LVLH, m), grasp point (LVLH, m).
pub struct RunSample {
    /// Time (s).
    pub t: f64,
    /// Configuration.
    pub q: Vec<f64>,
    /// Target attitude `[x, y, z, w]`.
    pub target_xyzw: [f64; 4],
    /// Target CoM (m, LVLH): a free target's, the origin for a prescribed one.
    pub target_t: [f64; 3],
    /// Grasp point (m, LVLH).
    pub grasp_t: [f64; 3],
}

impl RunSample {
    /// The parts of a logged step a frame needs.
    pub fn of(s: &StepSample) -> Self {
        let a = s.target_attitude.coords;
        Self {
            t: s.t,
            q: s.q.to_vec(),
            target_xyzw: [a.x, a.y, a.z, a.w],
            target_t: s.target.as_ref().map_or([0.0; 3], |b| b.position_t().into()),
            grasp_t: s.grasp_point_t.into(),
        }
    }
}

/// Three numbers from `text` (`what` names the option in errors).
fn vector3(text: &str, what: &str) -> Result<Vector3<f64>, String> {
    match parse_numbers(text, what).map_err(|e| e.to_string())?.as_slice() {
        [x, y, z] => Ok(Vector3::new(*x, *y, *z)),
        other => Err(format!("{what}: expected 3 numbers, got {}", other.len())),
    }
}

/// Writes `image` as PNG to `output` (through its temporary file).
fn save(image: &Image, output: &Path) -> Result<(), String> {
    let bytes = image.encode_png().map_err(|e| e.to_string())?;
    crate::output_file::write_file(output, &bytes).map_err(|e| e.to_string())
}

/// `cfsr render`: writes the PNG and prints a one-line summary (notes on replaced URDF
/// geometry go to stderr).
pub fn render(args: &RenderArgs) -> Result<(), CliError> {
    let files: Vec<_> = args.urdf.iter().flat_map(|p| paths::urdf_inputs("--urdf", p)).collect();
    let inputs: Vec<paths::Named> = files.iter().map(|(role, p)| paths::Named { role, path: p }).collect();
    let outputs = [paths::Named { role: "--output", path: &args.output }];
    paths::check_outputs(&inputs, &outputs)?;
    paths::check_directories(&outputs)?;
    let robot = RenderRobot::load(args.urdf.as_deref()).map_err(|e| e.to_string())?;
    for n in &robot.notes {
        note(&format!("cfsr: note: {n}"));
    }
    let q = match &args.q {
        Some(text) => parse_configuration(&robot.model, text, args.deg).map_err(|e| e.to_string())?,
        None if args.deg => return Err(CliError::Failed("--deg needs --q".into())),
        None => {
            let mut q = vec![0.0; robot.model.nq()];
            config::neutral(&robot.model, &mut q).map_err(|e| e.to_string())?;
            q
        }
    };
    let target = args
        .target
        .as_deref()
        .map(|t| {
            vector3(t, "--target").map(|size| Target { size, pose: Se3::new(Matrix3::identity(), Vector3::zeros()) })
        })
        .transpose()?;
    let grasp_point = args.grasp.as_deref().map(|g| vector3(g, "--grasp")).transpose()?;
    let options = FrameOptions {
        width: args.width,
        height: args.height,
        view: args.view.parse().map_err(|e: VizError| e.to_string())?,
        camera: None,
        scene: SceneOptions {
            com_markers: !args.no_com,
            lvlh_axes: !args.no_axes,
            body_frames: args.body_frames,
            target,
            grasp_point,
            ..SceneOptions::default()
        },
    };
    let renderer = Renderer::new().map_err(|e| e.to_string())?;
    let image = render_configuration(&renderer, &robot, &q, &options).map_err(|e| e.to_string())?;
    save(&image, &args.output)?;
    emit(&format!("wrote {} ({} x {}, {})", args.output.display(), image.width(), image.height(), renderer.adapter()))
}

/// `cfsr figure4`: the paper's Figure 4 ([`cfsr_viz::figure4`]) as a PNG of 3 × 2 panels.
pub fn figure4(args: &Figure4Args) -> Result<(), CliError> {
    let outputs = [paths::Named { role: "--output", path: &args.output }];
    paths::check_outputs(&[], &outputs)?;
    paths::check_directories(&outputs)?;
    let renderer = Renderer::new().map_err(|e| e.to_string())?;
    let image =
        cfsr_viz::figure4::render_figure4(&renderer, args.panel_width, args.panel_height).map_err(|e| e.to_string())?;
    save(&image, &args.output)?;
    emit(&format!("wrote {} ({} x {}, {})", args.output.display(), image.width(), image.height(), renderer.adapter()))
}

/// Where `cfsr run` writes its rendered frames.
pub enum FramesOut<'a> {
    /// A PNG sequence in this directory (`--frames`).
    Pngs(&'a Path),
    /// One animated GIF (`--gif`), of frames this many pixels wide and high.
    Gif(&'a Path, u32, u32),
}

/// `cfsr run --frames` / `--gif`: the logged samples at `fps` as PNGs or one animated GIF,
/// with the target, grasp point and the end-effector trail.
pub fn write_frames(scenario: &Scenario, samples: &[RunSample], out: FramesOut, fps: f64) -> Result<String, String> {
    let robot = RenderRobot::load(scenario.robot.urdf.as_deref()).map_err(|e| e.to_string())?;
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let picked = crate::render::frame_samples(&t, fps);
    let qs: Vec<Vec<f64>> = picked.iter().map(|&i| samples[i].q.clone()).collect();
    let last = &samples[*picked.last().ok_or("no samples to render")?];
    // The target of each frame at its pose, drawn as the log draws it (a free target's inertia box).
    let size = crate::mission::target_size_m(&scenario.target).into();
    let targets = picked
        .iter()
        .map(|&i| {
            let s = &samples[i];
            let rotation = crate::core::spatial::unit_quaternion_xyzw("target attitude", s.target_xyzw)
                .map_err(|e| e.to_string())?;
            Ok(Target { size, pose: Se3::new(rotation.to_rotation_matrix().into_inner(), s.target_t.into()) })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let mut options = FrameOptions::default();
    options.scene.target = targets.last().copied();
    options.scene.grasp_point = Some(last.grasp_t.into());
    let renderer = Renderer::new().map_err(|e| e.to_string())?;
    match out {
        FramesOut::Pngs(dir) => {
            let paths = crate::render::render_sequence(&renderer, &robot, &qs, &targets, dir, &options)
                .map_err(|e| e.to_string())?;
            Ok(format!("{} frames in {}", paths.len(), dir.display()))
        }
        FramesOut::Gif(path, width, height) => {
            let options = FrameOptions { width, height, ..options };
            let images = crate::render::render_posed_frames(&renderer, &robot, &qs, &targets, &options)
                .map_err(|e| e.to_string())?;
            let bytes = cfsr_viz::encode_gif(&images, fps).map_err(|e| e.to_string())?;
            crate::output_file::write_file(path, &bytes).map_err(|e| e.to_string())?;
            Ok(format!("animation: {} ({} frames at {fps} per simulated second)", path.display(), images.len()))
        }
    }
}
