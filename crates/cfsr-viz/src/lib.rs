//! # cfsr-viz
//!
//! Headless renderer of cfsr space robots on wgpu: frames of a robot model at a configuration
//! (docs/model.md#state-layout, placements from cfsr-core's forward kinematics) with the
//! target spacecraft, the LVLH axes (docs/model.md#frames), body CoM markers, the end-effector trail and the
//! grasp point; perspective camera presets and fitting; Lambert shading, depth, 4× MSAA; any
//! resolution; RGBA buffers, PNG files and animated GIFs; and the paper's Figure 4.
//!
//! ```no_run
//! use cfsr_viz::{robot_scene, Camera, Renderer, RobotVisuals, SceneOptions, View, DEFAULT_FOV_Y};
//! let model = cfsr_core::robots::default_servicer()?;
//! let visuals = RobotVisuals::from_model(&model)?;          // or RobotVisuals::new(&model, urdf_visuals)
//! let mut data = Box::new(cfsr_core::Data::new());
//! let mut q = vec![0.0; model.nq()];
//! cfsr_core::config::neutral(&model, &mut q)?;
//! let scene = robot_scene(&model, &mut data, &visuals, &q, &SceneOptions::default())?;
//! let camera = Camera::fit(View::Iso, &scene.bounding_points(), 640, 480, DEFAULT_FOV_Y, 0.9)?;
//! let image = Renderer::new()?.render(&scene, &camera, 640, 480)?;   // Err, not a panic, without an adapter
//! image.save_png("frame.png".as_ref())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Without a GPU the renderer runs on Mesa's CPU drivers: lavapipe (Vulkan; Debian
//! `mesa-vulkan-drivers libvulkan1`), or llvmpipe through EGL with `WGPU_BACKEND=gl`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod animation;
pub mod camera;
pub mod color;
mod error;
pub mod figure4;
mod gpu;
mod image;
mod robot;
mod scene;
mod shape;
pub mod text;

pub use animation::{encode_gif, save_gif};
pub use camera::{Camera, CameraAxes, View, DEFAULT_FOV_Y};
pub use color::BodyClass;
pub use error::{Result, VizError};
pub use gpu::{Renderer, MSAA_SAMPLES};
pub use image::{rgba8, Image};
pub use robot::{derived_shapes, end_effector_frame, robot_scene, RobotVisuals, SceneOptions, Target, Visual};
pub use scene::{Item, Layer, Scene};
pub use shape::{rotation_z_to, Shape, ShapeVertex, TriMesh};
