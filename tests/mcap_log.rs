//! `cfsr::mcap_log` read back with the `mcap` crate's reader: a free-floating run of the default
//! servicer logged step by step, then schemas, encodings, topics, per-channel message counts,
//! the frame tree (every frame reaches `lvlh`) and the composed chain `lvlh → … →
//! end_effector` against cfsr-core's forward kinematics (1e-9 m); a log dropped without
//! `finish` (a run stopped by an error) is still a valid, finished file.
//!
//! With `CFSR_MCAP_OUT=path` the first test also leaves its file there (for
//! `tests/mission/check_mcap.py`).
use std::{
    collections::{BTreeMap, HashMap},
    path::{Path, PathBuf},
};

use cfsr::{
    core::{
        config::random_configuration, kinematics::forward_kinematics, robots::default_servicer, spatial::Se3, Data,
        Error, Model,
    },
    mcap_log::{
        ArrowScale, LogSetup, Markers, McapLog, TargetPose, LVLH_FRAME, MARKERS_TOPIC, SCENE_TOPIC, TARGET_FRAME,
        TF_TOPIC,
    },
    sim::Simulator,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::{json, Value};

const DT: f64 = 0.01;
const STEPS: usize = 40;
const TOL_M: f64 = 1e-9;
/// Log time of t = 0: 2000-01-01T12:00:00Z (J2000), 946 728 000 s after 1970-01-01T00:00:00Z.
const EPOCH_NS: u64 = 946_728_000_000_000_000;

/// A log setup at [`EPOCH_NS`] with a target of `size_m` and no attached inputs but a scenario
/// text.
fn setup(size_m: [f64; 3]) -> LogSetup<'static> {
    LogSetup {
        epoch_unix_ns: EPOCH_NS,
        target_size_m: size_m,
        arrow_scale: ArrowScale { force_n_per_m: 10.0, torque_nm_per_m: 2.0 },
        scenario_toml: "name = \"test\"\n",
        scenario_name: "test",
        urdf: None,
    }
}

fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("cfsr_{name}_{}.mcap", std::process::id()))
}

/// The target's pose at `t`: offset from the LVLH origin, tumbling about a skew axis.
fn target_at(t: f64) -> TargetPose {
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -0.2, 0.3) * (1.0 + t));
    let c = q.quaternion().coords;
    TargetPose { r_TL_L: [4.0, -0.5, 0.25], q_TL_xyzw: [c[0], c[1], c[2], c[3]] }
}

/// A joint-torque law moving every arm joint, no base wrench.
fn control(t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]) -> Result<(), Error> {
    tau.fill(0.0);
    for (k, x) in tau[6..].iter_mut().enumerate() {
        *x = 20.0 * (3.0 * t + k as f64).sin();
    }
    Ok(())
}

/// Logs a run to `path`; returns the configurations logged, one per step.
fn write_run(path: &Path, model: &Model) -> Vec<Vec<f64>> {
    let mut sim = Simulator::new(model.clone(), None, DT).unwrap();
    let mut q0 = vec![0.0; model.nq()];
    random_configuration(model, 7, &mut q0).unwrap();
    q0[..3].copy_from_slice(&[1.5, -2.0, 0.75]);
    sim.reset(&q0, &vec![0.0; model.nv()], 0.0).unwrap();
    let mut log = McapLog::create(path, model, &setup([1.0, 1.2, 1.4])).unwrap();
    let ee = model.frame_index("end_effector").unwrap();
    let mut data = Box::new(Data::new());
    let mut logged = Vec::new();
    for k in 0..STEPS {
        let t = sim.t();
        log.log_frames(t, sim.q(), &target_at(t)).unwrap();
        log.log_json("/state", t, &json!({ "t": t, "q": sim.q(), "v": sim.v() })).unwrap();
        if k % 10 == 0 {
            forward_kinematics(model, &mut data, sim.q()).unwrap();
            let markers = Markers {
                grasp_point_L: Some([3.4, -0.5, 0.25]),
                end_effector_L: Some(data.frame_placements[ee].translation.into()),
                ..Markers::default()
            };
            log.log_markers(t, &markers).unwrap();
        }
        logged.push(sim.q().to_vec());
        sim.step(&mut control).unwrap();
    }
    log.finish().unwrap();
    logged
}

fn isometry(tf: &Value) -> Isometry3<f64> {
    let (p, r) = (&tf["translation"], &tf["rotation"]);
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
    let q = Quaternion::new(f(r, "w"), f(r, "x"), f(r, "y"), f(r, "z"));
    assert!((q.norm() - 1.0).abs() < 1e-12, "non-unit quaternion {tf}");
    Isometry3::from_parts(Translation3::new(f(p, "x"), f(p, "y"), f(p, "z")), UnitQuaternion::from_quaternion(q))
}

