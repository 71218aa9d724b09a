//! [`Model`] → URDF text.

use std::collections::HashSet;
use std::fmt::Write;

use cfsr_core::spatial::Se3;
use cfsr_core::{Body, JointKind, Model};

use super::matrix_to_rpy;

/// Writes `model` as a URDF document.
///
/// * Every body becomes a `<link>` whose `<inertial>` holds its mass, its centre of mass as the
///   origin (rpy 0) and its inertia about the CoM (no `<inertial>` for a massless body).
/// * Every joint becomes a `<joint>` with its origin (xyz, and rpy extracted from the rotation
///   as fixed-axis roll-pitch-yaw), axis, limits and damping; continuous joints are written
///   `type="continuous"` (with a `<limit>` only for finite effort/velocity limits).
/// * Every extra frame (one that is not a body's own frame) becomes a massless link attached to
///   its body by a fixed joint named `<frame>_joint` (suffixed `_2`, `_3`, ... if taken).
///
/// Floats are printed in Rust's shortest round-trip form, so [`super::load_str`] of the result
/// reproduces the model to rounding (~1e-15). The loader orders sibling joints by name (as
/// Pinocchio does), so bodies come back in the same order when the model's sibling joints are
/// already in name order.
pub fn to_urdf_string(model: &Model) -> String {
    let mut s = String::new();
    let names = model.body_names();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(s, "<!-- Written by cfsr {} from a cfsr-core model. -->", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(s, "<robot name=\"{}\">", esc(model.name()));
    write_link(&mut s, names[0].as_str(), Some(&model.bodies()[0]));
    for (k, (joint, jname)) in model.joints().iter().zip(model.joint_names()).enumerate() {
        let kind = match joint.kind {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"{kind}\">", esc(jname.as_str()));
        let _ = writeln!(s, "    <parent link=\"{}\"/>", esc(names[joint.parent].as_str()));
        let _ = writeln!(s, "    <child link=\"{}\"/>", esc(names[k + 1].as_str()));
        write_origin(&mut s, &joint.placement);
        let a = joint.axis;
        let _ = writeln!(s, "    <axis xyz=\"{} {} {}\"/>", num(a.x), num(a.y), num(a.z));
        let l = &joint.limits;
        match joint.kind {
            JointKind::Continuous => {
                if l.effort.is_finite() || l.velocity.is_finite() {
                    let _ = writeln!(s, "    <limit effort=\"{}\" velocity=\"{}\"/>", num(l.effort), num(l.velocity));
                }
            }
            _ => {
                let _ = writeln!(
                    s,
                    "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                    num(l.lower),
                    num(l.upper),
                    num(l.effort),
                    num(l.velocity)
                );
            }
        }
        if joint.damping != 0.0 {
            let _ = writeln!(s, "    <dynamics damping=\"{}\"/>", num(joint.damping));
        }
        let _ = writeln!(s, "  </joint>");
        write_link(&mut s, names[k + 1].as_str(), Some(&model.bodies()[k + 1]));
    }

    let mut joint_names: HashSet<String> = model.joint_names().iter().map(|n| n.as_str().to_owned()).collect();
    for frame in model.frames() {
        let is_body_frame = frame.name == names[frame.body];
        if is_body_frame {
            continue;
        }
        let base = format!("{}_joint", frame.name);
        let mut jname = base.clone();
        let mut n = 2;
        while joint_names.contains(&jname) {
            jname = format!("{base}_{n}");
            n += 1;
        }
        joint_names.insert(jname.clone());
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"fixed\">", esc(&jname));
        let _ = writeln!(s, "    <parent link=\"{}\"/>", esc(names[frame.body].as_str()));
        let _ = writeln!(s, "    <child link=\"{}\"/>", esc(frame.name.as_str()));
        write_origin(&mut s, &frame.placement);
        let _ = writeln!(s, "  </joint>");
        write_link(&mut s, frame.name.as_str(), None);
    }
    let _ = writeln!(s, "</robot>");
    s
}

fn write_link(s: &mut String, name: &str, body: Option<&Body>) {
    match body {
        Some(b) if b.mass() > 0.0 => {
            let c = b.com();
            let i = b.inertia_com();
            // Symmetrise: the stored inertia is symmetric up to rounding.
            let sym = |r: usize, k: usize| 0.5 * (i[(r, k)] + i[(k, r)]);
            let _ = writeln!(s, "  <link name=\"{}\">", esc(name));
            let _ = writeln!(s, "    <inertial>");
            let _ = writeln!(s, "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>", num(c.x), num(c.y), num(c.z));
            let _ = writeln!(s, "      <mass value=\"{}\"/>", num(b.mass()));
            let _ = writeln!(
                s,
                "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
                num(i[(0, 0)]),
                num(sym(0, 1)),
                num(sym(0, 2)),
                num(i[(1, 1)]),
                num(sym(1, 2)),
                num(i[(2, 2)])
            );
            let _ = writeln!(s, "    </inertial>");
            let _ = writeln!(s, "  </link>");
        }
        _ => {
            let _ = writeln!(s, "  <link name=\"{}\"/>", esc(name));
        }
    }
}

fn write_origin(s: &mut String, p: &Se3) {
    let t = p.translation;
    let [r, pitch, y] = matrix_to_rpy(&p.rotation);
    let _ = writeln!(
        s,
        "    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(t.x),
        num(t.y),
        num(t.z),
        num(r),
        num(pitch),
        num(y)
    );
}

/// Shortest round-trip decimal form (`inf`/`-inf` for infinities, which Rust parses back).
fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x }; // no "-0.0"
    format!("{x:?}")
}

/// Escapes XML attribute text.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}
