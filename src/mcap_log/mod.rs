//! MCAP log writer for Foxglove: a 3-D view of the servicer and its target plus numeric topics,
//! with what reproduces the run (docs/foxglove.md).
//!
//! Channels (schema encoding `jsonschema`, message encoding `json`; chunked, indexed and
//! zstd-compressed natively, uncompressed in the wasm32 build):
//!
//! | topic | schema | content |
//! |---|---|---|
//! | [`TF_TOPIC`] `/tf` | `foxglove.FrameTransforms` | every [`McapLog::log_frames`] call: `lvlh → base body`, `parent body → child body` for every joint, `body → each operational frame` (e.g. `end_effector`, `arm_mount`), `lvlh → target` |
//! | [`SCENE_TOPIC`] `/scene` | `foxglove.SceneUpdate` | once, at t = 0: one frame-locked entity per body in the body's frame — the URDF's visuals (meshes as embedded `ModelPrimitive`s, [`visuals`]) or the inertia shapes ([`scene`]) — and the target box in `target` |
//! | [`MARKERS_TOPIC`] `/markers` | `foxglove.SceneUpdate` | [`McapLog::log_markers`]: grasp point sphere, end-effector trail since the last keyframe (in `lvlh`, [`markers`]) |
//! | [`TRAIL_TOPIC`] `/trail` | `foxglove.SceneUpdate` | every [`markers::KEYFRAME_EVERY`] steps: the end-effector trail from the start |
//! | [`ARROWS_TOPIC`] `/arrows` | `foxglove.SceneUpdate` | [`McapLog::log_markers`]: commanded base force and torque, the arm's reaction on the base (in the base frame, at its origin); [`McapLog::log_free_target`]: the grasp wrench on a free target ([`target`]) |
//! | any other, e.g. `/state` | `cfsr.<topic>`, inferred from the first value | [`McapLog::log_json`] |
//!
//! The metadata record `cfsr` and the attachments (scenario TOML, URDF, meshes) are described
//! in [`provenance`].
//!
//! Frames: [`LVLH_FRAME`] is the root (the reference frame of the simulation,
//! docs/model.md#frames: the target's LVLH/Hill frame, or the inertial frame without an orbit); body frames
//! and operational frames keep the model's names; the target's body frame is
//! [`TARGET_FRAME`]. Every transform is the child's pose in its parent (translation: child
//! origin in parent axes, m; rotation: child axes → parent axes), so every frame reaches
//! `lvlh`.
//!
//! Time: simulation time `t` (s, ≥ 0) is logged at the epoch plus `t`: log time, publish time
//! and every message timestamp are `epoch + round(t · 10⁹)` nanoseconds since
//! 1970-01-01T00:00:00Z ([`LogSetup::epoch_unix_ns`], scenario key `orbit.epoch`, [`epoch`]).
//!
//! The file is written as `.NAME.partial` next to its final path and renamed into place when
//! finished ([`crate::output_file`]). A log that is dropped without [`McapLog::finish`] — a
//! run that stops on an error — is still finished (summary, indexes and footer written) and
//! renamed, so the file stays valid. [`McapLog::flush`] closes the current chunk and flushes it
//! to disk, so a process killed outright leaves a `.partial` file readable up to the last
//! flush (`docs/reliability.md#recovering-a-killed-log`).

pub mod epoch;
pub mod foxglove;
mod json;
pub mod markers;
pub mod provenance;
pub mod scene;
pub mod schemas;
pub mod target;
pub mod visuals;

use std::{
    borrow::Cow,
    collections::{BTreeMap, HashMap},
    fmt,
    fs::File,
    io::BufWriter,
    path::{Path, PathBuf},
};

use serde::Serialize;

use crate::core::{kinematics::forward_kinematics, spatial::Se3, Data, Model};
use foxglove::{FrameTransform, FrameTransforms, SceneUpdate, Time};
pub use markers::{ArrowScale, BaseWrench, Markers};
pub use target::GraspArrows;

