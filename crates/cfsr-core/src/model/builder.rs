use nalgebra::Vector3;

use super::{AxisDirection, Body, Frame, Joint, JointKind, JointLimits};
use crate::{
    spatial::{Se3, SpatialInertia},
    Error, Name, Result, MAX_BODIES, MAX_FRAMES, MAX_JOINTS,
};

/// A floating-base robot: body 0 is the free-flying base, body `k` (k ≥ 1) is moved by joint
/// `k - 1`. Parents always come before children, so a forward sweep over the bodies visits
/// the tree from the base out. Capacity: [`MAX_JOINTS`] joints, [`MAX_FRAMES`] frames.
///
/// Generalized coordinates (docs/model.md#state-layout, Pinocchio's free-flyer layout):
/// `q = [p (m), qx, qy, qz, qw, joint positions]` and `v = [v (m/s), ω (rad/s), joint rates]`
/// (`nv = 6 + n`), base twist relative to the reference frame in base axes. Joint `k`'s rate
/// is `v[6 + k]`; its position starts at `q[model.q_index(k)]` and takes [`Joint::nq`]
/// entries (two, `(cos θ, sin θ)`, for a continuous joint, as in Pinocchio).
#[derive(Clone, Debug)]
pub struct Model {
    name: Name,
    n_joints: usize,
    bodies: [Body; MAX_BODIES],
    body_names: [Name; MAX_BODIES],
    joints: [Joint; MAX_JOINTS],
    /// Each joint's axis direction, classified when the joint is added.
    axis_directions: [AxisDirection; MAX_JOINTS],
    joint_names: [Name; MAX_JOINTS],
    q_index: [usize; MAX_JOINTS],
    nq: usize,
    frames: [Frame; MAX_FRAMES],
    n_frames: usize,
}

const PLACEHOLDER_JOINT: Joint = Joint {
    kind: JointKind::Revolute,
    parent: 0,
    placement: Se3 {
        rotation: nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(0.0, 0.0, 0.0),
    },
    axis: Vector3::new(0.0, 0.0, 1.0),
    limits: JointLimits::UNBOUNDED,
    damping: 0.0,
};

impl Model {
    /// A model with only its base body, named `base_name`, with a body frame of that name.
    pub fn new(robot_name: &str, base_name: &str, base: Body) -> Result<Self> {
        let base_name = Name::new(base_name)?;
        let mut m = Model {
            name: Name::new(robot_name)?,
            n_joints: 0,
            bodies: [Body { inertia: SpatialInertia::zero() }; MAX_BODIES],
            body_names: [Name::empty(); MAX_BODIES],
            joints: [PLACEHOLDER_JOINT; MAX_JOINTS],
            axis_directions: [AxisDirection::Z; MAX_JOINTS],
            joint_names: [Name::empty(); MAX_JOINTS],
            q_index: [0; MAX_JOINTS],
            nq: 7,
            frames: [Frame { name: Name::empty(), body: 0, placement: Se3::identity() }; MAX_FRAMES],
            n_frames: 0,
        };
        m.bodies[0] = base;
        m.body_names[0] = base_name;
        m.push_frame(base_name, 0, Se3::identity())?;
        Ok(m)
    }

