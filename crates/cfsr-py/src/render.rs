//! `Robot.render`: RGBA images of the robot, drawn by the facade's headless renderer
//! (`cfsr::render`, wgpu; lavapipe on a machine without a GPU). One renderer per process,
//! created on first use; rendering releases the GIL.

use std::path::PathBuf;
use std::sync::Mutex;

use cfsr::render::cfsr_viz::{Camera, Renderer, RobotVisuals, SceneOptions, Target, View, VizError, DEFAULT_FOV_Y};
use cfsr::render::{render_configuration, FrameOptions, RenderRobot};
use cfsr_core::{spatial::Se3, MAX_NQ};
use nalgebra::Vector3;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::exceptions::{PyFileNotFoundError, PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::vector;
use crate::Robot;

/// The process's renderer; `None` until the first successful creation (a failure is retried
/// on the next call, and reported each time).
static RENDERER: Mutex<Option<Renderer>> = Mutex::new(None);

fn viz_err(e: VizError) -> PyErr {
    match e {
        VizError::NoAdapter { .. } | VizError::Device(_) | VizError::Gpu(_) => PyRuntimeError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn vec3(ob: &Bound<'_, PyAny>, what: &str) -> PyResult<Vector3<f64>> {
    let mut buf = [0.0; 3];
    Ok(Vector3::from_column_slice(vector(ob, what, 3, &mut buf)?))
}

/// `camera={"eye": ..., "target": ..., "up": ..., "fov_y": ...}` (up default z, fov_y default
/// 30° in rad).
fn camera(d: &Bound<'_, PyDict>) -> PyResult<Camera> {
    let need = |k: &str| d.get_item(k)?.ok_or_else(|| PyKeyError::new_err(format!("camera needs `{k}`")));
    let eye = vec3(&need("eye")?, "camera eye")?;
    let target = vec3(&need("target")?, "camera target")?;
    let up = match d.get_item("up")? {
        Some(u) => vec3(&u, "camera up")?,
        None => Vector3::z(),
    };
    let fov_y = match d.get_item("fov_y")? {
        Some(f) => f.extract::<f64>()?,
        None => DEFAULT_FOV_Y,
    };
    Camera::new(eye, target, up, fov_y).map_err(viz_err)
}

/// Arguments of `Robot.render` past `q` (see the method's doc in lib.rs).
pub(crate) struct RenderRequest<'a, 'py> {
    pub width: u32,
    pub height: u32,
    pub view: &'a str,
    pub camera: Option<&'a Bound<'py, PyDict>>,
    pub com_markers: bool,
    pub lvlh_axes: bool,
    pub body_frames: bool,
    pub target_size: Option<&'a Bound<'py, PyAny>>,
    pub grasp_point: Option<&'a Bound<'py, PyAny>>,
    pub urdf: Option<PathBuf>,
}

pub(crate) fn render<'py>(
    robot: &Robot,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    r: RenderRequest<'_, 'py>,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let mut q_buf = [0.0; MAX_NQ];
    let q = vector(q, "q", robot.model.nq(), &mut q_buf)?.to_vec();
    let scene = SceneOptions {
        com_markers: r.com_markers,
        lvlh_axes: r.lvlh_axes,
        body_frames: r.body_frames,
        target: r
            .target_size
            .map(|t| vec3(t, "target_size"))
            .transpose()?
            .map(|size| Target { size, pose: Se3::identity() }),
        grasp_point: r.grasp_point.map(|g| vec3(g, "grasp_point")).transpose()?,
        ..SceneOptions::default()
    };
    let options = FrameOptions {
        width: r.width,
        height: r.height,
        view: r.view.parse::<View>().map_err(viz_err)?,
        camera: r.camera.map(camera).transpose()?,
        scene,
    };
    let drawn = drawn_robot(robot, r.urdf.as_deref())?;
    let image = py.detach(|| with_renderer(|renderer| render_configuration(renderer, &drawn, &q, &options)));
    let image = image.map_err(viz_err)?;
    let (w, h) = (image.width() as usize, image.height() as usize);
    Array3::from_shape_vec((h, w, 4), image.rgba().to_vec())
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// `f` with the process's renderer (created on first use).
fn with_renderer<T>(f: impl FnOnce(&Renderer) -> Result<T, VizError>) -> Result<T, VizError> {
    let mut guard = RENDERER.lock().unwrap_or_else(|p| p.into_inner());
    if guard.is_none() {
        *guard = Some(Renderer::new()?);
    }
    match guard.as_ref() {
        Some(renderer) => f(renderer),
        None => Err(VizError::Device("renderer unavailable".into())),
    }
}

/// `Robot.animate`: frames of the configurations `qs` (one camera, the end-effector trail
/// growing) as an (n, height, width, 4) uint8 array, also written as an animated GIF at `fps`
/// to `gif` when given.
#[allow(clippy::too_many_arguments)]
pub(crate) fn animate<'py>(
    robot: &Robot,
    py: Python<'py>,
    qs: &Bound<'py, PyAny>,
    fps: f64,
    width: u32,
    height: u32,
    view: &str,
    urdf: Option<PathBuf>,
    gif: Option<PathBuf>,
) -> PyResult<Bound<'py, numpy::PyArray4<u8>>> {
    let nq = robot.model.nq();
    let mut configurations = Vec::new();
    for (k, q) in qs.try_iter()?.enumerate() {
        let mut buf = [0.0; MAX_NQ];
        configurations.push(vector(&q?, &format!("qs[{k}]"), nq, &mut buf)?.to_vec());
    }
    if configurations.is_empty() {
        return Err(PyValueError::new_err("qs holds no configuration"));
    }
    if !(fps.is_finite() && fps > 0.0) {
        return Err(PyValueError::new_err(format!("fps {fps} is not a positive number")));
    }
    let options = FrameOptions {
        width,
        height,
        view: view.parse::<View>().map_err(viz_err)?,
        camera: None,
        scene: SceneOptions { lvlh_axes: false, ..SceneOptions::default() },
    };
    let drawn = drawn_robot(robot, urdf.as_deref())?;
    let frames = py
        .detach(|| with_renderer(|renderer| cfsr::render::render_frames(renderer, &drawn, &configurations, &options)));
    let frames = frames.map_err(viz_err)?;
    if let Some(path) = &gif {
        let bytes = cfsr::render::cfsr_viz::encode_gif(&frames, fps).map_err(viz_err)?;
        cfsr::output_file::write_file(path, &bytes).map_err(|e| PyValueError::new_err(e.to_string()))?;
    }
    let (w, h) = (width as usize, height as usize);
    let pixels: Vec<u8> = frames.iter().flat_map(|f| f.rgba().iter().copied()).collect();
    numpy::ndarray::Array4::from_shape_vec((frames.len(), h, w, 4), pixels)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The robot drawn with the visuals of `urdf` (which must describe the same robot), else
/// with shapes derived from its model.
fn drawn_robot(robot: &Robot, urdf: Option<&std::path::Path>) -> PyResult<RenderRobot> {
    Ok(match urdf {
        Some(path) => {
            if !path.is_file() {
                return Err(PyFileNotFoundError::new_err(format!("{}: no such file", path.display())));
            }
            let drawn = RenderRobot::from_urdf_file(path).map_err(|e| PyValueError::new_err(e.to_string()))?;
            let same = drawn.model.nq() == robot.model.nq() && drawn.model.body_names() == robot.model.body_names();
            if !same {
                return Err(PyValueError::new_err(format!(
                    "urdf {} does not describe this robot (different bodies or nq)",
                    path.display()
                )));
            }
            drawn
        }
        None => {
            let model = (*robot.model).clone();
            let visuals = RobotVisuals::from_model(&model).map_err(viz_err)?;
            RenderRobot { model, visuals, notes: Vec::new() }
        }
    })
}