/// Root frame: the simulation's reference frame (LVLH with an orbit).
pub const LVLH_FRAME: &str = "lvlh";
/// The target's body frame (origin at its CoM).
pub const TARGET_FRAME: &str = "target";
/// Topic of the frame transforms.
pub const TF_TOPIC: &str = "/tf";
/// Topic of the static scene (bodies, target).
pub const SCENE_TOPIC: &str = "/scene";
/// Topic of the per-step markers (grasp point, recent end-effector trail).
pub const MARKERS_TOPIC: &str = "/markers";
/// Topic of the end-effector trail keyframes.
pub const TRAIL_TOPIC: &str = "/trail";
/// Topic of the wrench arrows on the base.
pub const ARROWS_TOPIC: &str = "/arrows";
/// The topics of the 3-D view (not available to [`McapLog::log_json`]).
const SCENE_TOPICS: [&str; 5] = [TF_TOPIC, SCENE_TOPIC, MARKERS_TOPIC, TRAIL_TOPIC, ARROWS_TOPIC];

/// Pose of the target in the reference (LVLH) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct TargetPose {
    /// Target CoM position in LVLH (m, LVLH axes).
    pub r_TL_L: [f64; 3],
    /// Target attitude: Hamilton unit quaternion `[x, y, z, w]`, target axes → LVLH axes.
    pub q_TL_xyzw: [f64; 4],
}

impl TargetPose {
    /// The target at the LVLH origin with LVLH-aligned axes.
    pub const AT_ORIGIN: TargetPose = TargetPose { r_TL_L: [0.0; 3], q_TL_xyzw: [0.0, 0.0, 0.0, 1.0] };

    /// `lvlh_M_target`, validated: finite, quaternion within the norm tolerance (normalised).
    fn placement(&self) -> Result<Se3, McapLogError> {
        check_finite("target position r_TL_L", &self.r_TL_L)?;
        check_finite("target quaternion q_TL_xyzw", &self.q_TL_xyzw)?;
        let rotation = crate::core::spatial::unit_quaternion_xyzw("target quaternion q_TL_xyzw", self.q_TL_xyzw)
            .map_err(|e| McapLogError::Invalid(e.to_string()))?;
        Ok(Se3::new(rotation.to_rotation_matrix().into_inner(), self.r_TL_L.into()))
    }
}

/// What a log needs besides the model: its time base, the target, the arrow scales and the
/// run's inputs (attached to the file).
#[derive(Clone, Debug)]
pub struct LogSetup<'a> {
    /// Nanoseconds from 1970-01-01T00:00:00Z to t = 0 ([`epoch::parse_epoch_unix_ns`]).
    pub epoch_unix_ns: u64,
    /// Edge lengths of the target box along the target axes (m), finite and > 0.
    pub target_size_m: [f64; 3],
    /// Lengths of the wrench arrows.
    pub arrow_scale: ArrowScale,
    /// The scenario as TOML (attached as [`provenance::SCENARIO_ATTACHMENT`]).
    pub scenario_toml: &'a str,
    /// Free-text name of the run (metadata `scenario_name`).
    pub scenario_name: &'a str,
    /// The URDF the model was loaded from (visuals, attachment); `None` for the built-in robot.
    pub urdf: Option<&'a Path>,
}

/// Why writing the log failed.
#[derive(Debug)]
pub enum McapLogError {
    /// Creating, writing or flushing the file.
    Io {
        /// The log file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The MCAP writer (an I/O error of the writer or its chunk compression is [`McapLogError::Io`]).
    Mcap {
        /// The log file.
        path: PathBuf,
        /// The writer's error.
        source: mcap::McapError,
    },
    /// Serialising a message.
    Json(serde_json::Error),
    /// The model or configuration (e.g. a `q` of the wrong length).
    Model(crate::core::Error),
    /// An argument out of its domain (the message says which).
    Invalid(String),
    /// The output path (a link, a device, or its temporary file cannot be created).
    Output(crate::output_file::OutputError),
    /// The epoch (`orbit.epoch`) is not a UTC instant the log accepts.
    Epoch(epoch::EpochError),
}

impl fmt::Display for McapLogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            McapLogError::Io { path, source } => write!(f, "MCAP log {}: {source}", path.display()),
            McapLogError::Mcap { path, source } => write!(f, "MCAP log {}: {source}", path.display()),
            McapLogError::Json(e) => write!(f, "MCAP message serialisation: {e}"),
            McapLogError::Model(e) => write!(f, "MCAP log: {e}"),
            McapLogError::Invalid(m) => write!(f, "MCAP log: {m}"),
            McapLogError::Output(e) => write!(f, "MCAP log: {e}"),
            McapLogError::Epoch(e) => write!(f, "MCAP log: orbit.epoch: {e}"),
        }
    }
}

