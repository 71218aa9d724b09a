//! The campaign identity and the row checksum (`docs/campaigns.md#identity-lock-and-checksums`):
//! SHA-256 digests that tie every table of an output directory to the campaign that wrote it
//! and detect a row changed on disk.

use sha2::{Digest, Sha256};

use crate::table::Value;

/// The footer key of a table's campaign identity.
pub const IDENTITY_KEY: &str = "cfsr.campaign.identity";
/// The footer key of a table's row checksum.
pub const CHECKSUM_KEY: &str = "cfsr.rows.sha256";

/// Lower-case hexadecimal of `bytes`.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The identity of a campaign: SHA-256 of the cfsr version, the campaign file's content in
/// canonical TOML and the resolved nominal scenario in canonical TOML (hex, 64 characters).
/// Comments and layout do not change it; any value does.
pub fn campaign_identity(canonical_campaign: &str, canonical_scenario: &str) -> String {
    let mut h = Sha256::new();
    for part in ["cfsr campaign identity 1", env!("CARGO_PKG_VERSION"), canonical_campaign, canonical_scenario] {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part.as_bytes());
    }
    hex(&h.finalize())
}

/// A running SHA-256 over table rows: each value as a type tag and its bytes (floats by their
/// bits, text with its length), so two tables with the same checksum hold the same values.
#[derive(Clone, Default)]
pub struct RowDigest {
    /// The hash state.
    hash: Sha256,
    /// Rows added.
    rows: u64,
}

impl RowDigest {
    /// Adds one row.
    pub fn add(&mut self, row: &[Value]) {
        for v in row {
            match v {
                Value::F64(x) => {
                    self.hash.update([0]);
                    self.hash.update(x.to_bits().to_le_bytes());
                }
                Value::I64(x) => {
                    self.hash.update([1]);
                    self.hash.update(x.to_le_bytes());
                }
                Value::U64(x) => {
                    self.hash.update([2]);
                    self.hash.update(x.to_le_bytes());
                }
                Value::Bool(b) => self.hash.update([3, u8::from(*b)]),
                Value::Str(s) => {
                    self.hash.update([4]);
                    self.hash.update((s.len() as u64).to_le_bytes());
                    self.hash.update(s.as_bytes());
                }
            }
        }
        self.hash.update([0xff]);
        self.rows += 1;
    }

    /// The checksum of the rows added: `ROWS:SHA256HEX`.
    pub fn finish(self) -> String {
        format!("{}:{}", self.rows, hex(&self.hash.finalize()))
    }
}
