//! Output lines built without `core::fmt` (whose formatting machinery links panic paths):
//! text, decimal integers and hexadecimal bit patterns into a fixed buffer.

/// Longest output line (bytes); longer text is cut.
const LINE_CAPACITY: usize = 120;

/// Where finished lines go: semihosting on the firmware, stdout on the host.
pub trait Sink {
    /// Writes one line (a newline is added).
    fn line(&mut self, line: &Line);
}

/// One output line under construction.
pub struct Line {
    /// The bytes written so far.
    bytes: [u8; LINE_CAPACITY],
    /// How many bytes are used.
    len: usize,
}

impl Line {
    /// An empty line.
    pub fn new() -> Self {
        Self { bytes: [0; LINE_CAPACITY], len: 0 }
    }

    /// Appends one byte (dropped when the line is full).
    fn byte(&mut self, b: u8) {
        if let Some(slot) = self.bytes.get_mut(self.len) {
            *slot = b;
            self.len += 1;
        }
    }

    /// Appends text.
    pub fn str(&mut self, s: &str) -> &mut Self {
        s.bytes().for_each(|b| self.byte(b));
        self
    }

    /// Appends `x` in decimal.
    pub fn decimal(&mut self, x: u64) -> &mut Self {
        let mut digits = [0u8; 20];
        let (mut rest, mut n) = (x, 0);
        loop {
            if let Some(d) = digits.get_mut(n) {
                *d = b'0' + (rest % 10) as u8;
            }
            n += 1;
            rest /= 10;
            if rest == 0 {
                break;
            }
        }
        digits.iter().take(n).rev().for_each(|&d| self.byte(d));
        self
    }

    /// Appends `x` as 16 lower-case hexadecimal digits.
    pub fn hex(&mut self, x: u64) -> &mut Self {
        for shift in (0..16).rev() {
            let nibble = ((x >> (4 * shift)) & 0xF) as u8;
            self.byte(if nibble < 10 { b'0' + nibble } else { b'a' + nibble - 10 });
        }
        self
    }

    /// The line's bytes.
    pub fn as_bytes(&self) -> &[u8] {
        self.bytes.get(..self.len).unwrap_or(&[])
    }
}