impl std::error::Error for McapLogError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            McapLogError::Io { source, .. } => Some(source),
            McapLogError::Mcap { source, .. } => Some(source),
            McapLogError::Json(e) => Some(e),
            McapLogError::Model(e) => Some(e),
            McapLogError::Invalid(_) => None,
            McapLogError::Output(e) => Some(e),
            McapLogError::Epoch(e) => Some(e),
        }
    }
}

impl McapLogError {
    /// The error of the MCAP writer of `path`: its I/O errors (writing the file, compressing a
    /// chunk) keep the operating system's error, e.g. `No space left on device (os error 28)`.
    fn mcap(path: &Path, source: mcap::McapError) -> Self {
        match source {
            mcap::McapError::Io(source) => McapLogError::Io { path: path.to_owned(), source },
            source => McapLogError::Mcap { path: path.to_owned(), source },
        }
    }
}

impl From<serde_json::Error> for McapLogError {
    fn from(e: serde_json::Error) -> Self {
        McapLogError::Json(e)
    }
}

impl From<epoch::EpochError> for McapLogError {
    fn from(e: epoch::EpochError) -> Self {
        McapLogError::Epoch(e)
    }
}

impl From<crate::core::Error> for McapLogError {
    fn from(e: crate::core::Error) -> Self {
        McapLogError::Model(e)
    }
}

fn check_finite(what: &str, x: &[f64]) -> Result<(), McapLogError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(McapLogError::Invalid(format!("{what}[{i}] is not finite"))),
        None => Ok(()),
    }
}

/// Log time (ns) of simulation time `t` (s): `round(t · 10⁹)`, for `0 ≤ t ≤ u32::MAX` s.
pub fn log_time_ns(t: f64) -> Result<u64, McapLogError> {
    if !(t.is_finite() && (0.0..=u32::MAX as f64).contains(&t)) {
        return Err(McapLogError::Invalid(format!("time {t} s is outside [0, {}] s", u32::MAX)));
    }
    Ok((t * 1e9).round() as u64)
}

/// A channel and the sequence number of its next message.
#[derive(Clone, Copy, Debug)]
struct Channel {
    id: u16,
    sequence: u32,
}

/// A frame-tree edge fixed by the model: `parent → child`, placed by `Placement`.
#[derive(Clone, Debug)]
struct Edge {
    parent: String,
    child: String,
    placement: Placement,
}

#[derive(Clone, Copy, Debug)]
enum Placement {
    /// Body `i` relative to its parent (the base: relative to LVLH): `data.joint_placements[i]`.
    Joint(usize),
    /// An operational frame relative to its body (constant).
    Fixed(Se3),
}

/// An MCAP log of one run (see the module documentation for channels, frames and time).
pub struct McapLog {
    writer: Option<Writer>,
    path: PathBuf,
    partial: PathBuf,
    model: Box<Model>,
    data: Box<Data>,
    edges: Vec<Edge>,
    epoch_unix_ns: u64,
    arrow_scale: ArrowScale,
    trail: markers::Trail,
    tf: Channel,
    scene: Channel,
    markers: Channel,
    trail_channel: Channel,
    arrows: Channel,
    json: HashMap<String, Channel>,
    /// The message being serialised (reused: no allocation once grown).
    buf: Vec<u8>,
    /// The `/tf` batch of the last [`McapLog::log_frames`]: one transform per edge of the
    /// frame tree and `lvlh → target`, names fixed, poses updated in place.
    transforms: Vec<FrameTransform>,
    /// The `/markers`, `/arrows` and `/trail` messages of the last [`McapLog::log_markers`],
    /// rewritten in place at each step (their strings and lists reused).
    marker_update: SceneUpdate,
    arrow_update: SceneUpdate,
    trail_update: SceneUpdate,
}

/// Chunk compression natively: zstd at level 1, which on these logs is both about twice as
/// fast as the default level 3 and smaller (the built-in run's messages, 1 MiB chunks:
/// 11.8 MB -> 1.49 MB at level 1, 1.66 MB at level 3).
#[cfg(not(target_arch = "wasm32"))]
fn compressed(options: mcap::WriteOptions) -> mcap::WriteOptions {
    options.compression(Some(mcap::Compression::Zstd)).compression_level(1)
}
/// Chunk compression: none for wasm32 (the zstd C library does not build there).
#[cfg(target_arch = "wasm32")]
fn compressed(options: mcap::WriteOptions) -> mcap::WriteOptions {
    options.compression(None)
}

