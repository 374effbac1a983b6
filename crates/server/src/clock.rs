//! Wall-clock times as the service stores and shows them: lease and
//! backoff deadlines as seconds since the epoch, timestamps as RFC 3339.
//! Used by the store, the routes and the middleware alike, so they live
//! apart from all of them.

/// Seconds since the Unix epoch, for lease and backoff times.
pub fn unix_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

/// RFC 3339 UTC timestamp with microseconds.
pub fn now() -> String {
    iso_of(time::OffsetDateTime::now_utc())
}

/// Seconds since the Unix epoch as an RFC 3339 UTC timestamp with
/// microseconds.
pub fn iso(unix: f64) -> String {
    let t = time::OffsetDateTime::from_unix_timestamp_nanos((unix * 1e9) as i128)
        .unwrap_or(time::OffsetDateTime::UNIX_EPOCH);
    iso_of(t)
}

/// Microseconds: a job's `finished_at - started_at` is read as its
/// processing time, and the fast ones take a few milliseconds, which a
/// millisecond stamp would round by up to a third.
fn iso_of(t: time::OffsetDateTime) -> String {
    let t = t.replace_nanosecond(t.microsecond() * 1_000).unwrap_or(t);
    t.format(&time::format_description::well_known::Rfc3339)
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_keep_microseconds() {
        // 2020-09-13T12:26:40Z and a fraction a double holds to the µs.
        assert_eq!(iso(1_600_000_000.123_456_2), "2020-09-13T12:26:40.123456Z");
        assert_eq!(iso(1_600_000_000.5), "2020-09-13T12:26:40.5Z");
        // At most six digits after the second, whatever the clock reads.
        let stamp = now();
        let fraction = stamp.split('.').nth(1).unwrap_or("Z");
        assert!(fraction.len() <= 7 && fraction.ends_with('Z'), "{stamp}");
    }
}
