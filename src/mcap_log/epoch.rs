//! The log's time base: a UTC epoch written in ISO 8601 (`[orbit] epoch`), parsed without a
//! calendar library.
//!
//! Accepted: `YYYY-MM-DDTHH:MM:SS[.fraction]` followed by `Z` or a `±HH:MM` offset (a space may
//! replace the `T`), for instants from 1970-01-01T00:00:00Z to 2100-12-31T23:59:59Z. Leap
//! seconds (`:60`) are rejected: log times count POSIX seconds, as MCAP and Foxglove do.

use std::fmt;

/// The default epoch, 2026-01-01T00:00:00Z.
pub const DEFAULT_EPOCH: &str = "2026-01-01T00:00:00Z";

/// Last year an epoch may fall in (log times are `u32` seconds since 1970 in Foxglove's `Time`).
const MAX_YEAR: i64 = 2100;

/// Why an epoch text is not a UTC instant this log accepts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EpochError {
    /// The text as given.
    pub text: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl fmt::Display for EpochError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "epoch {:?}: {} (expected e.g. {DEFAULT_EPOCH})", self.text, self.reason)
    }
}

impl std::error::Error for EpochError {}

/// Days from 1970-01-01 to the civil date `y-m-d` (proleptic Gregorian).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Number of days in month `m` of year `y`.
fn days_in_month(y: i64, m: i64) -> i64 {
    match m {
        2 if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// A fixed-width unsigned decimal field of `text` at `range`.
fn digits(text: &str, range: std::ops::Range<usize>) -> Option<i64> {
    let s = text.get(range)?;
    s.bytes().all(|b| b.is_ascii_digit()).then(|| s.parse().ok())?
}

/// Nanoseconds since 1970-01-01T00:00:00Z of the ISO 8601 UTC instant `text`.
pub fn parse_epoch_unix_ns(text: &str) -> Result<u64, EpochError> {
    let err = |reason| EpochError { text: text.to_owned(), reason };
    let b = text.as_bytes();
    if b.len() < 20
        || b[4] != b'-'
        || b[7] != b'-'
        || !matches!(b[10], b'T' | b't' | b' ')
        || b[13] != b':'
        || b[16] != b':'
    {
        return Err(err("not of the form YYYY-MM-DDTHH:MM:SSZ"));
    }
    let field = |r: std::ops::Range<usize>| digits(text, r).ok_or_else(|| err("a date or time field is not digits"));
    let (y, mo, d) = (field(0..4)?, field(5..7)?, field(8..10)?);
    let (h, mi, s) = (field(11..13)?, field(14..16)?, field(17..19)?);
    if !(1..=12).contains(&mo) || d < 1 || d > days_in_month(y, mo) {
        return Err(err("no such calendar date"));
    }
    if h > 23 || mi > 59 || s > 59 {
        return Err(err("hour, minute or second out of range (leap seconds are not accepted)"));
    }
    let mut rest = &text[19..];
    let mut nanos = 0i64;
    if let Some(frac) = rest.strip_prefix('.') {
        let n = frac.bytes().take_while(u8::is_ascii_digit).count();
        if n == 0 || n > 9 {
            return Err(err("the fraction of a second needs 1 to 9 digits"));
        }
        nanos = frac[..n].parse::<i64>().map_err(|_| err("bad fraction"))? * 10i64.pow(9 - n as u32);
        rest = &frac[n..];
    }
    let offset_s = match rest {
        "Z" | "z" => 0,
        _ if rest.len() == 6 && matches!(rest.as_bytes()[0], b'+' | b'-') && rest.as_bytes()[3] == b':' => {
            let (oh, om) = (digits(rest, 1..3), digits(rest, 4..6));
            match (oh, om) {
                (Some(oh), Some(om)) if oh <= 23 && om <= 59 => {
                    let sign = if rest.starts_with('-') { -1 } else { 1 };
                    sign * (oh * 3600 + om * 60)
                }
                _ => return Err(err("bad UTC offset (expected ±HH:MM)")),
            }
        }
        _ => return Err(err("the time needs a UTC designator: `Z` or an offset ±HH:MM")),
    };
    let unix_s = days_from_civil(y, mo, d) * 86_400 + h * 3600 + mi * 60 + s - offset_s;
    let last = days_from_civil(MAX_YEAR + 1, 1, 1) * 86_400;
    if !(0..last).contains(&unix_s) {
        return Err(err("outside 1970-01-01T00:00:00Z .. 2100-12-31T23:59:59Z"));
    }
    Ok(unix_s as u64 * 1_000_000_000 + nanos as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_instants() {
        // POSIX times from the definitions: J2000 (2000-01-01T12:00:00Z) is 946 728 000 s, and
        // 2026-01-01 is 20 454 days after 1970-01-01 (56 years, 14 of them leap).
        assert_eq!(parse_epoch_unix_ns("1970-01-01T00:00:00Z").unwrap(), 0);
        assert_eq!(parse_epoch_unix_ns("2000-01-01T12:00:00Z").unwrap(), 946_728_000_000_000_000);
        assert_eq!(parse_epoch_unix_ns(DEFAULT_EPOCH).unwrap(), 20_454 * 86_400 * 1_000_000_000);
        assert_eq!(parse_epoch_unix_ns("2000-01-01T13:30:00.25+01:30").unwrap(), 946_728_000_250_000_000);
        assert_eq!(parse_epoch_unix_ns("2024-02-29 00:00:00z").unwrap(), 1_709_164_800_000_000_000);
    }

    #[test]
    fn malformed_or_out_of_range_texts_are_rejected() {
        for bad in [
            "",
            "2026-01-01",
            "2026-01-01T00:00:00",
            "2026-13-01T00:00:00Z",
            "2025-02-29T00:00:00Z",
            "2026-01-01T24:00:00Z",
            "2016-12-31T23:59:60Z",
            "2026-01-01T00:00:00.Z",
            "2026-01-01T00:00:00.1234567890Z",
            "2026-01-01T00:00:00+2:00",
            "1969-12-31T23:59:59Z",
            "2101-01-01T00:00:00Z",
            "+026-01-01T00:00:00Z",
            "2026-01-01T00:00:00Z ",
        ] {
            assert!(parse_epoch_unix_ns(bad).is_err(), "{bad:?}");
        }
    }
}