impl McapLog {
    /// Creates the file for `path` (written as `.NAME.partial`, renamed to `path` by
    /// [`McapLog::finish`]; a link or non-regular file at `path` is an error) and writes the
    /// metadata record, the attachments, the schemas, the channels and the scene (the body
    /// visuals of the URDF where it has them, else inertia shapes; the target box) at t = 0.
    /// Fails if a body or frame of the model is named `lvlh` or `target`, or the target size
    /// or an arrow scale is not finite and positive.
    pub fn create(path: &Path, model: &Model, setup: &LogSetup<'_>) -> Result<Self, McapLogError> {
        let size = setup.target_size_m;
        if !size.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(McapLogError::Invalid(format!("target size {size:?} m must be finite and > 0")));
        }
        let scale = setup.arrow_scale;
        if !([scale.force_n_per_m, scale.torque_nm_per_m].iter().all(|s| s.is_finite() && *s > 0.0)) {
            return Err(McapLogError::Invalid(format!("arrow scale {scale:?} must be finite and > 0")));
        }
        let edges = frame_tree(model)?;
        let (bodies, meshes) =
            scene::body_entities_with_visuals(model, setup.urdf, Time::from_nanos(setup.epoch_unix_ns));
        let (file, partial) = crate::output_file::create_partial(path).map_err(McapLogError::Output)?;
        let options =
            compressed(mcap::WriteOptions::new()).profile("").library(concat!("cfsr ", env!("CARGO_PKG_VERSION")));
        let mut writer = options.create(BufWriter::new(file)).map_err(|e| McapLogError::mcap(path, e))?;
        let (attachments, not_attached) = provenance::attachments(setup.scenario_toml, setup.urdf, &meshes);
        write_provenance(&mut writer, path, setup, &attachments, &not_attached)?;
        let scene_schema = schemas::scene_update();
        let w = &mut writer;
        let tf = add_channel(w, path, TF_TOPIC, schemas::FRAME_TRANSFORMS, &schemas::frame_transforms())?;
        let scene = add_channel(w, path, SCENE_TOPIC, schemas::SCENE_UPDATE, &scene_schema)?;
        let markers = add_channel(w, path, MARKERS_TOPIC, schemas::SCENE_UPDATE, &scene_schema)?;
        let trail_channel = add_channel(w, path, TRAIL_TOPIC, schemas::SCENE_UPDATE, &scene_schema)?;
        let arrows = add_channel(w, path, ARROWS_TOPIC, schemas::SCENE_UPDATE, &scene_schema)?;
        let t0_stamp = Time::from_nanos(setup.epoch_unix_ns);
        let mut log = McapLog {
            writer: Some(writer),
            path: path.to_owned(),
            partial,
            model: Box::new(model.clone()),
            data: Box::new(Data::new()),
            edges,
            epoch_unix_ns: setup.epoch_unix_ns,
            arrow_scale: scale,
            trail: markers::Trail::default(),
            tf,
            scene,
            markers,
            trail_channel,
            arrows,
            json: HashMap::new(),
            buf: Vec::new(),
            transforms: Vec::new(),
            marker_update: SceneUpdate { deletions: foxglove::EmptyList, entities: Vec::new() },
            arrow_update: SceneUpdate { deletions: foxglove::EmptyList, entities: Vec::new() },
            trail_update: SceneUpdate { deletions: foxglove::EmptyList, entities: Vec::new() },
        };
        let origin = Se3::identity();
        log.transforms =
            log.edges.iter().map(|e| FrameTransform::from_placement(t0_stamp, &e.parent, &e.child, &origin)).collect();
        log.transforms.push(FrameTransform::from_placement(t0_stamp, LVLH_FRAME, TARGET_FRAME, &origin));
        let t0 = Time::from_nanos(setup.epoch_unix_ns);
        let mut entities = bodies;
        entities.push(scene::target_entity(TARGET_FRAME, size, t0));
        let update = SceneUpdate { deletions: foxglove::EmptyList, entities };
        write(&mut log.writer, &log.path, &mut log.buf, &mut log.scene, setup.epoch_unix_ns, &update)?;
        Ok(log)
    }

    /// Log time (ns since 1970) of simulation time `t` (s): the epoch plus [`log_time_ns`].
    fn stamp_ns(&self, t: f64) -> Result<u64, McapLogError> {
        Ok(self.epoch_unix_ns + log_time_ns(t)?)
    }

    /// The log file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes one `foxglove.FrameTransforms` at time `t` (s) for the configuration `q`
    /// (Pinocchio layout, relative to LVLH) and the target pose: `lvlh → base`, each
    /// `parent body → child body` (parent-relative placements of the forward kinematics),
    /// `body → operational frame`, `lvlh → target`.
    pub fn log_frames(&mut self, t: f64, q: &[f64], target: &TargetPose) -> Result<(), McapLogError> {
        let ns = self.stamp_ns(t)?;
        let lvlh_target = target.placement()?;
        forward_kinematics(&self.model, &mut self.data, q)?;
        let stamp = Time::from_nanos(ns);
        let mut transforms = std::mem::take(&mut self.transforms);
        for (transform, e) in transforms.iter_mut().zip(&self.edges) {
            let m = match e.placement {
                Placement::Joint(i) => self.data.joint_placements[i],
                Placement::Fixed(m) => m,
            };
            transform.set_placement(stamp, &m);
        }
        if let Some(target) = transforms.last_mut() {
            target.set_placement(stamp, &lvlh_target);
        }
        let batch = FrameTransforms { transforms };
        let written = write(&mut self.writer, &self.path, &mut self.buf, &mut self.tf, ns, &batch);
        self.transforms = batch.transforms;
        written
    }

    /// Writes `value` as JSON on `topic` at time `t` (s). The channel is created on first use,
    /// with schema `cfsr.<topic>` (slashes → dots) inferred from this first value
    /// ([`schemas::infer`]); later values should keep its shape. Non-finite numbers are
    /// written as `null`. The topics of the 3-D view are reserved.
    pub fn log_json<T: Serialize>(&mut self, topic: &str, t: f64, value: &T) -> Result<(), McapLogError> {
        let ns = self.stamp_ns(t)?;
        if topic.is_empty() || SCENE_TOPICS.contains(&topic) {
            return Err(McapLogError::Invalid(format!("topic `{topic}` is empty or reserved for the 3-D view")));
        }
        if !self.json.contains_key(topic) {
            let name = format!("cfsr.{}", topic.trim_start_matches('/').replace('/', "."));
            let schema = schemas::infer(&serde_json::to_value(value)?);
            let channel = add_channel(writer(&mut self.writer)?, &self.path, topic, &name, &schema)?;
            self.json.insert(topic.to_owned(), channel);
        }
        let Some(channel) = self.json.get_mut(topic) else {
            return Err(McapLogError::Invalid(format!("topic `{topic}` has no channel")));
        };
        let path = &self.path;
        write_with(&mut self.writer, path, &mut self.buf, channel, ns, |out| serde_json::to_writer(out, value))
    }

    /// Writes the markers of one step at time `t` (s): on [`MARKERS_TOPIC`] the grasp point
    /// and the end-effector trail since the last keyframe (in `lvlh`), on [`TRAIL_TOPIC`] the
    /// whole trail when a keyframe is due, on [`ARROWS_TOPIC`] the wrench arrows (in the base
    /// frame). Each entity replaces the previous one of its id.
    pub fn log_markers(&mut self, t: f64, m: &Markers) -> Result<(), McapLogError> {
        let ns = self.stamp_ns(t)?;
        let stamp = Time::from_nanos(ns);
        let entities = &mut self.marker_update.entities;
        let mut n = 0;
        if let Some(p) = m.grasp_point_L {
            markers::set_grasp(markers::entity_at(entities, n, stamp, LVLH_FRAME, markers::GRASP_ENTITY_ID), p)?;
            n += 1;
        }
        if let Some(p) = m.end_effector_L {
            check_finite("end-effector position", &p)?;
            if let Some(keyframe) = self.trail.push(p) {
                let whole = &mut self.trail_update.entities;
                markers::set_trail(markers::entity_at(whole, 0, stamp, LVLH_FRAME, markers::TRAIL_ENTITY_ID), keyframe);
                let update = &self.trail_update;
                write(&mut self.writer, &self.path, &mut self.buf, &mut self.trail_channel, ns, update)?;
            }
            let id = markers::TRAIL_RECENT_ENTITY_ID;
            markers::set_trail(markers::entity_at(entities, n, stamp, LVLH_FRAME, id), self.trail.recent());
            n += 1;
        }
        entities.truncate(n);
        write(&mut self.writer, &self.path, &mut self.buf, &mut self.markers, ns, &self.marker_update)?;
        if m.commanded_B.is_some() || m.arm_reaction_B.is_some() {
            let base = self.model.body_names()[0].as_str();
            markers::set_arrow_entities(&mut self.arrow_update.entities, stamp, base, m, &self.arrow_scale)?;
            write(&mut self.writer, &self.path, &mut self.buf, &mut self.arrows, ns, &self.arrow_update)?;
        }
        Ok(())
    }

    /// Closes the current chunk and flushes it to the operating system, so that a reader of
    /// the `.partial` file sees every message so far even if the process is then killed.
    pub fn flush(&mut self) -> Result<(), McapLogError> {
        writer(&mut self.writer)?.flush().map_err(|e| McapLogError::mcap(&self.path, e))
    }

    /// Finishes the file (last chunk, summary, indexes, footer), flushes it to disk and
    /// renames it to its final path.
    pub fn finish(mut self) -> Result<(), McapLogError> {
        self.finish_file()
    }

    /// [`McapLog::finish`] through a reference (for `Drop`); does nothing the second time.
    fn finish_file(&mut self) -> Result<(), McapLogError> {
        let Some(mut writer) = self.writer.take() else { return Ok(()) };
        let io = |source| McapLogError::Io { path: self.path.clone(), source };
        let finished = writer
            .finish()
            .map_err(|e| McapLogError::mcap(&self.path, e))
            .and_then(|_| writer.into_inner().into_inner().map_err(|e| io(e.into_error())));
        match finished {
            Ok(file) => crate::output_file::commit(file, &self.partial, &self.path).map_err(McapLogError::Output),
            Err(e) => {
                let _ = std::fs::remove_file(&self.partial);
                Err(e)
            }
        }
    }
}

