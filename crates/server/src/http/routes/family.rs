//! What the core computes about a space as a whole, once per space:
//! `GET /v1/spaces/{id}/properties` (the morph's property checks, seed 5.1
//! and 5.12 to 5.14) and `GET /v1/spaces/{id}/modes` (the principal modes of
//! its bases, seed 5.6). Both run in the compute pool; the core keeps the
//! result with the space, so a second call only encodes it.

use std::io::Write;

use axum::extract::{Path, State};
use axum::response::{IntoResponse, Response};
use morphspace_core::properties::{Drawn, Evidence, COMPOSITION_TOL, NEAT_TOL, SAMPLES, SEED};
use morphspace_core::PropertyReport;
use serde_json::{json, Value};

use crate::codec::encoded::{spool_bytes, Spool};
use crate::codec::json::encode;
use crate::compute::Cost;
use crate::derived::Answer;
use crate::error::{ApiError, ApiResult};
use crate::http::auth::Tenant;
use crate::http::routes::Encoded;
use crate::state::AppS;

/// One sampled object: a base by index, or the synthesis at weights.
fn drawn_json(d: &Drawn) -> Value {
    match d {
        Drawn::Base(i) => json!({ "base": i }),
        Drawn::Mix(w) => json!({ "weights": w }),
    }
}

/// A property's verdict, its largest residual and where it was found,
/// with the parameters named as the property's equation names them.
fn check_json(residual: f64, tolerance: f64, evidence: &Option<Evidence>, names: &[&str]) -> Value {
    let at = evidence.as_ref().map(|e| {
        let parameters: serde_json::Map<String, Value> = names
            .iter()
            .zip(&e.parameters)
            .map(|(n, p)| (n.to_string(), json!(p)))
            .collect();
        json!({
            "sample": e.sample,
            "a": drawn_json(&e.objects[0]),
            "b": drawn_json(&e.objects[1]),
            "c": drawn_json(&e.objects[2]),
            "parameters": parameters,
        })
    });
    json!({
        "holds": residual <= tolerance,
        "largest_residual": residual,
        "tolerance": tolerance,
        "at": at,
    })
}

fn properties_json(r: &PropertyReport) -> Value {
    let [id, lin, dist, comp] = &r.evidence;
    json!({
        "samples": r.samples,
        "seed": SEED,
        "neat": r.neat,
        "identity": check_json(r.identity, NEAT_TOL, id, &[]),
        "linearity": check_json(r.linearity, NEAT_TOL, lin, &["x", "y", "z"]),
        "distributivity": check_json(r.distributivity, NEAT_TOL, dist, &["x", "z"]),
        "compositionability": check_json(
            r.compositionability,
            COMPOSITION_TOL,
            comp,
            &["tau", "s", "side"],
        ),
    })
}

/// `GET /v1/spaces/{id}/properties`: one computation per space however
/// many ask (`crate::derived`); 202 while it runs past the wait.
pub async fn properties(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    uri: axum::http::Uri,
) -> ApiResult<Response> {
    let space = state.tenant_space(&id, &tenant).await?.space.clone();
    let size = space.shape().len();
    // About 60 morphs a sample, each with a few objects in flight.
    let cost = Cost::new(SAMPLES * 60 * size * space.base_count(), size * 8 * 16);
    if space.properties_ready() {
        // Kept with the space: only encoded, as any small answer is.
        let body = state
            .compute
            .run(Cost::new(size, size * 8), move |_| {
                Encoded::json(&properties_json(space.properties()?))
            })
            .await??;
        return Ok(body.into_response());
    }
    let answer = state
        .derived
        .get(&state.compute, &id, "properties", cost, move |control| {
            Encoded::json(&properties_json(space.properties_with(control)?))
        })
        .await;
    derived_response(answer, &uri)
}

