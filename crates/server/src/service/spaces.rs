//! Spaces: registering one (bounds, decoding, alignment, precomputation,
//! the insert and the cache), reading a base, deleting one.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use morphspace_core::align::pca_align_all;
use morphspace_core::{CoreError, Kind, Space};
use serde::Deserialize;
use serde_json::Value;

use crate::cache::LoadedSpace;
use crate::clock::now;
use crate::codec::encoded::Encoded;
use crate::codec::json::{decode, encode};
use crate::codec::wire::{Field, ObjectJson};
use crate::compute::Cost;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::state::AppState;
use crate::store::{Align, Precomputed, Signal, SpaceRecord};
use crate::tenant::Tenant;

/// Body of `POST /v1/spaces`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreateSpace {
    name: Option<String>,
    kind: String,
    morph: Option<String>,
    distance: Option<String>,
    align: Option<String>,
    bases: Vec<ObjectJson>,
}

/// Registration-time work we accept, in estimated seconds on one core
/// (the core's cost model, `Space::precompute_estimate`): well inside the
/// request timeout, so that a registration is refused up front rather than
/// cut off after a minute of burnt CPU.
const MAX_PRECOMPUTE_SECONDS: f64 = 10.0;

/// The values an object's JSON form declares, read without decoding it: a
/// PNG's from its header (the first 33 bytes of its base64), arrays by their
/// length. OBJ and PLY count as 0 here: their decoders check the bound
/// themselves (a PLY from its header, an OBJ as it reads).
fn declared_values(v: &ObjectJson) -> usize {
    use base64::Engine;
    if let Some(Field::Other(Value::String(png))) = v.get("png") {
        let head = png.trim().get(..44).unwrap_or("");
        return base64::engine::general_purpose::STANDARD
            .decode(head)
            .ok()
            .and_then(|h| crate::codec::png::header_values(&h).ok())
            .unwrap_or(0);
    }
    ["values", "pixels", "landmarks", "points", "vertices"]
        .iter()
        .map(|k| match v.get(k) {
            Some(Field::Array { flat, .. }) => flat.len(),
            _ => 0,
        })
        .sum()
}

/// The working memory of registering bases of `values` values together:
/// their decoded values, the built space and its precomputation.
pub fn registration_working_bytes(values: usize) -> usize {
    values.saturating_mul(8 * 3)
}

/// 413 when the bases so far hold more than `max` values together.
fn space_within(count: usize, max: usize, field: &str) -> ApiResult<()> {
    if count > max {
        return Err(ApiError::too_large(
            field,
            format!("the bases up to here hold {count} values, more than the {max} a space may hold (--max-space-values)"),
        ));
    }
    Ok(())
}

/// Longest accepted space name.
const MAX_NAME: usize = 200;

