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

/// RFC 3339 UTC timestamp with milliseconds.
pub fn now() -> String {
    iso_of(time::OffsetDateTime::now_utc())
}

/// Seconds since the Unix epoch as an RFC 3339 UTC timestamp with
/// milliseconds.
pub fn iso(unix: f64) -> String {
    let t = time::OffsetDateTime::from_unix_timestamp_nanos((unix * 1e9) as i128)
        .unwrap_or(time::OffsetDateTime::UNIX_EPOCH);
    iso_of(t)
}

fn iso_of(t: time::OffsetDateTime) -> String {
    let t = t
        .replace_nanosecond(t.millisecond() as u32 * 1_000_000)
        .unwrap_or(t);
    t.format(&time::format_description::well_known::Rfc3339)
        .unwrap_or_default()
}