impl Drop for McapLog {
    /// Finishes the file if [`McapLog::finish`] was not called (errors are dropped here; call
    /// `finish` to see them).
    fn drop(&mut self) {
        let _ = self.finish_file();
    }
}

type Writer = mcap::Writer<BufWriter<File>>;

fn writer(w: &mut Option<Writer>) -> Result<&mut Writer, McapLogError> {
    w.as_mut().ok_or_else(|| McapLogError::Invalid("the log is already finished".into()))
}

/// Writes the metadata record and the attachments at the start of the file.
fn write_provenance(
    w: &mut Writer,
    path: &Path,
    setup: &LogSetup<'_>,
    attachments: &[provenance::Attachment],
    not_attached: &[String],
) -> Result<(), McapLogError> {
    let urdf = setup.urdf.map_or_else(|| "built-in".to_owned(), |p| p.display().to_string());
    let entries = [
        ("cfsr_version", env!("CARGO_PKG_VERSION").to_owned()),
        ("command_line", provenance::command_line()),
        ("scenario_name", setup.scenario_name.to_owned()),
        ("epoch_unix_ns", setup.epoch_unix_ns.to_string()),
        ("robot_urdf", urdf),
        ("arrow_force_n_per_m", setup.arrow_scale.force_n_per_m.to_string()),
        ("arrow_torque_nm_per_m", setup.arrow_scale.torque_nm_per_m.to_string()),
        ("not_attached", not_attached.join("\n")),
    ];
    let metadata: BTreeMap<String, String> = entries.into_iter().map(|(k, v)| (k.to_owned(), v)).collect();
    let mcap_error = |e| McapLogError::mcap(path, e);
    w.write_metadata(&mcap::records::Metadata { name: provenance::METADATA_NAME.into(), metadata })
        .map_err(mcap_error)?;
    for a in attachments {
        w.attach(&mcap::Attachment {
            log_time: setup.epoch_unix_ns,
            create_time: setup.epoch_unix_ns,
            name: a.name.clone(),
            media_type: a.media_type.into(),
            data: Cow::Borrowed(&a.data),
        })
        .map_err(mcap_error)?;
    }
    Ok(())
}

