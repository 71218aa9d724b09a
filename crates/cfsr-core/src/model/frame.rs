use crate::{spatial::Se3, Name};

/// A named operational frame rigidly attached to a body: every body's own frame, each link
/// merged through a fixed joint, tool and sensor frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Frame name (the URDF link name for link frames).
    pub name: Name,
    /// Index of the body carrying the frame.
    pub body: usize,
    /// Placement of the frame relative to the body frame.
    pub placement: Se3,
}
