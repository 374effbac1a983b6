//! One two-object morph m(A, B, t), the technique a space is built from.

use morphspace_core::Kind;
use serde::Deserialize;
use serde_json::json;

use crate::codec::encoded::Encoded;
use crate::codec::json::{decode, encode};
use crate::codec::wire::ObjectJson;
use crate::compute::Cost;
use crate::error::{finite_result, ApiError, ApiResult};
use crate::state::AppState;

/// Largest |t| accepted: a morph parameter a million times past its bases
/// is already far beyond any use, and bounding it keeps results finite for
/// objects within the core's value bound.
pub const MAX_T: f64 = 1e6;

/// Body of `POST /v1/morph`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MorphBody {
    kind: String,
    morph: Option<String>,
    a: ObjectJson,
    b: ObjectJson,
    t: f64,
}

/// m(A, B, t) for two objects of a kind, by a morph named by the body.
pub async fn morph(state: &AppState, body: MorphBody) -> ApiResult<Encoded> {
    let kind = Kind::parse(&body.kind)
        .ok_or_else(|| ApiError::invalid("kind", format!("unknown kind `{}`", body.kind)))?;
    let name = body.morph.unwrap_or_else(|| "linear".into());
    let morph = morphspace_core::morph::by_name(&name).ok_or_else(|| {
        ApiError::invalid(
            "morph",
            format!(
                "unknown morph `{name}`; expected one of {}",
                morphspace_core::morph::NAMES.join(", ")
            ),
        )
    })?;
    if !body.t.is_finite() || body.t.abs() > MAX_T {
        return Err(ApiError::invalid(
            "t",
            format!("must be a finite number in [-{MAX_T:e}, {MAX_T:e}]"),
        ));
    }
    let max = state.config.max_object_values;
    let t = body.t;
    let (a, b) = (body.a, body.b);
    // Unknown sizes until decoded: the JSON itself bounds them, and the
    // parse already waited for memory for its 20x tree.
    state
        .compute
        .run(Cost::new(1 << 20, 0), move |_| -> ApiResult<_> {
            let a = decode(kind, a, "a", max)?;
            let b = decode(kind, b, "b", max)?;
            if let Some((field, reason)) = a.shape().mismatch(b.shape()) {
                return Err(ApiError::invalid(format!("b.{field}"), reason));
            }
            // The morph is readied for A as a space readies it for its first
            // base: the polygon `arap` triangulates A.
            // Its errors name the space's first base, which here is `a`.
            let morph = morphspace_core::morph::prepare(morph, a.shape(), a.values()).map_err(
                |e| match e {
                    morphspace_core::CoreError::Invalid { field, reason } => {
                        let field = match field.strip_prefix("bases[0]") {
                            Some(rest) => format!("a{rest}"),
                            None => field,
                        };
                        morphspace_core::CoreError::Invalid { field, reason }
                    }
                    other => other,
                },
            )?;
            morph
                .check_object(b.shape(), b.values())
                .map_err(|e| e.within("b"))?;
            let out = morph.morph(a.shape(), a.values(), b.values(), t)?;
            finite_result(&out, "t")?;
            Encoded::json(&json!({ "object": encode(a.shape(), &out) }))
        })
        .await?
}
