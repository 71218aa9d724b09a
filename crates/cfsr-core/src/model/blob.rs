//! The model blob (docs/onboard.md#model-blob): a [`Model`] as a flat byte string, so flight
//! software without a file system or a URDF parser can embed a robot generated on the ground
//! (`include_bytes!`) or receive it by uplink, and decode it without heap into the same model.
//!
//! Layout, little-endian, every `f64` as its IEEE-754 bit pattern (decoding is exact):
//!
//! * magic `CFSRMDL` + format version byte `1`;
//! * robot name, base body name (a name: one length byte, then UTF-8 bytes);
//! * the base body's spatial inertia (13 `f64`: mass, first moment, 3 × 3 inertia about the
//!   origin, row-major);
//! * one record count byte, then the records in frame order: `1` a joint (joint name, body name,
//!   kind byte 0 revolute / 1 continuous / 2 prismatic, parent body byte, placement (rotation
//!   row-major then translation, 12 `f64`), axis (3), limits lower, upper, velocity, effort,
//!   damping (5), the moved body's spatial inertia (13)), or `2` a frame (name, body byte,
//!   placement (12));
//! * the CRC-32 (IEEE 802.3, reflected, as zlib's `crc32`) of every preceding byte.
//!
//! Decoding rebuilds the model through the builder ([`Model::new`], [`Model::add_joint`],
//! [`Model::add_frame`]), so every check of a robot built in code applies, plus the inertia
//! checks of [`Body::new`] on each body.

use nalgebra::{Matrix3, Vector3};

use super::{Body, Frame, Joint, JointKind, JointLimits, Model};
use crate::{
    spatial::{Se3, SpatialInertia},
    Error, Name, Result, MAX_BODIES, MAX_FRAMES, MAX_JOINTS, NAME_CAPACITY,
};

/// First bytes of every blob: `CFSRMDL` and the format version.
const MAGIC: [u8; 8] = *b"CFSRMDL\x01";
/// Record tag of a joint and the body it moves.
const TAG_JOINT: u8 = 1;
/// Record tag of an operational frame.
const TAG_FRAME: u8 = 2;
/// Encoded bytes of a name: the length byte and the longest name.
const NAME_BYTES: usize = 1 + NAME_CAPACITY;
/// Encoded bytes of a spatial inertia.
const INERTIA_BYTES: usize = 13 * 8;
/// Encoded bytes of a placement.
const PLACEMENT_BYTES: usize = 12 * 8;
/// Largest joint record (bytes).
const JOINT_RECORD_BYTES: usize = 1 + 2 * NAME_BYTES + 2 + PLACEMENT_BYTES + 8 * 8 + INERTIA_BYTES;
/// Largest frame record (bytes).
const FRAME_RECORD_BYTES: usize = 1 + NAME_BYTES + 1 + PLACEMENT_BYTES;

/// Largest blob of any model within the capacity (bytes): a buffer of this size holds every
/// [`Model::to_blob`] output.
pub const MAX_BLOB_BYTES: usize = MAGIC.len()
    + 2 * NAME_BYTES
    + INERTIA_BYTES
    + 1
    + MAX_JOINTS * JOINT_RECORD_BYTES
    + (MAX_FRAMES - MAX_BODIES) * FRAME_RECORD_BYTES
    + 4;

impl Model {
    /// Writes the model's blob (docs/onboard.md#model-blob) into `out` and returns its length
    /// (bytes); fails with [`Error::CapacityExceeded`] when `out` is shorter than the blob
    /// ([`MAX_BLOB_BYTES`] is always enough).
    pub fn to_blob(&self, out: &mut [u8]) -> Result<usize> {
        let mut w = Writer { out, at: 0 };
        w.bytes(&MAGIC)?;
        w.name(self.name())?;
        w.name(self.body_names().first().map_or("", |n| n.as_str()))?;
        w.inertia(&self.bodies().first().map_or(SpatialInertia::zero(), |b| b.inertia))?;
        let records = self.frames().len().saturating_sub(1);
        w.byte(u8::try_from(records).map_err(|_| Error::CapacityExceeded { what: "frames", max: MAX_FRAMES })?)?;
        for (index, frame) in self.frames().iter().enumerate().skip(1) {
            match self.moved_by(index, frame) {
                Some(joint) => self.write_joint(&mut w, joint)?,
                None => {
                    w.byte(TAG_FRAME)?;
                    w.name(frame.name.as_str())?;
                    w.index(frame.body)?;
                    w.placement(&frame.placement)?;
                }
            }
        }
        let crc = crc32(w.out.get(..w.at).unwrap_or(&[]));
        w.bytes(&crc.to_le_bytes())?;
        Ok(w.at)
    }

