//! HTTP handlers, one module per resource.

pub mod analyses;
pub mod animate;
pub mod family;
pub mod health;
pub mod jobs;
pub mod morph;
pub mod spaces;
pub mod synthesis;
pub mod ui;
pub mod webhooks;

use std::collections::HashMap;

use serde::Serialize;

use crate::error::{ApiError, ApiResult};

/// Default and largest page size of lists.
pub const DEFAULT_LIMIT: i64 = 20;
pub const MAX_LIMIT: i64 = 1000;

/// `limit` and `from` of a list query, checked; `from` is an opaque
/// cursor (see [`cursor`]) turned back into a sequence number.
pub fn paging(
    q: &HashMap<String, String>,
    cursors: &crate::cursor::Cursors,
) -> ApiResult<(i64, i64)> {
    let limit = match q.get("limit") {
        None => DEFAULT_LIMIT,
        Some(v) => v
            .parse::<i64>()
            .ok()
            .filter(|x| (1..=MAX_LIMIT).contains(x))
            .ok_or_else(|| {
                ApiError::invalid(
                    "limit",
                    format!("expected an integer in 1..={MAX_LIMIT}, got `{v}`"),
                )
            })?,
    };
    let from = match q.get("from") {
        None => 0,
        Some(c) => cursors.decode(c, "from")?,
    };
    Ok((limit, from))
}

pub use crate::codec::encoded::Encoded;

/// A rendition of an operation with several: its `?format=` name, the kind
/// of space that has it, and its media type.
pub type Rendition = (&'static str, morphspace_core::Kind, &'static str);

/// The space of a request to an operation with several renditions, and the
/// rendition to answer: `fixed` on a dedicated route (`.../synthesize/png`,
/// where no query parameter is taken), else `?format=` (the only query
/// parameter), else the one `Accept` prefers among JSON and the space's
/// kind's rendition. A kind without the named format is a 422 naming
/// `format`; an `Accept` that admits none of the offers is a 406.
pub async fn space_in_format(
    state: &crate::state::AppState,
    tenant: &crate::http::auth::Tenant,
    id: &str,
    q: &HashMap<String, String>,
    accept: Option<&str>,
    fixed: Option<&str>,
    formats: &[Rendition],
) -> ApiResult<(std::sync::Arc<morphspace_core::Space>, String)> {
    only_params(q, if fixed.is_some() { &[] } else { &["format"] })?;
    let space = state.tenant_space(id, tenant).await?.space.clone();
    if let Some(format) = fixed.or(q.get("format").map(String::as_str)) {
        check_format(format, space.shape(), formats)?;
        if fixed.is_some() {
            let (_, _, media) = formats.iter().find(|f| f.0 == format).expect("routed");
            if crate::http::negotiate::choose(accept, &[(format, media)]).is_none() {
                return Err(not_acceptable(accept, &[media]));
            }
        }
        return Ok((space, format.to_owned()));
    }
    let mut offers = vec![("json", "application/json")];
    offers.extend(
        formats
            .iter()
            .filter(|f| f.1 == space.shape().kind())
            .map(|f| (f.0, f.2)),
    );
    match crate::http::negotiate::choose(accept, &offers) {
        Some(format) => Ok((space, format.to_owned())),
        None => Err(not_acceptable(
            accept,
            &offers.iter().map(|o| o.1).collect::<Vec<_>>(),
        )),
    }
}

/// 406 naming `Accept` and what this space can answer.
fn not_acceptable(accept: Option<&str>, media: &[&str]) -> ApiError {
    ApiError::of_field(
        crate::problem::ErrorCode::NotAcceptable,
        "Accept",
        format!(
            "`{}` admits none of {}",
            accept.unwrap_or_default(),
            media.join(", ")
        ),
    )
}

/// The `Accept` header, where it is readable text.
pub fn accept(headers: &axum::http::HeaderMap) -> Option<&str> {
    headers
        .get(axum::http::header::ACCEPT)
        .and_then(|v| v.to_str().ok())
}

/// The rendition a dedicated route names: the path's last segment after
/// `/{operation}/` (`png` in `/v1/spaces/{id}/synthesize/png`).
pub fn fixed_format<'p>(
    matched: &'p axum::extract::MatchedPath,
    operation: &str,
) -> Option<&'p str> {
    matched
        .as_str()
        .rsplit_once(&format!("/{operation}/"))
        .map(|(_, f)| f)
}

/// Checks `?format=`: `json` always, otherwise one of `formats`, each for
/// the one kind of space that has it.
pub fn check_format(
    format: &str,
    shape: &morphspace_core::Shape,
    formats: &[Rendition],
) -> ApiResult<()> {
    if format == "json" {
        return Ok(());
    }
    let names: Vec<String> = formats
        .iter()
        .map(|(f, k, _)| format!("{f} ({k})"))
        .collect();
    match formats.iter().find(|(f, _, _)| *f == format) {
        Some((_, kind, _)) if *kind == shape.kind() => Ok(()),
        Some(_) => Err(ApiError::invalid(
            "format",
            format!(
                "format `{format}` is not available for {} spaces; formats: json, {}",
                shape.kind(),
                names.join(", ")
            ),
        )),
        None => Err(ApiError::invalid(
            "format",
            format!(
                "unknown format `{format}`; expected json, {}",
                names.join(", ")
            ),
        )),
    }
}

/// Rejects query parameters other than `allowed`.
pub fn only_params(q: &HashMap<String, String>, allowed: &[&str]) -> ApiResult<()> {
    match q.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(ApiError::invalid(
            k.as_str(),
            format!("unknown query parameter; expected {}", allowed.join(", ")),
        )),
        None => Ok(()),
    }
}

/// The list envelope `{results, total, limit, from, next}`, serialised as
/// it stands (a page of jobs carries their batch results as text, which a
/// `Value` would parse again).
#[derive(Serialize)]
pub struct Page<'a, T> {
    from: Option<&'a String>,
    limit: i64,
    next: Option<String>,
    results: Vec<T>,
    total: i64,
}

/// The page of `results`; rows carry their sequence number, which `next`
/// hands out as an opaque cursor.
pub fn page<'a, T>(
    mut results: Vec<T>,
    seqs: &[i64],
    total: i64,
    limit: i64,
    from: Option<&'a String>,
    cursors: &crate::cursor::Cursors,
) -> Page<'a, T> {
    // One more row than the page was fetched; its seq is the next cursor.
    let next = seqs.get(limit as usize).copied();
    results.truncate(limit as usize);
    page_to(results, next, total, limit, from, cursors)
}

/// A page of `results` whose next begins at sequence number `next`.
pub fn page_to<'a, T>(
    results: Vec<T>,
    next: Option<i64>,
    total: i64,
    limit: i64,
    from: Option<&'a String>,
    cursors: &crate::cursor::Cursors,
) -> Page<'a, T> {
    Page {
        from,
        limit,
        next: next.map(|seq| cursors.encode(seq)),
        results,
        total,
    }
}