/// Pose of `frame` in `lvlh` composed along the parent links of one FrameTransforms message.
fn pose_in_lvlh(tree: &HashMap<String, (String, Isometry3<f64>)>, frame: &str) -> Isometry3<f64> {
    let mut pose = Isometry3::identity();
    let mut f = frame.to_owned();
    for _ in 0..=tree.len() {
        if f == LVLH_FRAME {
            return pose;
        }
        let (parent, m) = tree.get(&f).unwrap_or_else(|| panic!("frame `{f}` has no transform to its parent"));
        pose = m * pose;
        f = parent.clone();
    }
    panic!("frame `{frame}` does not reach `{LVLH_FRAME}` (cycle)");
}

fn se3_error(a: &Isometry3<f64>, b: &Se3) -> (f64, f64) {
    let dp = (a.translation.vector - b.translation).norm();
    let dr = (a.rotation.to_rotation_matrix().matrix() - b.rotation).abs().max();
    (dp, dr)
}

#[test]
fn logged_run_reads_back_with_complete_frame_tree() {
    let model = default_servicer().unwrap();
    let path = std::env::var_os("CFSR_MCAP_OUT").map(PathBuf::from).unwrap_or_else(|| temp_path("mcap_log"));
    let logged = write_run(&path, &model);
    let bytes = std::fs::read(&path).unwrap();

    // Summary: schemas, encodings, topics, counts per channel.
    let summary = mcap::Summary::read(&bytes).unwrap().expect("summary section");
    let by_topic: BTreeMap<&str, _> = summary.channels.values().map(|c| (c.topic.as_str(), c.clone())).collect();
    assert_eq!(
        by_topic.keys().copied().collect::<Vec<_>>(),
        ["/arrows", "/markers", "/scene", "/state", "/tf", "/trail"]
    );
    let expect_schema = [
        (TF_TOPIC, "foxglove.FrameTransforms"),
        (SCENE_TOPIC, "foxglove.SceneUpdate"),
        (MARKERS_TOPIC, "foxglove.SceneUpdate"),
        ("/state", "cfsr.state"),
    ];
    for (topic, name) in expect_schema {
        let c = &by_topic[topic];
        let s = c.schema.as_ref().unwrap();
        assert_eq!((s.name.as_str(), s.encoding.as_str(), c.message_encoding.as_str()), (name, "jsonschema", "json"));
        let body: Value = serde_json::from_slice(&s.data).unwrap();
        assert_eq!(body["type"], "object", "{topic}");
    }
    let stats = summary.stats.as_ref().unwrap();
    let count = |topic: &str| stats.channel_message_counts[&by_topic[topic].id];
    assert_eq!((count(TF_TOPIC), count("/state"), count(SCENE_TOPIC), count(MARKERS_TOPIC)), (40, 40, 1, 4));
    assert!(stats.chunk_count >= 1 && !summary.chunk_indexes.is_empty(), "chunked and indexed");
    assert_eq!(stats.message_end_time, EPOCH_NS + ((STEPS - 1) as f64 * DT * 1e9).round() as u64);

    // Messages: every transform message is a complete tree matching the forward kinematics.
    let mut scene_frames = Vec::new();
    let mut tf_messages = Vec::new();
    let mut streamed: HashMap<String, u64> = HashMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *streamed.entry(m.channel.topic.clone()).or_default() += 1;
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            TF_TOPIC => tf_messages.push((m.log_time, v)),
            SCENE_TOPIC | MARKERS_TOPIC => {
                for e in v["entities"].as_array().unwrap() {
                    scene_frames.push(e["frame_id"].as_str().unwrap().to_owned());
                }
            }
            _ => {}
        }
    }
    assert_eq!(streamed[TF_TOPIC], 40);
    assert_eq!(streamed["/state"], 40);
    let mut names: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
    names.extend([TARGET_FRAME]);
    for name in model.body_names() {
        assert!(scene_frames.iter().any(|f| f == name.as_str()), "no scene entity in `{name}`");
    }
    assert!(scene_frames.iter().any(|f| f == TARGET_FRAME) && scene_frames.iter().any(|f| f == LVLH_FRAME));

    let mut data = Box::new(Data::new());
    let ee = model.frame_index("end_effector").unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for (k, (log_time, msg)) in tf_messages.iter().enumerate() {
        assert_eq!(*log_time, EPOCH_NS + (k as f64 * DT * 1e9).round() as u64);
        let mut tree = HashMap::new();
        for tf in msg["transforms"].as_array().unwrap() {
            let child = tf["child_frame_id"].as_str().unwrap().to_owned();
            let prev = tree.insert(child.clone(), (tf["parent_frame_id"].as_str().unwrap().to_owned(), isometry(tf)));
            assert!(prev.is_none(), "two parents for `{child}`");
        }
        for f in names.iter().copied().chain(scene_frames.iter().map(String::as_str)) {
            pose_in_lvlh(&tree, f);
        }
        forward_kinematics(&model, &mut data, &logged[k]).unwrap();
        for (f, frame) in model.frames().iter().enumerate() {
            let (dp, dr) = se3_error(&pose_in_lvlh(&tree, frame.name.as_str()), &data.frame_placements[f]);
            worst = (worst.0.max(dp), worst.1.max(dr));
        }
        let (dp, _) = se3_error(&pose_in_lvlh(&tree, "end_effector"), &data.frame_placements[ee]);
        assert!(dp < TOL_M, "step {k}: end effector off by {dp} m");
        let t = k as f64 * DT;
        let target = target_at(t);
        let [x, y, z, w] = target.q_TL_xyzw;
        let expect = Se3::new(
            *UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().matrix(),
            target.r_TL_L.into(),
        );
        let (dp, dr) = se3_error(&pose_in_lvlh(&tree, TARGET_FRAME), &expect);
        assert!(dp < TOL_M && dr < 1e-12, "target off by {dp} m, {dr}");
    }
    eprintln!("every frame composed along /tf vs forward kinematics: {:.1e} m, {:.1e} (rotation)", worst.0, worst.1);
    assert!(worst.0 < TOL_M && worst.1 < 1e-12, "frames off by {worst:?}");
    // The arm moved: the logged chain is not the neutral one.
    let ee_first = {
        forward_kinematics(&model, &mut data, &logged[0]).unwrap();
        data.frame_placements[ee].translation
    };
    forward_kinematics(&model, &mut data, &logged[STEPS - 1]).unwrap();
    assert!((data.frame_placements[ee].translation - ee_first).norm() > 1e-4);
    if std::env::var_os("CFSR_MCAP_OUT").is_none() {
        std::fs::remove_file(&path).unwrap();
    }
}