/// Adds a JSON channel on `topic` with the JSON Schema `schema` named `name` to the log of `path`.
fn add_channel(
    w: &mut Writer,
    path: &Path,
    topic: &str,
    name: &str,
    schema: &serde_json::Value,
) -> Result<Channel, McapLogError> {
    let mcap_error = |e| McapLogError::mcap(path, e);
    let schema_id = w.add_schema(name, "jsonschema", &serde_json::to_vec(schema)?).map_err(mcap_error)?;
    let id = w.add_channel(schema_id, topic, "json", &BTreeMap::new()).map_err(mcap_error)?;
    Ok(Channel { id, sequence: 0 })
}

/// Writes the Foxglove `message` ([`json::WriteJson`]) on `channel` at log time `ns` to the
/// log of `path`.
fn write<T: json::WriteJson>(
    w: &mut Option<Writer>,
    path: &Path,
    buf: &mut Vec<u8>,
    channel: &mut Channel,
    ns: u64,
    message: &T,
) -> Result<(), McapLogError> {
    write_with(w, path, buf, channel, ns, |out| message.write_json(out))
}

/// Writes on `channel` at log time `ns` the message that `fill` serialises into `buf` (cleared
/// first, its capacity kept from one message to the next) to the log of `path`.
fn write_with(
    w: &mut Option<Writer>,
    path: &Path,
    buf: &mut Vec<u8>,
    channel: &mut Channel,
    ns: u64,
    fill: impl FnOnce(&mut Vec<u8>) -> Result<(), serde_json::Error>,
) -> Result<(), McapLogError> {
    buf.clear();
    fill(buf)?;
    let header = mcap::records::MessageHeader {
        channel_id: channel.id,
        sequence: channel.sequence,
        log_time: ns,
        publish_time: ns,
    };
    writer(w)?.write_to_known_channel(&header, buf).map_err(|e| McapLogError::mcap(path, e))?;
    channel.sequence = channel.sequence.wrapping_add(1);
    Ok(())
}

