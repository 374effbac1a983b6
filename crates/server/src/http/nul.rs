//! NUL is refused in every text a request carries, the same on both
//! backends: PostgreSQL's text cannot hold it (a statement binding one
//! fails), and no name, id or parameter of this API needs it. A NUL can
//! arrive only percent-encoded in the path or query (`%00`; a raw one is not
//! valid HTTP) or escaped in a JSON string (`\u0000`; a raw one is not valid
//! JSON), so a byte search finds every candidate.

use axum::extract::Request;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use serde_json::Value;

use crate::error::{ApiError, ErrorCode};

/// The middleware: a path with a NUL names nothing (404), a query
/// parameter with one is a 422 naming it.
pub async fn refuse_nul(req: Request, next: Next) -> Response {
    let uri = req.uri();
    if has_encoded_nul(uri.path()) {
        return ApiError::new(ErrorCode::NotFound, "no resource has a NUL in its path")
            .into_response();
    }
    if let Some(q) = uri.query().filter(|q| has_encoded_nul(q)) {
        let name = url::form_urlencoded::parse(q.as_bytes())
            .find(|(k, v)| k.contains('\0') || v.contains('\0'))
            .map(|(k, _)| k.replace('\0', "\\u0000"))
            .unwrap_or_default();
        return ApiError::invalid(name, "a NUL character is not accepted").into_response();
    }
    next.run(req).await
}

fn has_encoded_nul(s: &str) -> bool {
    s.as_bytes()
        .windows(3)
        .any(|w| w[0] == b'%' && w[1] == b'0' && w[2] == b'0')
}

/// The path of the first string (or key) holding a NUL in a JSON body, if
/// any. The byte search is cheap; the body is parsed again only when it
/// finds `\u0000`, to name the field.
pub fn field_with_nul(body: &[u8]) -> Option<String> {
    memchr::memmem::find(body, b"\\u0000")?;
    let v: Value = serde_json::from_slice(body).ok()?;
    find(&v, String::new())
}

fn find(v: &Value, at: String) -> Option<String> {
    let join = |key: &str| {
        if at.is_empty() {
            key.to_string()
        } else {
            format!("{at}.{key}")
        }
    };
    match v {
        Value::String(s) if s.contains('\0') => Some(at),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| find(x, format!("{at}[{i}]"))),
        Value::Object(m) => m.iter().find_map(|(k, x)| {
            if k.contains('\0') {
                Some(join(&k.replace('\0', "\\u0000")))
            } else {
                find(x, join(k))
            }
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nul_is_found_where_it_is() {
        assert_eq!(
            field_with_nul(br#"{"name": "a\u0000b"}"#),
            Some("name".into())
        );
        assert_eq!(
            field_with_nul(br#"{"bases": [{"values": [1]}, {"name": "\u0000"}]}"#),
            Some("bases[1].name".into())
        );
        assert_eq!(
            field_with_nul(br#"{"k\u0000": 1}"#),
            Some("k\\u0000".into())
        );
        // An escaped backslash before `u0000` is no NUL.
        assert_eq!(field_with_nul(br#"{"name": "a\\u0000"}"#), None);
        assert_eq!(field_with_nul(br#"{"name": "plain"}"#), None);
        assert!(has_encoded_nul("/v1/spaces/%00"));
        assert!(!has_encoded_nul("/v1/spaces/%100"));
    }
}