/// `GET /v1/spaces/{id}/modes`, computed as the properties are.
pub async fn modes(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    uri: axum::http::Uri,
) -> ApiResult<Response> {
    let space = state.tenant_space(&id, &tenant).await?.space.clone();
    let (n, size) = (space.base_count(), space.shape().len());
    // The thin SVD of the d x n centred bases, U and the JSON of n objects.
    let cost = Cost::new(size * n * n, modes_working_bytes(n, size));
    if space.modes_ready() {
        let encode = Cost::new(size * n, modes_encoding_bytes(n, size));
        let body = state
            .compute
            .run(encode, move |_| modes_body(&space))
            .await??;
        return Ok(body.into_response());
    }
    let answer = state
        .derived
        .get(&state.compute, &id, "modes", cost, move |_| {
            modes_body(&space)
        })
        .await;
    derived_response(answer, &uri)
}

/// Bytes of the JSON of `/modes` for `n` bases of `d` values, at most: at
/// most `n - 1` directions and the mean, 25 bytes a number (ryu's longest
/// form and its comma), and 256 bytes of keys and scalars a mode.
pub fn modes_text_bytes(n: usize, d: usize) -> usize {
    n.saturating_mul(d.saturating_mul(25) + 256) + 256
}

/// Working memory of `/modes`, at most: the thin SVD (four d x n matrices
/// of 8 bytes a value: the centred bases, the SVD's working copy, its U and
/// the directions kept), the answer's spool, and one object's JSON tree at
/// a time (56 bytes a value). integration/estimates.rs holds it to the
/// measured peak.
pub fn modes_working_bytes(n: usize, d: usize) -> usize {
    d.saturating_mul(n).saturating_mul(32) + modes_encoding_bytes(n, d)
}

/// Memory of encoding `/modes` once they are computed: the spool and one
/// object's JSON tree.
pub fn modes_encoding_bytes(n: usize, d: usize) -> usize {
    spool_bytes(modes_text_bytes(n, d)) + d * 56 + 4096
}

/// The body of `/modes`, printed into a spool, one object's JSON tree
/// alive at a time. The keys are in the order a `Value`'s map sorts them,
/// as every JSON answer of the service.
fn modes_body(space: &morphspace_core::Space) -> ApiResult<Encoded> {
    let m = space.modes();
    let shape = space.shape();
    let mut out = Spool::new();
    let io = |e: std::io::Error| ApiError::Internal(e.to_string());
    let print = |out: &mut Spool, v: &Value| {
        serde_json::to_writer(out, v).map_err(|e| ApiError::Internal(e.to_string()))
    };
    write!(out, "{{\"exact\":{},\"mean\":", space.is_linear()).map_err(io)?;
    print(&mut out, &encode(shape, &m.mean))?;
    out.write_all(b",\"modes\":[").map_err(io)?;
    let mut cumulative = 0.0;
    for (k, ((v, f), dir)) in m
        .variances
        .iter()
        .zip(m.fractions())
        .zip(&m.directions)
        .enumerate()
    {
        cumulative += f;
        if k > 0 {
            out.write_all(b",").map_err(io)?;
        }
        print(
            &mut out,
            &json!({
                "variance": v,
                "sd": v.sqrt(),
                "fraction": f,
                "cumulative": cumulative.min(1.0),
                "direction": encode(shape, dir),
            }),
        )?;
    }
    out.write_all(b"],\"total_variance\":").map_err(io)?;
    print(&mut out, &json!(m.variances.iter().sum::<f64>()))?;
    out.write_all(b"}").map_err(io)?;
    Encoded::spooled("application/json", out)
}

/// Seconds a client is told to wait before it asks for a view in flight again.
const RETRY_AFTER: u32 = 2;

/// The view, its failure, or 202 with where and when to ask again.
fn derived_response(answer: Answer, uri: &axum::http::Uri) -> ApiResult<Response> {
    match answer {
        Answer::Ready(r) => match r.as_ref() {
            Ok(body) => Ok(body.clone().into_response()),
            Err(e) => Err(e.clone()),
        },
        Answer::Computing => Ok((
            axum::http::StatusCode::ACCEPTED,
            [
                (axum::http::header::LOCATION, uri.to_string()),
                (axum::http::header::RETRY_AFTER, RETRY_AFTER.to_string()),
            ],
            axum::Json(json!({
                "status": "computing",
                "detail": "this view is being computed; ask again at Location after Retry-After seconds",
            })),
        )
            .into_response()),
    }
}
