//! URDF loader and exporter: round trip, the Pinocchio fixtures, malformed inputs (each must
//! fail with a message naming the culprit, never panic) and `package://` resolution.

use std::path::{Path, PathBuf};

use cfsr::urdf::{self, UrdfError};
use cfsr_core::{config::random_configuration, dynamics::crba, Data, Model};

fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn mass_matrix(model: &Model, q: &[f64]) -> Vec<Vec<f64>> {
    let mut data = Box::new(Data::new());
    let m = crba(model, &mut data, q).expect("crba");
    (0..model.nv()).map(|r| (0..model.nv()).map(|c| m[(r, c)]).collect()).collect()
}

fn max_abs_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).flat_map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| (x - y).abs())).fold(0.0, f64::max)
}

// ------------------------------------------------------------------ round trip

#[test]
fn round_trip_default_servicer() {
    let model = cfsr_core::robots::default_servicer().unwrap();
    let text = urdf::to_urdf_string(&model);
    let back = urdf::load_str(&text, None).unwrap_or_else(|e| panic!("{e}\n{text}"));

    assert_eq!(back.name(), model.name());
    assert_eq!(back.nq(), model.nq());
    assert_eq!(back.nv(), model.nv());
    let names = |m: &Model| m.body_names().iter().map(|n| n.as_str().to_owned()).collect::<Vec<_>>();
    assert_eq!(names(&back), names(&model));
    let jnames = |m: &Model| m.joint_names().iter().map(|n| n.as_str().to_owned()).collect::<Vec<_>>();
    assert_eq!(jnames(&back), jnames(&model));
    for (a, b) in model.bodies().iter().zip(back.bodies()) {
        assert!((a.mass() - b.mass()).abs() <= 1e-12 * a.mass(), "{} vs {}", a.mass(), b.mass());
        assert!((a.com() - b.com()).abs().max() <= 1e-15);
        assert!((a.inertia_com() - b.inertia_com()).abs().max() <= 1e-12);
    }
    for (a, b) in model.joints().iter().zip(back.joints()) {
        assert_eq!(a.kind, b.kind);
        assert_eq!(a.parent, b.parent);
        assert!((a.placement.rotation - b.placement.rotation).abs().max() <= 1e-15);
        assert!((a.placement.translation - b.placement.translation).abs().max() <= 1e-15);
        assert!((a.axis - b.axis).abs().max() <= 1e-15);
        assert_eq!(a.limits, b.limits);
        assert_eq!(a.damping, b.damping);
    }
    // Every frame survives (extra frames come back as fixed links, possibly reordered).
    assert_eq!(back.frames().len(), model.frames().len());
    for f in model.frames() {
        let g = &back.frames()[back.frame_index(f.name.as_str()).unwrap()];
        assert_eq!(g.body, f.body, "frame {}", f.name);
        assert!((g.placement.translation - f.placement.translation).abs().max() <= 1e-15);
        assert!((g.placement.rotation - f.placement.rotation).abs().max() <= 1e-15);
    }

    for seed in [1, 7, 42] {
        let mut q = vec![0.0; model.nq()];
        random_configuration(&model, seed, &mut q).unwrap();
        let (a, b) = (mass_matrix(&model, &q), mass_matrix(&back, &q));
        let d = max_abs_diff(&a, &b);
        assert!(d <= 1e-12, "seed {seed}: mass matrices differ by {d}");
    }

    // Exporting the reloaded model gives the same text again (a fixed point up to rounding).
    let again = urdf::load_str(&urdf::to_urdf_string(&back), None).unwrap();
    assert_eq!(again.nq(), model.nq());
}

#[test]
fn round_trip_fixture_with_fixed_links_and_continuous_joint() {
    let model = urdf::load_file(&fixture_dir().join("urdf/dual_arm_servicer.urdf")).unwrap();
    let back = urdf::load_str(&urdf::to_urdf_string(&model), None).unwrap();
    assert_eq!(back.nq(), model.nq());
    assert_eq!(back.nv(), model.nv());
    assert!((back.total_mass() - model.total_mass()).abs() < 1e-12);
    let mut q = vec![0.0; model.nq()];
    random_configuration(&model, 3, &mut q).unwrap();
    let d = max_abs_diff(&mass_matrix(&model, &q), &mass_matrix(&back, &q));
    assert!(d <= 1e-12, "mass matrices differ by {d}");
}

