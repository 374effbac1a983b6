//! What the core computes about a space as a whole, once per space:
//! `GET /v1/spaces/{id}/properties` (the morph's property checks, seed 5.1
//! and 5.12 to 5.14) and `GET /v1/spaces/{id}/modes` (the principal modes of
//! its bases, seed 5.6). Both run in the compute pool; the core keeps the
//! result with the space, so a second call only encodes it.

use axum::extract::{Path, State};
use axum::response::{IntoResponse, Response};
use morphspace_core::properties::{Drawn, Evidence, COMPOSITION_TOL, NEAT_TOL, SAMPLES, SEED};
use morphspace_core::PropertyReport;
use serde_json::{json, Value};

use crate::auth::Tenant;
use crate::codec::json::encode;
use crate::compute::Cost;
use crate::derived::Answer;
use crate::error::ApiResult;
use crate::router::AppS;
use crate::routes::Encoded;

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
    let cost = Cost::new(size * n * n, size * (n + 2) * 40);
    if space.modes_ready() {
        let encode = Cost::new(size * n, size * (n + 2) * 40);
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

/// The body of `/modes`.
fn modes_body(space: &morphspace_core::Space) -> ApiResult<Encoded> {
    let m = space.modes();
    let shape = space.shape();
    let mut cumulative = 0.0;
    let modes: Vec<Value> = m
        .variances
        .iter()
        .zip(m.fractions())
        .zip(&m.directions)
        .map(|((v, f), d)| {
            cumulative += f;
            json!({
                "variance": v,
                "sd": v.sqrt(),
                "fraction": f,
                "cumulative": cumulative.min(1.0),
                "direction": encode(shape, d),
            })
        })
        .collect();
    Encoded::json(&json!({
        "exact": space.is_linear(),
        "mean": encode(shape, &m.mean),
        "total_variance": m.variances.iter().sum::<f64>(),
        "modes": modes,
    }))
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