    /// Adds a joint `joint_name` moving a new body `body_name` attached to `joint.parent`;
    /// also adds the body's frame. Returns the new body's index.
    ///
    /// The axis is normalised (it must be finite and non-zero); placements must be finite
    /// with an orthonormal rotation; limits must satisfy `lower ≤ upper`, velocity, effort and
    /// damping ≥ 0.
    pub fn add_joint(&mut self, joint_name: &str, mut joint: Joint, body_name: &str, body: Body) -> Result<usize> {
        let jname = Name::new(joint_name)?;
        let bname = Name::new(body_name)?;
        if self.n_joints >= MAX_JOINTS {
            return Err(Error::CapacityExceeded { what: "joints", max: MAX_JOINTS });
        }
        if joint.parent > self.n_joints {
            return Err(Error::UnknownBody { index: joint.parent });
        }
        if self.joint_names[..self.n_joints].contains(&jname) {
            return Err(Error::DuplicateName { name: jname });
        }
        let norm = joint.axis.norm();
        if !(norm.is_finite() && norm > 1e-12) {
            return Err(Error::InvalidAxis { joint: jname });
        }
        joint.axis /= norm;
        check_placement(&joint.placement, &jname)?;
        let l = &joint.limits;
        let nonneg = |x: f64| !x.is_nan() && x >= 0.0;
        if l.lower.is_nan()
            || l.upper.is_nan()
            || l.lower > l.upper
            || !nonneg(l.velocity)
            || !nonneg(l.effort)
            || !(joint.damping.is_finite() && joint.damping >= 0.0)
        {
            return Err(Error::InvalidLimits { joint: jname });
        }
        if joint.kind == JointKind::Continuous {
            joint.limits.lower = f64::NEG_INFINITY;
            joint.limits.upper = f64::INFINITY;
        }
        let k = self.n_joints;
        let body_index = k + 1;
        self.push_frame(bname, body_index, Se3::identity())?;
        let slots = (
            self.joints.get_mut(k),
            self.axis_directions.get_mut(k),
            self.joint_names.get_mut(k),
            self.q_index.get_mut(k),
            self.bodies.get_mut(body_index),
            self.body_names.get_mut(body_index),
        );
        let (Some(j), Some(d), Some(jn), Some(qi), Some(b), Some(bn)) = slots else {
            // Ruled out by the capacity check above.
            return Err(Error::CapacityExceeded { what: "joints", max: MAX_JOINTS });
        };
        (*j, *d, *jn, *qi, *b, *bn) = (joint, AxisDirection::of(&joint.axis), jname, self.nq, body, bname);
        self.nq += joint.nq();
        self.n_joints += 1;
        Ok(body_index)
    }

    /// Adds an operational frame on `body` at `placement` (relative to the body frame).
    /// Returns the frame index.
    pub fn add_frame(&mut self, name: &str, body: usize, placement: Se3) -> Result<usize> {
        let name = Name::new(name)?;
        if body >= self.n_bodies() {
            return Err(Error::UnknownBody { index: body });
        }
        check_placement(&placement, &name)?;
        self.push_frame(name, body, placement)
    }

    /// Rigidly adds `inertia` (given in a frame placed at `placement` relative to the body
    /// frame) to `body`: how fixed joints are merged into their parent at load time.
    pub fn merge_inertia(&mut self, body: usize, placement: &Se3, inertia: &SpatialInertia) -> Result<()> {
        if body >= self.n_bodies() {
            return Err(Error::UnknownBody { index: body });
        }
        check_placement(placement, &self.body_names[body])?;
        self.bodies[body].inertia += inertia.act(placement);
        Ok(())
    }

    /// Replaces the mass properties of `body` (a [`Body`], validated when it was made): how
    /// per-body overrides of a scenario are applied.
    pub fn set_body(&mut self, body: usize, properties: Body) -> Result<()> {
        if body >= self.n_bodies() {
            return Err(Error::UnknownBody { index: body });
        }
        self.bodies[body] = properties;
        Ok(())
    }

    /// Checks that every body — after fixed links were merged into it — has a finite mass
    /// > 0 (a massless moving body makes the mass matrix singular).
    pub fn check_masses(&self) -> Result<()> {
        for (b, name) in self.bodies().iter().zip(self.body_names()) {
            if !(b.mass().is_finite() && b.mass() > 0.0) {
                return Err(Error::InvalidMass { body: *name, mass: b.mass() });
            }
        }
        Ok(())
    }

    fn push_frame(&mut self, name: Name, body: usize, placement: Se3) -> Result<usize> {
        if self.n_frames >= MAX_FRAMES {
            return Err(Error::CapacityExceeded { what: "frames", max: MAX_FRAMES });
        }
        if self.frames[..self.n_frames].iter().any(|f| f.name == name) {
            return Err(Error::DuplicateName { name });
        }
        self.frames[self.n_frames] = Frame { name, body, placement };
        self.n_frames += 1;
        Ok(self.n_frames - 1)
    }