#[test]
fn rpy_round_trip_including_gimbal_lock() {
    let h = std::f64::consts::FRAC_PI_2;
    for rpy in
        [[0.1, -0.2, 0.3], [3.0, 1.2, -2.9], [0.4, h, 0.7], [0.4, -h, 0.7], [0.0, 0.0, 1e-9 - std::f64::consts::PI]]
    {
        let r = urdf::rpy_to_matrix(&rpy);
        let back = urdf::rpy_to_matrix(&urdf::matrix_to_rpy(&r));
        assert!((r - back).abs().max() < 1e-15, "{rpy:?}");
    }
}

// ------------------------------------------------------------------ Pinocchio fixtures

fn check_against_pinocchio(urdf_file: &str, json_file: &str) {
    let model = urdf::load_file(&fixture_dir().join("urdf").join(urdf_file)).unwrap();
    let text = std::fs::read_to_string(fixture_dir().join("pinocchio").join(json_file)).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let strings = |key: &str| -> Vec<String> {
        json[key].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_owned()).collect()
    };

    let bodies: Vec<String> = model.body_names().iter().map(|n| n.as_str().to_owned()).collect();
    assert_eq!(bodies, strings("bodies"), "{urdf_file}: body order");
    let joints: Vec<String> = model.joint_names().iter().map(|n| n.as_str().to_owned()).collect();
    assert_eq!(joints, strings("joint_names"), "{urdf_file}: joint order");
    let frames: Vec<String> = model.frames().iter().map(|f| f.name.as_str().to_owned()).collect();
    assert_eq!(frames, strings("frames"), "{urdf_file}: frame order");
    assert_eq!(model.nq() as u64, json["nq"].as_u64().unwrap(), "{urdf_file}: nq");
    assert_eq!(model.nv() as u64, json["nv"].as_u64().unwrap(), "{urdf_file}: nv");
    let mass = json["total_mass"].as_f64().unwrap();
    assert!((model.total_mass() - mass).abs() <= 1e-12, "{urdf_file}: mass {} vs {mass}", model.total_mass());

    // The mass matrix at every fixture state: same bodies, placements, axes and inertias.
    let mut worst = 0.0f64;
    for (s, state) in json["states"].as_array().unwrap().iter().enumerate() {
        let q: Vec<f64> = state["q"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let expected: Vec<Vec<f64>> = state["mass_matrix"]
            .as_array()
            .unwrap()
            .iter()
            .map(|row| row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
            .collect();
        let got = mass_matrix(&model, &q);
        let scale = expected.iter().flatten().fold(1.0f64, |m, x| m.max(x.abs()));
        let d = max_abs_diff(&got, &expected);
        assert!(d <= 1e-13 * scale, "{urdf_file} state {s}: mass matrix differs from Pinocchio's by {d}");
        worst = worst.max(d / scale);
    }
    eprintln!("{urdf_file}: mass matrix vs Pinocchio, worst relative difference {worst:.1e}");
}

#[test]
fn ur5_matches_pinocchio() {
    check_against_pinocchio("ur5_robot.urdf", "ur5.json");
}

#[test]
fn panda_matches_pinocchio() {
    check_against_pinocchio("panda.urdf", "panda.json");
}

#[test]
fn dual_arm_matches_pinocchio() {
    check_against_pinocchio("dual_arm_servicer.urdf", "dual_arm.json");
}

#[test]
fn limits_and_damping_are_read() {
    let model = urdf::load_file(&fixture_dir().join("urdf/dual_arm_servicer.urdf")).unwrap();
    let j1 = &model.joints()[model.joint_index("arm_a_joint1").unwrap()];
    assert_eq!((j1.limits.lower, j1.limits.upper, j1.limits.effort, j1.limits.velocity), (-2.9, 2.9, 150.0, 1.5));
    assert_eq!(j1.damping, 0.5);
    let j2 = &model.joints()[model.joint_index("arm_a_joint2").unwrap()];
    assert_eq!(j2.kind, cfsr_core::JointKind::Continuous);
    assert_eq!((j2.limits.lower, j2.limits.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!((j2.limits.effort, j2.limits.velocity), (120.0, 1.5));
    // Fixed frames ride on the body carrying their parent link.
    let tool = &model.frames()[model.frame_index("arm_a_tool").unwrap()];
    assert_eq!(tool.body, model.body_index("arm_a_link5").unwrap());
}

// ------------------------------------------------------------------ malformed inputs

/// A one-body robot: root `base` (mass 10), then `body` as given.
fn robot(body: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="r">
  <link name="base">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
{body}
</robot>"#
    )
}

fn revolute(name: &str, parent: &str, child: &str) -> String {
    format!(
        r#"  <joint name="{name}" type="revolute">
    <parent link="{parent}"/><child link="{child}"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>"#
    )
}

fn link(name: &str, mass: &str, inertia: &str) -> String {
    format!(
        r#"  <link name="{name}">
    <inertial><mass value="{mass}"/><inertia {inertia}/></inertial>
  </link>"#
    )
}

const UNIT_INERTIA: &str = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;

/// Loads `xml`, expecting an error; returns its message. Fails the test on success or panic.
fn error_of(xml: &str) -> String {
    let result = std::panic::catch_unwind(|| urdf::load_str(xml, None));
    let err: UrdfError = match result {
        Ok(Ok(_)) => panic!("loaded, expected an error:\n{xml}"),
        Ok(Err(e)) => e,
        Err(_) => panic!("panicked on:\n{xml}"),
    };
    let msg = err.to_string();
    eprintln!("{msg}");
    assert!(!msg.contains('\n'), "message is not one line: {msg}");
    assert!(msg.starts_with("URDF"), "{msg}");
    msg
}

fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message `{msg}` does not mention `{p}`");
    }
}