    /// Decodes a blob written by [`Model::to_blob`]; fails with [`Error::InvalidBlob`] on a
    /// truncated, corrupted (CRC) or malformed blob, and with the builder's errors on an
    /// invalid robot.
    pub fn from_blob(blob: &[u8]) -> Result<Model> {
        let payload_len =
            blob.len().checked_sub(4).ok_or(Error::InvalidBlob { offset: 0, what: "shorter than a CRC" })?;
        let (payload, crc) = blob.split_at(payload_len);
        if crc32(payload).to_le_bytes() != crc {
            return Err(Error::InvalidBlob { offset: payload_len, what: "CRC-32 does not match the contents" });
        }
        let mut r = Reader { blob: payload, at: 0 };
        if r.take(MAGIC.len())? != MAGIC {
            return Err(Error::InvalidBlob { offset: 0, what: "not a cfsr model blob of format 1" });
        }
        let robot = r.name()?;
        let base_name = r.name()?;
        let base = Body { inertia: r.inertia()? };
        let mut model = Model::new(robot.as_str(), base_name.as_str(), base)?;
        for _ in 0..r.byte()? {
            match r.byte()? {
                TAG_JOINT => {
                    let joint_name = r.name()?;
                    let body_name = r.name()?;
                    let kind = match r.byte()? {
                        0 => JointKind::Revolute,
                        1 => JointKind::Continuous,
                        2 => JointKind::Prismatic,
                        _ => return Err(r.invalid("unknown joint kind")),
                    };
                    let parent = usize::from(r.byte()?);
                    let placement = r.placement()?;
                    let axis = r.vector()?;
                    let limits = JointLimits { lower: r.f64()?, upper: r.f64()?, velocity: r.f64()?, effort: r.f64()? };
                    let damping = r.f64()?;
                    let body = Body { inertia: r.inertia()? };
                    let joint = Joint { kind, parent, placement, axis, limits, damping };
                    model.add_joint(joint_name.as_str(), joint, body_name.as_str(), body)?;
                }
                TAG_FRAME => {
                    let name = r.name()?;
                    let body = usize::from(r.byte()?);
                    let placement = r.placement()?;
                    model.add_frame(name.as_str(), body, placement)?;
                }
                _ => return Err(r.invalid("unknown record tag")),
            }
        }
        if r.at != payload.len() {
            return Err(r.invalid("bytes after the last record"));
        }
        model.check_masses()?;
        for (body, name) in model.bodies().iter().zip(model.body_names()) {
            Body::new(name, body.mass(), body.com(), body.inertia_com())?;
        }
        Ok(model)
    }

    /// The joint whose body frame is frame `index`: the first frame on a moving body is the
    /// one [`Model::add_joint`] created with it.
    fn moved_by(&self, index: usize, frame: &Frame) -> Option<usize> {
        let first_on_body = self.frames().iter().position(|f| f.body == frame.body);
        (frame.body >= 1 && first_on_body == Some(index)).then(|| frame.body - 1)
    }

    /// Writes the record of joint `k` and the body it moves.
    fn write_joint(&self, w: &mut Writer<'_>, k: usize) -> Result<()> {
        let unknown = Error::UnknownJoint { index: k };
        let joint = self.joints().get(k).ok_or(unknown)?;
        w.byte(TAG_JOINT)?;
        w.name(self.joint_names().get(k).ok_or(unknown)?.as_str())?;
        w.name(self.body_names().get(k + 1).ok_or(unknown)?.as_str())?;
        w.byte(match joint.kind {
            JointKind::Revolute => 0,
            JointKind::Continuous => 1,
            JointKind::Prismatic => 2,
        })?;
        w.index(joint.parent)?;
        w.placement(&joint.placement)?;
        w.vector(&joint.axis)?;
        let l = &joint.limits;
        for x in [l.lower, l.upper, l.velocity, l.effort, joint.damping] {
            w.f64(x)?;
        }
        w.inertia(&self.bodies().get(k + 1).ok_or(unknown)?.inertia)
    }
}

/// Appends to a caller's buffer; every write checks the remaining room.
struct Writer<'a> {
    out: &'a mut [u8],
    at: usize,
}