#[test]
fn log_dropped_without_finish_is_a_valid_file() {
    let model = default_servicer().unwrap();
    let path = temp_path("mcap_dropped");
    let result = (|| -> Result<(), Box<dyn std::error::Error>> {
        let mut log = McapLog::create(&path, &model, &setup([1.0, 1.0, 1.0]))?;
        let mut q = vec![0.0; model.nq()];
        cfsr::core::config::neutral(&model, &mut q)?;
        for k in 0..5 {
            let t = k as f64 * DT;
            log.log_frames(t, &q, &TargetPose::AT_ORIGIN)?;
            log.log_json("/errors", t, &json!({ "e": k }))?;
        }
        // A run that fails: a configuration of the wrong length; `?` drops the log.
        log.log_frames(0.05, &q[1..], &TargetPose::AT_ORIGIN)?;
        Ok(())
    })();
    let err = result.unwrap_err().to_string();
    assert!(err.contains("`q` has length"), "{err}");

    let bytes = std::fs::read(&path).unwrap();
    mcap::read::footer(&bytes).expect("footer");
    let summary = mcap::Summary::read(&bytes).unwrap().expect("summary section");
    assert_eq!(summary.stats.as_ref().unwrap().message_count, 1 + 5 + 5);
    let messages: Vec<_> = mcap::MessageStream::new(&bytes).unwrap().collect::<Result<_, _>>().unwrap();
    assert_eq!(messages.len(), 11);
    for m in &messages {
        serde_json::from_slice::<Value>(&m.data).unwrap();
    }
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn bad_inputs_are_rejected_with_precise_messages() {
    let mut model = default_servicer().unwrap();
    let dir = temp_path("no_such_dir");
    let err = McapLog::create(&dir.join("x.mcap"), &model, &setup([1.0; 3])).err().unwrap().to_string();
    assert!(err.contains("x.mcap"), "{err}");
    let path = temp_path("mcap_bad");
    let err = McapLog::create(&path, &model, &setup([1.0, 0.0, 1.0])).err().unwrap().to_string();
    assert!(err.contains("target size"), "{err}");

    let mut log = McapLog::create(&path, &model, &setup([1.0; 3])).unwrap();
    let err = log.log_json("/tf", 0.0, &json!({})).unwrap_err().to_string();
    assert!(err.contains("reserved"), "{err}");
    let err = log.log_json("/state", -1.0, &json!({})).unwrap_err().to_string();
    assert!(err.contains("time -1"), "{err}");
    drop(log);

    model.add_frame(TARGET_FRAME, 0, Se3::identity()).unwrap();
    let err = McapLog::create(&path, &model, &setup([1.0; 3])).err().unwrap().to_string();
    assert!(err.contains("frame `target`"), "{err}");
    std::fs::remove_file(&path).unwrap();
}