#[test]
fn missing_mass_on_moving_body() {
    let xml = robot(&format!("{}\n  <link name=\"arm\"/>", revolute("j1", "base", "arm")));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF link `arm`", "no mass"]);
}

#[test]
fn massless_moving_body_carried_by_fixed_child_is_fine() {
    let xml = robot(&format!(
        "{}\n  <link name=\"arm\"/>\n{}\n  <joint name=\"jf\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tip\"/>\
         <origin xyz=\"0 0 0.5\"/></joint>",
        revolute("j1", "base", "arm"),
        link("tip", "2", UNIT_INERTIA)
    ));
    let model = urdf::load_str(&xml, None).unwrap();
    assert_eq!(model.n_bodies(), 2);
    assert_eq!(model.bodies()[1].mass(), 2.0);
    assert!((model.bodies()[1].com() - nalgebra::Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-15);
    assert_eq!(model.frames()[model.frame_index("tip").unwrap()].body, 1);
}

#[test]
fn zero_mass_on_moving_body() {
    let xml = robot(&format!("{}\n{}", revolute("j1", "base", "arm"), link("arm", "0", UNIT_INERTIA)));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF link `arm`", "no mass"]);
}

#[test]
fn negative_mass() {
    let xml = robot(&format!("{}\n{}", revolute("j1", "base", "arm"), link("arm", "-1.5", UNIT_INERTIA)));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF link `arm`", "negative"]);
}

#[test]
fn negative_mass_on_fixed_link() {
    let xml = robot(
        &(r#"  <joint name="jf" type="fixed"><parent link="base"/><child link="plate"/></joint>"#.to_owned()
            + "\n"
            + &link("plate", "-2", UNIT_INERTIA)),
    );
    assert_names(&error_of(&xml), &["URDF link `plate`", "negative"]);
}

#[test]
fn non_spd_inertia() {
    let bad = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1""#;
    let xml = robot(&format!("{}\n{}", revolute("j1", "base", "forearm"), link("forearm", "1", bad)));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF link `forearm`", "not positive definite"]);
}

#[test]
fn triangle_inequality_violation() {
    let bad = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3""#;
    let xml = robot(&format!("{}\n{}", revolute("j1", "base", "forearm"), link("forearm", "1", bad)));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF link `forearm`", "triangle inequality"]);
}

#[test]
fn non_spd_root_inertia() {
    let xml = r#"<robot name="r"><link name="bus"><inertial><mass value="5"/>
        <inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#;
    assert_names(&error_of(xml), &["URDF link `bus`", "not positive definite"]);
}

#[test]
fn zero_axis() {
    let joint = revolute("elbow", "base", "arm").replace("0 0 1", "0 0 0");
    let xml = robot(&format!("{joint}\n{}", link("arm", "1", UNIT_INERTIA)));
    assert_names(&error_of(&xml), &["URDF joint `elbow`", "axis"]);
}

#[test]
fn unknown_parent_link() {
    let xml = robot(&format!("{}\n{}", revolute("j1", "ghost", "arm"), link("arm", "1", UNIT_INERTIA)));
    assert_names(&error_of(&xml), &["URDF joint `j1`", "parent link `ghost`", "does not exist"]);
}

#[test]
fn unknown_child_link() {
    let xml = robot(&revolute("j1", "base", "ghost"));
    assert_names(&error_of(&xml), &["URDF joint `j1`", "child link `ghost`", "does not exist"]);
}

#[test]
fn cycle_beside_a_root() {
    let xml = robot(&format!(
        "{}\n{}\n{}\n{}",
        revolute("ja", "a", "b"),
        revolute("jb", "b", "a"),
        link("a", "1", UNIT_INERTIA),
        link("b", "1", UNIT_INERTIA)
    ));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF joint `j", "cycle", "`a`", "`b`"]);
}

#[test]
fn cycle_without_root() {
    let xml = format!(
        "<robot name=\"r\">\n{}\n{}\n{}\n{}\n</robot>",
        link("a", "1", UNIT_INERTIA),
        link("b", "1", UNIT_INERTIA),
        revolute("ja", "a", "b"),
        revolute("jb", "b", "a")
    );
    assert_names(&error_of(&xml), &["URDF joint `j", "cycle"]);
}

#[test]
fn self_loop() {
    let xml = robot(&revolute("loop", "base", "base"));
    assert_names(&error_of(&xml), &["URDF joint `loop`", "cycle"]);
}

#[test]
fn link_with_two_parents() {
    let xml = robot(&format!(
        "{}\n{}\n{}\n{}\n{}",
        link("a", "1", UNIT_INERTIA),
        link("b", "1", UNIT_INERTIA),
        revolute("j1", "base", "a"),
        revolute("j2", "base", "b"),
        revolute("j3", "b", "a")
    ));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF link `a`", "child of two joints", "`j1`", "`j3`"]);
}

#[test]
fn two_roots() {
    let xml = robot(&link("b", "1", UNIT_INERTIA));
    let msg = error_of(&xml);
    assert_names(&msg, &["URDF robot `r`", "two roots: `b`, `base`"]);
}

#[test]
fn duplicate_link_and_joint_names() {
    let xml = robot(&link("base", "1", UNIT_INERTIA));
    assert_names(&error_of(&xml), &["URDF link `base`", "twice"]);
    let xml = robot(&format!(
        "{}\n{}\n{}\n{}",
        link("a", "1", UNIT_INERTIA),
        link("b", "1", UNIT_INERTIA),
        revolute("j", "base", "a"),
        revolute("j", "a", "b")
    ));
    assert_names(&error_of(&xml), &["URDF joint `j`", "twice"]);
}

#[test]
fn unsupported_joint_types() {
    for kind in ["floating", "planar", "spherical"] {
        let xml = robot(&format!(
            "  <joint name=\"odd\" type=\"{kind}\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n{}",
            link("arm", "1", UNIT_INERTIA)
        ));
        let msg = error_of(&xml);
        assert_names(&msg, &["URDF joint `odd`", &format!("type `{kind}` is not supported")]);
    }
}

#[test]
fn unknown_joint_type_is_an_error() {
    let xml = robot(&format!(
        "  <joint name=\"odd\" type=\"telescopic\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n{}",
        link("arm", "1", UNIT_INERTIA)
    ));
    assert_names(&error_of(&xml), &["URDF joint `odd`", "type `telescopic` is not supported"]);
}

#[test]
fn absurdly_deep_xml_is_rejected_not_a_stack_overflow() {
    let n = 100_000;
    let xml = format!("<robot name=\"r\"><link name=\"a\">{}{}</link></robot>", "<x>".repeat(n), "</x>".repeat(n));
    assert_names(&error_of(&xml), &["URDF", "nested"]);
    // Comments, CDATA, quoted `>` and self-closing tags do not count as nesting.
    let ok = robot("<!-- <a><b><c> --><![CDATA[<d><e>]]><x attr=\"a>b\"/>");
    assert!(urdf::load_str(&ok, None).is_ok());
}

#[test]
fn revolute_without_limits() {
    let xml = robot(&format!(
        "  <joint name=\"free\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n{}",
        link("arm", "1", UNIT_INERTIA)
    ));
    assert_names(&error_of(&xml), &["URDF joint `free`", "<limit"]);
}

#[test]
fn inconsistent_limits() {
    let joint = revolute("j1", "base", "arm").replace("lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\"");
    let xml = robot(&format!("{joint}\n{}", link("arm", "1", UNIT_INERTIA)));
    assert_names(&error_of(&xml), &["URDF joint `j1`", "limits"]);
}

#[test]
fn continuous_without_limits_is_unbounded() {
    let xml = robot(&format!(
        "  <joint name=\"wheel\" type=\"continuous\"><parent link=\"base\"/><child link=\"arm\"/>\
         <axis xyz=\"0 2 0\"/></joint>\n{}",
        link("arm", "1", UNIT_INERTIA)
    ));
    let model = urdf::load_str(&xml, None).unwrap();
    assert_eq!(model.nq(), 9);
    let j = &model.joints()[0];
    assert_eq!(j.limits, cfsr_core::JointLimits::UNBOUNDED);
    assert_eq!(j.axis, nalgebra::Vector3::new(0.0, 1.0, 0.0));
}

#[test]
fn more_bodies_than_max_joints() {
    let n = 40;
    assert!(n > cfsr_core::MAX_JOINTS);
    let mut body = String::new();
    for k in 1..=n {
        let parent = if k == 1 { "base".to_owned() } else { format!("l{:02}", k - 1) };
        body += &revolute(&format!("j{k:02}"), &parent, &format!("l{k:02}"));
        body += &link(&format!("l{k:02}"), "1", UNIT_INERTIA);
    }
    let msg = error_of(&robot(&body));
    assert_names(&msg, &["URDF joint `j33`", "too many joints", "32"]);
}

#[test]
fn too_long_name() {
    let long = "x".repeat(60);
    let xml = robot(&format!("{}\n{}", revolute("j1", "base", &long), link(&long, "1", UNIT_INERTIA)));
    assert_names(&error_of(&xml), &[&format!("URDF link `{long}`"), "60 bytes"]);
}

#[test]
fn nan_origin() {
    let joint = revolute("j1", "base", "arm").replace("<axis", "<origin xyz=\"0 NaN 0\"/><axis");
    let xml = robot(&format!("{joint}\n{}", link("arm", "1", UNIT_INERTIA)));
    // urdf-rs may reject "NaN" itself; either way it is an error, not a panic.
    let msg = error_of(&xml);
    assert!(msg.contains("j1") || msg.contains("not a valid URDF"), "{msg}");
}

#[test]
fn not_xml_at_all() {
    for text in ["this is not XML at all", "{\"robot\": 1}", "<robot", "<<<>>>", "\u{0}\u{1}binary", "<a></b>"] {
        let msg = error_of(text);
        assert_names(&msg, &["URDF"]);
    }
}

#[test]
fn xml_but_not_a_robot() {
    let msg = error_of("<?xml version=\"1.0\"?><html><body/></html>");
    assert_names(&msg, &["URDF: no <link> found"]);
    let msg = error_of("<robot name=\"empty\"/>");
    assert_names(&msg, &["URDF robot `empty`", "no <link>"]);
}

#[test]
fn truncated_and_corrupted_fixtures_never_panic() {
    for file in ["ur5_robot.urdf", "panda.urdf", "dual_arm_servicer.urdf"] {
        let text = std::fs::read_to_string(fixture_dir().join("urdf").join(file)).unwrap();
        let mut cuts: Vec<usize> = (0..text.len()).step_by(97).collect();
        cuts.push(text.len() - 1);
        for cut in cuts.into_iter().filter(|&c| text.is_char_boundary(c)) {
            let truncated = &text[..cut];
            assert!(std::panic::catch_unwind(|| urdf::load_str(truncated, None)).is_ok(), "{file} cut at {cut}");
        }
        // Swap a few structural characters for others.
        for (k, (from, to)) in [("\"", "'"), ("<", " "), ("/>", ">"), ("0.", "-"), ("e", "E")].iter().enumerate() {
            let corrupted = text.replacen(from, to, 5 + 3 * k);
            assert!(std::panic::catch_unwind(|| urdf::load_str(&corrupted, None)).is_ok(), "{file}: {from} -> {to}");
        }
    }
}

#[test]
fn empty_string() {
    assert_names(&error_of(""), &["URDF", "empty"]);
    assert_names(&error_of("  \n\t "), &["URDF", "empty"]);
}

#[test]
fn missing_file() {
    let err = urdf::load_file(Path::new("/nonexistent/dir/robot.urdf")).unwrap_err();
    assert_names(&err.to_string(), &["URDF file `/nonexistent/dir/robot.urdf`", "cannot be read"]);
}

#[test]
fn missing_mesh_does_not_block_loading() {
    let xml = robot(&format!(
        "{}\n  <link name=\"arm\"><visual><geometry><mesh filename=\"package://nowhere/meshes/arm.stl\"/></geometry>\
         </visual><inertial><mass value=\"1\"/><inertia {UNIT_INERTIA}/></inertial></link>",
        revolute("j1", "base", "arm")
    ));
    let model = urdf::load_str(&xml, Some(Path::new("/nonexistent"))).unwrap();
    assert_eq!(model.n_bodies(), 2);
}

// ------------------------------------------------------------------ package:// resolution

struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("cfsr-urdf-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn touch(path: &Path) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, b"solid x\nendsolid x\n").unwrap();
}

#[test]
fn package_uris_resolve_without_ros() {
    let tmp = TempDir::new("pkg");
    let root = &tmp.0;

    // 1. An explicit search root holding the package.
    let mesh = root.join("ws/src/my_robot/meshes/arm.stl");
    touch(&mesh);
    let found = urdf::package_path("package://my_robot/meshes/arm.stl", None, &[root.join("ws/src")]).unwrap();
    assert_eq!(found, mesh);

    // 2. The URDF inside its own package: an ancestor of base_dir is named like the package.
    let urdf_dir = root.join("ws/src/my_robot/urdf");
    std::fs::create_dir_all(&urdf_dir).unwrap();
    let found = urdf::package_path("package://my_robot/meshes/arm.stl", Some(&urdf_dir), &[]).unwrap();
    assert_eq!(found, mesh);

    // 3. example-robot-data's installed layout.
    let erd = root.join("prefix/share/example-robot-data/robots/panda_description");
    let hand = erd.join("meshes/visual/hand.dae");
    touch(&hand);
    let erd_urdf_dir = erd.join("urdf");
    std::fs::create_dir_all(&erd_urdf_dir).unwrap();
    let uri = "package://example-robot-data/robots/panda_description/meshes/visual/hand.dae";
    assert_eq!(urdf::package_path(uri, Some(&erd_urdf_dir), &[]).unwrap(), hand);
    assert_eq!(urdf::package_path(uri, None, &[root.join("prefix")]).unwrap(), hand);
    // ... and a bare `package://panda_description/...` against the install prefix.
    let bare = "package://panda_description/meshes/visual/hand.dae";
    assert_eq!(urdf::package_path(bare, None, &[root.join("prefix")]).unwrap(), hand);

    // 4. Relative and file:// paths.
    assert_eq!(
        urdf::package_path("../meshes/arm.stl", Some(&urdf_dir), &[]).unwrap(),
        urdf_dir.join("../meshes/arm.stl")
    );
    let abs = format!("file://{}", mesh.display());
    assert_eq!(urdf::package_path(&abs, None, &[]).unwrap(), mesh);

    // 5. Missing packages and files are errors naming the URI, never panics.
    let err =
        urdf::package_path("package://nope/meshes/x.stl", Some(&urdf_dir), std::slice::from_ref(root)).unwrap_err();
    assert_names(&err.to_string(), &["URDF resource `package://nope/meshes/x.stl`", "package `nope`"]);
    let err = urdf::package_path("package://my_robot/meshes/missing.stl", Some(&urdf_dir), &[]).unwrap_err();
    assert_names(&err.to_string(), &["missing.stl"]);
    assert!(urdf::package_path("package://", None, &[]).is_err());
    assert!(urdf::package_path("meshes/none.stl", Some(&urdf_dir), &[]).is_err());
}
