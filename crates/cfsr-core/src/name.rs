//! Fixed-capacity names for bodies, joints and frames (no heap).

use core::fmt;

/// Longest name, in bytes, that cfsr-core stores.
pub const NAME_CAPACITY: usize = 48;

/// A name longer than [`NAME_CAPACITY`] bytes was given to [`Name::new`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NameTooLong {
    /// Length of the rejected name (bytes).
    pub len: usize,
}

/// A UTF-8 name of at most [`NAME_CAPACITY`] bytes stored inline.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Name {
    bytes: [u8; NAME_CAPACITY],
    len: u8,
}

impl Name {
    /// The empty name.
    pub const fn empty() -> Self {
        Self { bytes: [0; NAME_CAPACITY], len: 0 }
    }

    /// Copies `s`; fails with [`NameTooLong`] beyond [`NAME_CAPACITY`] bytes (`?` turns it into
    /// [`crate::Error::NameTooLong`]).
    pub fn new(s: &str) -> Result<Self, NameTooLong> {
        let src = s.as_bytes();
        if src.len() > NAME_CAPACITY {
            return Err(NameTooLong { len: src.len() });
        }
        let mut bytes = [0; NAME_CAPACITY];
        bytes[..src.len()].copy_from_slice(src);
        Ok(Self { bytes, len: src.len() as u8 })
    }

    /// The name as a string slice.
    pub fn as_str(&self) -> &str {
        // Built only from a whole `&str`, so always valid UTF-8.
        core::str::from_utf8(self.bytes.get(..usize::from(self.len)).unwrap_or_default()).unwrap_or("")
    }
}

impl Default for Name {
    fn default() -> Self {
        Self::empty()
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}