/// The frame tree fixed by the model: `lvlh → base`, each `parent body → child body`, and each
/// `body → operational frame` (frames other than the bodies' own). Names `lvlh` and `target`
/// are reserved.
fn frame_tree(model: &Model) -> Result<Vec<Edge>, McapLogError> {
    let names = model.body_names();
    let reserved = |n: &str| n == LVLH_FRAME || n == TARGET_FRAME;
    if let Some(f) = model.frames().iter().find(|f| reserved(f.name.as_str())) {
        return Err(McapLogError::Invalid(format!(
            "frame `{}` of the model collides with a frame name the log reserves (`{LVLH_FRAME}`, `{TARGET_FRAME}`)",
            f.name
        )));
    }
    let mut edges =
        vec![Edge { parent: LVLH_FRAME.into(), child: names[0].to_string(), placement: Placement::Joint(0) }];
    for (k, joint) in model.joints().iter().enumerate() {
        edges.push(Edge {
            parent: names[joint.parent].to_string(),
            child: names[k + 1].to_string(),
            placement: Placement::Joint(k + 1),
        });
    }
    for f in model.frames().iter().filter(|f| f.name != names[f.body]) {
        edges.push(Edge {
            parent: names[f.body].to_string(),
            child: f.name.to_string(),
            placement: Placement::Fixed(f.placement),
        });
    }
    Ok(edges)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_time_rounds_to_nanoseconds_and_rejects_bad_times() {
        assert_eq!(log_time_ns(1.5).unwrap(), 1_500_000_000);
        assert_eq!(log_time_ns(0.01 * 3.0).unwrap(), 30_000_000);
        for bad in [-1e-3, f64::NAN, f64::INFINITY, 5e9] {
            assert!(log_time_ns(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn target_quaternion_off_unit_norm_is_rejected() {
        let bad = TargetPose { r_TL_L: [0.0; 3], q_TL_xyzw: [0.0, 0.0, 0.0, 1.1] };
        let msg = bad.placement().unwrap_err().to_string();
        assert!(msg.contains("norm 1.1"), "{msg}");
        let nan = TargetPose { r_TL_L: [f64::NAN, 0.0, 0.0], q_TL_xyzw: [0.0, 0.0, 0.0, 1.0] };
        assert!(nan.placement().unwrap_err().to_string().contains("r_TL_L[0]"));
    }
}