impl Writer<'_> {
    /// Appends raw bytes.
    fn bytes(&mut self, src: &[u8]) -> Result<()> {
        let full = Error::CapacityExceeded { what: "blob buffer bytes", max: self.out.len() };
        let end = self.at.checked_add(src.len()).ok_or(full)?;
        self.out.get_mut(self.at..end).ok_or(full)?.copy_from_slice(src);
        self.at = end;
        Ok(())
    }
    /// Appends one byte.
    fn byte(&mut self, b: u8) -> Result<()> {
        self.bytes(&[b])
    }
    /// Appends a body index (bodies fit in one byte: [`MAX_BODIES`] < 256).
    fn index(&mut self, body: usize) -> Result<()> {
        self.byte(u8::try_from(body).map_err(|_| Error::UnknownBody { index: body })?)
    }
    /// Appends a name: its length byte, then its bytes.
    fn name(&mut self, s: &str) -> Result<()> {
        let len = u8::try_from(s.len()).map_err(|_| Error::NameTooLong { len: s.len() })?;
        self.byte(len)?;
        self.bytes(s.as_bytes())
    }
    /// Appends the bit pattern of an `f64`.
    fn f64(&mut self, x: f64) -> Result<()> {
        self.bytes(&x.to_le_bytes())
    }
    /// Appends a 3-vector.
    fn vector(&mut self, v: &Vector3<f64>) -> Result<()> {
        v.iter().try_for_each(|&x| self.f64(x))
    }
    /// Appends a 3 × 3 matrix, row-major.
    fn matrix(&mut self, m: &Matrix3<f64>) -> Result<()> {
        m.transpose().iter().try_for_each(|&x| self.f64(x))
    }
    /// Appends a placement: rotation, then translation.
    fn placement(&mut self, p: &Se3) -> Result<()> {
        self.matrix(&p.rotation)?;
        self.vector(&p.translation)
    }
    /// Appends a spatial inertia: mass, first moment, inertia about the origin.
    fn inertia(&mut self, i: &SpatialInertia) -> Result<()> {
        self.f64(i.mass)?;
        self.vector(&i.first_moment)?;
        self.matrix(&i.inertia_origin)
    }
}

/// Reads a blob front to back; every read checks the remaining length.
struct Reader<'a> {
    blob: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// The error of a malformed blob at the current offset.
    fn invalid(&self, what: &'static str) -> Error {
        Error::InvalidBlob { offset: self.at, what }
    }
    /// The next `n` bytes.
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).ok_or(self.invalid("truncated"))?;
        let bytes = self.blob.get(self.at..end).ok_or(self.invalid("truncated"))?;
        self.at = end;
        Ok(bytes)
    }
    /// The next byte.
    fn byte(&mut self) -> Result<u8> {
        self.take(1)?.first().copied().ok_or(self.invalid("truncated"))
    }
    /// The next name.
    fn name(&mut self) -> Result<Name> {
        let len = usize::from(self.byte()?);
        let bytes = self.take(len)?;
        let s = core::str::from_utf8(bytes).map_err(|_| self.invalid("a name is not UTF-8"))?;
        Ok(Name::new(s)?)
    }
    /// The next `f64`.
    fn f64(&mut self) -> Result<f64> {
        let mut bits = [0; 8];
        bits.copy_from_slice(self.take(8)?);
        Ok(f64::from_le_bytes(bits))
    }
    /// The next 3-vector.
    fn vector(&mut self) -> Result<Vector3<f64>> {
        Ok(Vector3::new(self.f64()?, self.f64()?, self.f64()?))
    }
    /// The next 3 × 3 matrix (row-major).
    fn matrix(&mut self) -> Result<Matrix3<f64>> {
        let mut m = Matrix3::zeros();
        for row in 0..3 {
            for col in 0..3 {
                m[(row, col)] = self.f64()?;
            }
        }
        Ok(m)
    }
    /// The next placement.
    fn placement(&mut self) -> Result<Se3> {
        Ok(Se3 { rotation: self.matrix()?, translation: self.vector()? })
    }
    /// The next spatial inertia; its entries must be finite.
    fn inertia(&mut self) -> Result<SpatialInertia> {
        let at = self.at;
        let i = SpatialInertia { mass: self.f64()?, first_moment: self.vector()?, inertia_origin: self.matrix()? };
        let finite = i.mass.is_finite() && i.first_moment.iter().chain(i.inertia_origin.iter()).all(|x| x.is_finite());
        finite.then_some(i).ok_or(Error::InvalidBlob { offset: at, what: "a spatial inertia is not finite" })
    }
}