/// Registers a space: validates, computes the per-space precomputation
/// (Gram matrix, quality, M where needed) once, stores it and caches it.
pub async fn register(
    state: &AppState,
    tenant: Tenant,
    body: CreateSpace,
) -> ApiResult<Arc<LoadedSpace>> {
    let kind = Kind::parse(&body.kind).ok_or_else(|| {
        ApiError::invalid(
            "kind",
            format!(
                "unknown kind `{}`; expected vector, image, polygon or mesh",
                body.kind
            ),
        )
    })?;
    let morph_name = body.morph.as_deref().unwrap_or("linear");
    let morph = morphspace_core::morph::by_name(morph_name).ok_or_else(|| {
        ApiError::invalid(
            "morph",
            format!(
                "unknown morph `{morph_name}`; expected one of {}",
                morphspace_core::morph::NAMES.join(", ")
            ),
        )
    })?;
    let distance_name = body.distance.as_deref().unwrap_or("l2");
    let distance = morphspace_core::distance::by_name(distance_name).ok_or_else(|| {
        ApiError::invalid(
            "distance",
            format!(
                "unknown distance `{distance_name}`; expected one of {}",
                morphspace_core::distance::NAMES.join(", ")
            ),
        )
    })?;
    if let Some(n) = &body.name {
        if n.chars().count() > MAX_NAME {
            return Err(ApiError::invalid(
                "name",
                format!("at most {MAX_NAME} characters"),
            ));
        }
    }
    if body.bases.len() > morphspace_core::space::MAX_BASES {
        return Err(ApiError::invalid(
            "bases",
            format!(
                "a space holds at most {} bases, got {}",
                morphspace_core::space::MAX_BASES,
                body.bases.len()
            ),
        ));
    }
    // Checked before the bases are decoded, so a tenant at its quota pays
    // nothing; and again as the space is stored, where it is exact across
    // replicas.
    let quota = || {
        ApiError::new(
            ErrorCode::SpaceQuotaExceeded,
            format!(
                "this tenant keeps {} spaces, the most allowed (--max-spaces); delete some first",
                state.config.max_spaces
            ),
        )
    };
    if state.store.space_count(&tenant.0).await? >= state.config.max_spaces {
        return Err(quota());
    }
    let max_object = state.config.max_object_values;
    let max_space = state.config.max_space_values;
    // Bounded before anything is decoded: a PNG's size from its header, any
    // other form from its numbers.
    let mut declared = 0usize;
    for (i, v) in body.bases.iter().enumerate() {
        let field = format!("bases[{i}]");
        let n = declared_values(v);
        crate::codec::json::within(n, max_object, &field)?;
        declared = declared.saturating_add(n);
        space_within(declared, max_space, &field)?;
    }
    let align_name = body.align.unwrap_or_else(|| "none".into());
    let align = Align::parse(&align_name).ok_or_else(|| {
        ApiError::invalid(
            "align",
            format!(
                "unknown alignment `{align_name}`; expected {}",
                Align::NAMES.join(" or ")
            ),
        )
    })?;
    // Decoding, alignment, building the space and its precomputation are
    // CPU work of up to seconds: all of it runs in the compute pool, and
    // stops when the request goes away (its control is canceled).
    let work = Cost::new(
        declared.saturating_mul(64),
        registration_working_bytes(declared),
    );
    let bases = body.bases;
    let (space_morph, space_distance) = (morph.clone(), distance.clone());
    let (space, quality, alignment) = state
        .compute
        .run(work, move |ctl| -> ApiResult<_> {
            let mut objects = Vec::with_capacity(bases.len());
            let mut total = 0usize;
            for (i, v) in bases.into_iter().enumerate() {
                if ctl.is_canceled() {
                    return Err(CoreError::Canceled.into());
                }
                let field = format!("bases[{i}]");
                let o = decode(kind, v, &field, max_object)?;
                total += o.values().len();
                space_within(total, max_space, &field)?;
                objects.push(o);
            }
            let alignment = if align == Align::Pca {
                Some(pca_align_all(&mut objects)?)
            } else {
                None
            };
            let space = Space::new(objects, space_morph, space_distance)?;
            let estimate = space.precompute_estimate();
            if estimate.seconds > MAX_PRECOMPUTE_SECONDS {
                return Err(ApiError::invalid(
                    "bases",
                    format!(
                        "registering this space needs about {:.0} s of computation ({:.1e} morph evaluations for M), more than the {MAX_PRECOMPUTE_SECONDS} s allowed; use fewer or smaller bases",
                        estimate.seconds, estimate.evaluations
                    ),
                ));
            }
            // Registration-time work, done once: quality (and so the Gram
            // matrix for linear l2 spaces, or the black-box M otherwise).
            let quality = space.quality(ctl)?;
            if space.is_linear() && space.distance().is_l2() {
                space.linear_levels();
            }
            Ok((Arc::new(space), quality, alignment))
        })
        .await??;
    let precomputed = Precomputed {
        gram: (space.is_linear() && space.distance().is_l2())
            .then(|| space.linear_factor().entries()),
        projection: space
            .cached_projection_matrix()
            .map(|p| (p.entries(), p.evaluations)),
    };
    let record = SpaceRecord {
        seq: 0,
        id: uuid::Uuid::new_v4().to_string(),
        tenant: tenant.0,
        name: body.name,
        kind,
        morph,
        distance,
        base_count: space.base_count(),
        object_size: space.shape().len(),
        quality,
        align,
        alignment,
        created_at: now(),
    };
    let projection_saved = AtomicBool::new(precomputed.projection.is_some());
    // The write runs on a task of its own: once begun it commits whole even
    // if this request is cut off, and the cache below only ever holds what
    // was committed.
    let stored = state
        .store
        .insert_space(
            record.clone(),
            precomputed,
            space.clone(),
            state.config.max_spaces,
        )
        .await?;
    if !stored {
        return Err(quota());
    }
    Ok(state.spaces.insert(LoadedSpace {
        projection_saved,
        record,
        space,
    }))
}

/// Base `index` (as the path gives it) of a space, encoded as JSON.
pub async fn base(state: &AppState, tenant: &Tenant, id: &str, index: &str) -> ApiResult<Encoded> {
    let loaded = state.tenant_space(id, tenant).await?;
    let n = loaded.space.base_count();
    let i: usize = index.parse().ok().filter(|&i| i < n).ok_or_else(|| {
        ApiError::new(
            ErrorCode::NotFound,
            format!("space `{id}` has bases 0..{}, not `{index}`", n - 1),
        )
    })?;
    // A base may be tens of millions of values: its JSON (up to 24 bytes a
    // value) is written in the pool, not on the runtime.
    let space = loaded.space.clone();
    let size = space.shape().len();
    state
        .compute
        .run(Cost::new(size * 4, size * 32), move |_| {
            Encoded::json(&encode(space.shape(), space.base(i)))
        })
        .await?
}

/// Deletes a space; its unfinished jobs are canceled.
pub async fn delete(state: &AppState, tenant: &Tenant, id: String) -> ApiResult<()> {
    let canceled = state
        .store
        .delete_space(&id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("space", &id))?;
    // Dropped here at once, so this replica never serves it again; the
    // signal drops it on the others (and stops its jobs wherever they run).
    state.spaces.forget(&id);
    for job in canceled {
        state.store.publish(Signal::Canceled(job));
    }
    state.store.publish(Signal::SpaceDeleted(id));
    Ok(())
}