    /// Robot name.
    pub fn name(&self) -> &str {
        self.name.as_str()
    }
    /// Number of moving joints n.
    #[inline]
    pub fn n_joints(&self) -> usize {
        // The `min` states the capacity invariant (the builder never exceeds it) to the
        // optimiser, which can then drop the bounds checks of every per-body loop
        // (docs/onboard.md#no-panic-path).
        self.n_joints.min(MAX_JOINTS)
    }
    /// Number of bodies, base included (`n + 1`).
    #[inline]
    pub fn n_bodies(&self) -> usize {
        self.n_joints() + 1
    }
    /// Configuration dimension `nq` (7 + one per joint, two per continuous joint).
    #[inline]
    pub fn nq(&self) -> usize {
        self.nq.clamp(7, crate::MAX_NQ)
    }
    /// First index of joint `k`'s entries in `q` (`k < n_joints`, else `nq`).
    #[inline]
    pub fn q_index(&self, joint: usize) -> usize {
        if joint < self.n_joints() {
            self.q_index[joint]
        } else {
            self.nq
        }
    }
    /// Configuration entries of joint `k` within a validated `q` (length [`Joint::nq`]).
    #[inline]
    /// Empty for a joint past the model or a `q` too short to hold it (validation rules both
    /// out).
    pub(crate) fn joint_q<'q>(&self, joint: usize, q: &'q [f64]) -> &'q [f64] {
        let start = self.q_index(joint);
        let len = self.joints().get(joint).map_or(0, Joint::nq);
        q.get(start..start + len).unwrap_or(&[])
    }
    /// Velocity dimension `nv = 6 + n`.
    #[inline]
    pub fn nv(&self) -> usize {
        6 + self.n_joints()
    }
    /// The bodies, base first.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies[..self.n_bodies()]
    }
    /// Body names, base first.
    pub fn body_names(&self) -> &[Name] {
        &self.body_names[..self.n_bodies()]
    }
    /// The joints; joint `k` moves body `k + 1`.
    pub fn joints(&self) -> &[Joint] {
        &self.joints[..self.n_joints()]
    }
    /// The axis direction of each joint (same order as [`Model::joints`]).
    pub(crate) fn axis_directions(&self) -> &[AxisDirection] {
        self.axis_directions.get(..self.n_joints()).unwrap_or(&[])
    }
    /// Joint names.
    pub fn joint_names(&self) -> &[Name] {
        &self.joint_names[..self.n_joints()]
    }
    /// All frames (one per body first in creation order, then the added ones).
    pub fn frames(&self) -> &[Frame] {
        &self.frames[..self.n_frames.min(MAX_FRAMES)]
    }
    /// Parent body of `body`; `None` for the base or an index past the bodies.
    pub fn parent_of(&self, body: usize) -> Option<usize> {
        (1..self.n_bodies()).contains(&body).then(|| self.joints[body - 1].parent)
    }

    /// Parent of body `1 ≤ body < n_bodies` (internal loops over valid indices).
    #[inline]
    pub(crate) fn parent(&self, body: usize) -> usize {
        // Parents come before their children: always a valid body index.
        self.joints().get(body.wrapping_sub(1)).map_or(0, |j| j.parent.min(MAX_BODIES - 1))
    }
    /// Total mass M (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies().iter().map(|b| b.mass()).sum()
    }
    /// Index of the frame called `name`.
    pub fn frame_index(&self, name: &str) -> Result<usize> {
        self.frames()
            .iter()
            .position(|f| f.name.as_str() == name)
            .ok_or(Error::UnknownName { name: name_or_truncated(name) })
    }
    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Result<usize> {
        self.body_names()
            .iter()
            .position(|b| b.as_str() == name)
            .ok_or(Error::UnknownName { name: name_or_truncated(name) })
    }
    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joint_names()
            .iter()
            .position(|b| b.as_str() == name)
            .ok_or(Error::UnknownName { name: name_or_truncated(name) })
    }
}

fn name_or_truncated(s: &str) -> Name {
    let mut end = s.len().min(crate::NAME_CAPACITY);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    Name::new(&s[..end]).unwrap_or_default()
}

fn check_placement(p: &Se3, name: &Name) -> Result<()> {
    let finite = p.rotation.iter().chain(p.translation.iter()).all(|x| x.is_finite());
    let orthonormal = (p.rotation.transpose() * p.rotation - nalgebra::Matrix3::identity()).abs().max() < 1e-9
        && p.rotation.determinant() > 0.0;
    if finite && orthonormal {
        Ok(())
    } else {
        Err(Error::InvalidPlacement { name: *name })
    }
}