/// CRC-32 (IEEE 802.3 polynomial, reflected, initial and final XOR `0xFFFF_FFFF`), bitwise.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFF_u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            let mask = (crc & 1).wrapping_neg();
            crc = (crc >> 1) ^ (0xEDB8_8320 & mask);
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A base with a revolute, a continuous and a prismatic joint (a branch) and two frames.
    fn sample_model() -> Result<Model> {
        let inertia = Matrix3::from_diagonal(&Vector3::new(0.3, 0.4, 0.5));
        let body = |name: &str, mass: f64| Body::new(&Name::new(name)?, mass, Vector3::new(0.01, -0.02, 0.1), inertia);
        let mut model = Model::new("test_robot", "bus", body("bus", 50.0)?)?;
        let placement = Se3::new(Matrix3::identity(), Vector3::new(0.1, 0.2, 0.3));
        let joint = |kind, parent| Joint {
            kind,
            parent,
            placement,
            axis: Vector3::new(0.0, 0.6, 0.8),
            limits: JointLimits { lower: -1.0, upper: 2.0, velocity: 0.5, effort: 10.0 },
            damping: 0.1,
        };
        model.add_frame("mount", 0, placement)?;
        let b1 = model.add_joint("j1", joint(JointKind::Revolute, 0), "l1", body("l1", 3.0)?)?;
        model.add_joint("j2", joint(JointKind::Continuous, b1), "l2", body("l2", 2.0)?)?;
        model.add_frame("tool", b1, placement)?;
        model.add_joint("j3", joint(JointKind::Prismatic, 0), "l3", body("l3", 1.0)?)?;
        Ok(model)
    }

    /// zlib's check value of the CRC-32 ("123456789" → 0xCBF43926).
    #[test]
    fn crc32_matches_the_standard_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    /// Decoding a blob gives back every body, joint and frame bit for bit.
    #[test]
    fn servicer_round_trips_exactly() {
        let model = sample_model().unwrap();
        let mut buf = [0; MAX_BLOB_BYTES];
        let len = model.to_blob(&mut buf).unwrap();
        let back = Model::from_blob(&buf[..len]).unwrap();
        assert_eq!(back.name(), model.name());
        assert_eq!(back.bodies(), model.bodies());
        assert_eq!(back.body_names(), model.body_names());
        assert_eq!(back.joints(), model.joints());
        assert_eq!(back.joint_names(), model.joint_names());
        assert_eq!(back.frames(), model.frames());
        assert_eq!(back.nq(), model.nq());
    }

    /// Every truncation, every flipped bit and a short buffer fail with an error value.
    #[test]
    fn damaged_blobs_and_short_buffers_are_refused() {
        let model = sample_model().unwrap();
        let mut buf = [0; MAX_BLOB_BYTES];
        let len = model.to_blob(&mut buf).unwrap();
        for cut in 0..len {
            assert!(Model::from_blob(&buf[..cut]).is_err(), "truncated at {cut}");
        }
        for byte in (0..len).step_by(7) {
            let mut damaged = buf;
            damaged[byte] ^= 0x10;
            assert!(Model::from_blob(&damaged[..len]).is_err(), "bit flipped in byte {byte}");
        }
        assert!(matches!(model.to_blob(&mut buf[..len - 1]), Err(Error::CapacityExceeded { .. })));
    }

    /// A well-formed blob (valid CRC) whose robot breaks a builder rule fails with that rule.
    #[test]
    fn invalid_robot_in_a_valid_blob_is_refused() {
        let model = sample_model().unwrap();
        let mut buf = [0; MAX_BLOB_BYTES];
        let len = model.to_blob(&mut buf).unwrap();
        // The base mass is the first f64 after the magic and the two names.
        let at = MAGIC.len() + 1 + model.name().len() + 1 + "bus".len();
        buf[at..at + 8].copy_from_slice(&(-1.0_f64).to_le_bytes());
        let crc = crc32(&buf[..len - 4]);
        buf[len - 4..len].copy_from_slice(&crc.to_le_bytes());
        assert!(matches!(Model::from_blob(&buf[..len]), Err(Error::InvalidMass { .. })));
    }
}
