//! The one table format of a campaign directory (`docs/campaigns.md#identity-lock-and-checksums`):
//! Parquet with the campaign identity and the row checksum in its footer, written by
//! [`encode_part`] or [`write_table`] (the CLI, Python and Dask alike) and read back only
//! through [`VerifiedRows`], which checks both.

use std::path::{Path, PathBuf};

use super::identity::{RowDigest, CHECKSUM_KEY, IDENTITY_KEY};
use super::{Campaign, CampaignError, RunRow};
use crate::table::{read_parquet, Column, Format, ParquetRows, TableFile, TableWriter, Value};

/// The footer of a table of `identity` whose rows hash to `digest`.
fn footer(identity: &str, digest: RowDigest) -> [(String, String); 2] {
    [(IDENTITY_KEY.to_owned(), identity.to_owned()), (CHECKSUM_KEY.to_owned(), digest.finish())]
}

/// `rows` (in run order) of `campaign` as the bytes of a complete checkpoint part: the
/// payload a Dask task returns, stored as is by [`super::CampaignDir::add_part`].
pub fn encode_part(campaign: &Campaign, rows: &[RunRow]) -> Result<Vec<u8>, CampaignError> {
    let mut writer = TableWriter::new(Vec::new(), Format::Parquet, &campaign.columns())?;
    let mut digest = RowDigest::default();
    for r in rows {
        writer.push_row(&r.values)?;
        digest.add(&r.values);
    }
    Ok(writer.finish_with_metadata(&footer(campaign.identity(), digest))?)
}

/// Writes the rows of `rows` to `path` (whole or not at all) with the identity and checksum.
pub(super) fn write_table(
    path: &Path,
    columns: &[Column],
    identity: &str,
    rows: impl IntoIterator<Item = Result<Vec<Value>, CampaignError>>,
    mut each: impl FnMut(&[Value]),
) -> Result<u64, CampaignError> {
    let mut file = TableFile::create(path, Format::Parquet, columns)?;
    let mut digest = RowDigest::default();
    let mut n = 0;
    for row in rows {
        let row = row?;
        file.push_row(&row)?;
        digest.add(&row);
        each(&row);
        n += 1;
    }
    file.finish_with_metadata(&footer(identity, digest))?;
    Ok(n)
}

/// The rows of a campaign table, checked: its columns and identity when opened, its rows
/// against the footer's checksum when the last one has been read (an error then ends the
/// iteration).
pub(super) struct VerifiedRows {
    /// The table.
    path: PathBuf,
    /// Its rows.
    rows: ParquetRows,
    /// The running checksum (`None` once checked).
    digest: Option<RowDigest>,
    /// The checksum in the footer.
    expected: String,
}

impl VerifiedRows {
    /// Opens the table at `path`, which must have `columns` and carry `identity`.
    pub(super) fn open(path: &Path, columns: &[Column], identity: &str) -> Result<VerifiedRows, CampaignError> {
        let rows = read_parquet(path).map_err(|source| CampaignError::Read { path: path.to_owned(), source })?;
        let found = rows.metadata(IDENTITY_KEY);
        if found != Some(identity) {
            return Err(CampaignError::OtherCampaign {
                path: path.to_owned(),
                found: found.map(str::to_owned),
                expected: identity.to_owned(),
            });
        }
        if rows.columns() != columns {
            return Err(CampaignError::ForeignTable { path: path.to_owned() });
        }
        let expected = rows.metadata(CHECKSUM_KEY).unwrap_or_default().to_owned();
        Ok(VerifiedRows { path: path.to_owned(), rows, digest: Some(RowDigest::default()), expected })
    }
}

impl Iterator for VerifiedRows {
    type Item = Result<Vec<Value>, CampaignError>;

    /// The next row; after the last, the checksum error if the rows do not match it.
    fn next(&mut self) -> Option<Self::Item> {
        let digest = self.digest.as_mut()?;
        match self.rows.next() {
            Some(Ok(row)) => {
                digest.add(&row);
                Some(Ok(row))
            }
            Some(Err(source)) => {
                self.digest = None;
                Some(Err(CampaignError::Read { path: self.path.clone(), source }))
            }
            None => {
                let found = self.digest.take()?.finish();
                if found == self.expected {
                    None
                } else {
                    Some(Err(CampaignError::Checksum {
                        path: self.path.clone(),
                        expected: self.expected.clone(),
                        found,
                    }))
                }
            }
        }
    }
}
