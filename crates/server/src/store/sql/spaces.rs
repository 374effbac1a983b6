//! The spaces aggregate: a space's row, its bases, and deleting it with its
//! unfinished jobs.

use std::sync::Arc;

use morphspace_core::{Kind, Space};

use super::{Backend, Db, TENANT_LOCK};
use crate::clock::{now, unix_now};
use crate::problem::{ErrorCode, Problem};
use crate::store::format::{
    alignment_from_doc, alignment_to_doc, blob_view, from_blob, quality_from_doc, quality_to_doc,
    shape_from_doc, shape_to_doc, to_blob,
};
use crate::store::{Align, Precomputed, SpaceRecord, StoreError, StoreResult, StoredSpace};

/// The backend's pool (this file is compiled once per backend).
type Pool = sqlx::Pool<Db>;

/// The columns of a listed space: no blobs, no shape.
const COLUMNS: &str = "seq, id, name, kind, morph, distance, base_count, object_size, quality, align, alignment, tenant, created_at";

crate::store::from_row! {
    struct Row {
        seq: i64,
        id: String,
        name: Option<String>,
        kind: String,
        morph: String,
        distance: String,
        base_count: i64,
        object_size: i64,
        quality: String,
        align: String,
        alignment: Option<String>,
        tenant: String,
        created_at: String,
    }
}

impl TryFrom<Row> for SpaceRecord {
    type Error = StoreError;

    fn try_from(r: Row) -> StoreResult<SpaceRecord> {
        let bad = |what: &str| StoreError::Corrupt(format!("space {}: a bad {what}", r.id));
        Ok(SpaceRecord {
            kind: Kind::parse(&r.kind).ok_or_else(|| bad("kind"))?,
            morph: morphspace_core::morph::by_name(&r.morph).ok_or_else(|| bad("morph"))?,
            distance: morphspace_core::distance::by_name(&r.distance)
                .ok_or_else(|| bad("distance"))?,
            base_count: usize::try_from(r.base_count).map_err(|_| bad("base count"))?,
            object_size: usize::try_from(r.object_size).map_err(|_| bad("object size"))?,
            quality: quality_from_doc(&r.quality)?,
            align: Align::parse(&r.align).ok_or_else(|| bad("alignment mode"))?,
            alignment: r.alignment.as_deref().map(alignment_from_doc).transpose()?,
            seq: r.seq,
            name: r.name,
            tenant: r.tenant,
            created_at: r.created_at,
            id: r.id,
        })
    }
}

/// Bytes of one stored part of a base: the most one write transaction
/// holds the write lock for while a space's bases are written.
const PART_BYTES: usize = 4 << 20;

/// Stores a space, if its tenant keeps fewer than `limit` spaces (exactly,
/// across replicas: near the limit under `TENANT_LOCK`, as for jobs); false
/// when it keeps that many.
///
/// The bases go first, in parts of `PART_BYTES`, each its own short write,
/// so that other writers take turns with a registration of hundreds of MB
/// instead of waiting behind it; then one small transaction counts the
/// tenant's spaces and inserts the space's row, which is what makes the
/// space exist. Parts whose row never came are deleted (at once where the
/// insert is refused; by [`sweep_parts`] where the process died).
///
/// Statements that bind large blobs are not kept in the connection's
/// statement cache (`persistent(false)`): sqlx clears a cached statement's
/// bindings only before its next use, so every pooled connection kept its
/// last base (hundreds of MB) alive for good.
pub(super) async fn insert(
    store: &Backend,
    r: SpaceRecord,
    pre: Precomputed,
    space: Arc<Space>,
    limit: i64,
) -> StoreResult<bool> {
    let created = unix_now();
    for i in 0..space.base_count() {
        let bytes = space.base(i).len() * 8;
        for (part, start) in (0..bytes.max(1)).step_by(PART_BYTES).enumerate() {
            let (id, space) = (r.id.clone(), space.clone());
            super::transaction::write(&store.pool, move |tx| {
                Box::pin(async move {
                    let blob = blob_view(space.base(i));
                    let end = (start + PART_BYTES).min(blob.len());
                    sqlx::query(
                        "INSERT INTO base_parts (space_id, idx, part, data, created_unix) VALUES ($1, $2, $3, $4, $5)",
                    )
                    .bind(&id)
                    .bind(i as i64)
                    .bind(part as i64)
                    .bind(&blob[start.min(end)..end])
                    .bind(created)
                    .persistent(false)
                    .execute(&mut *tx)
                    .await?;
                    Ok(())
                })
            })
            .await?;
        }
    }
    let id = r.id.clone();
    let inserted = super::transaction::write(&store.pool, move |tx| {
            Box::pin(async move {
                let count = "SELECT COUNT(*) FROM spaces WHERE tenant = $1";
                let mut kept: i64 = sqlx::query_scalar(count)
                    .bind(&r.tenant)
                    .fetch_one(&mut *tx)
                    .await?;
                // Near the limit, count again under the tenant's lock (each
                // statement sees what has committed when it starts).
                if let Some(lock) = TENANT_LOCK.filter(|_| kept >= limit - super::transaction::RACING) {
                    sqlx::query(lock).bind(&r.tenant).execute(&mut *tx).await?;
                    kept = sqlx::query_scalar(count)
                        .bind(&r.tenant)
                        .fetch_one(&mut *tx)
                        .await?;
                }
                if kept >= limit {
                    return Ok(false);
                }
                sqlx::query(
                    "INSERT INTO spaces (id, name, kind, morph, distance, base_count, object_size, shape, quality, gram, projection, projection_evaluations, align, alignment, tenant, created_at)
                     VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16)",
                )
                .bind(&r.id)
                .bind(&r.name)
                .bind(r.kind.as_str())
                .bind(r.morph.name())
                .bind(r.distance.name())
                .bind(r.base_count as i64)
                .bind(r.object_size as i64)
                .bind(shape_to_doc(space.shape()))
                .bind(quality_to_doc(&r.quality))
                .bind(pre.gram.as_deref().map(to_blob))
                .bind(pre.projection.as_ref().map(|(p, _)| to_blob(p)))
                .bind(pre.projection.as_ref().map(|(_, e)| *e as i64))
                .bind(r.align.as_str())
                .bind(r.alignment.as_deref().map(alignment_to_doc))
                .bind(&r.tenant)
                .bind(&r.created_at)
                .persistent(false)
                .execute(&mut *tx)
                .await?;
                Ok(true)
            })
        })
        .await;
    if !matches!(inserted, Ok(true)) {
        // Refused, or failed: the parts belong to no space.
        let _ = sqlx::query("DELETE FROM base_parts WHERE space_id = $1")
            .bind(&id)
            .execute(&store.pool)
            .await;
    }
    inserted
}

/// Deletes the parts of bases whose space never came (a registration cut
/// off, or a process that died, between its parts and its row), once they
/// are an hour old; the count deleted.
pub(super) async fn sweep_parts(pool: &Pool) -> StoreResult<u64> {
    Ok(sqlx::query(
        "DELETE FROM base_parts WHERE created_unix < $1
           AND NOT EXISTS (SELECT 1 FROM spaces s WHERE s.id = base_parts.space_id)",
    )
    .bind(unix_now() - 3600.0)
    .execute(pool)
    .await?
    .rows_affected())
}

pub(super) async fn get(pool: &Pool, id: &str, tenant: &str) -> StoreResult<Option<SpaceRecord>> {
    let row: Option<Row> = sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM spaces WHERE id = $1 AND tenant = $2"
    ))
    .bind(id)
    .bind(tenant)
    .fetch_optional(pool)
    .await?;
    row.map(SpaceRecord::try_from).transpose()
}

crate::store::from_row! {
    struct Heavy {
        shape: String,
        gram: Option<Vec<u8>>,
        projection: Option<Vec<u8>>,
        projection_evaluations: Option<i64>,
    }
}

pub(super) async fn load(pool: &Pool, id: &str, tenant: &str) -> StoreResult<Option<StoredSpace>> {
    let Some(record) = get(pool, id, tenant).await? else {
        return Ok(None);
    };
    let mut conn = pool.acquire().await?;
    let heavy: Heavy = sqlx::query_as(
        "SELECT shape, gram, projection, projection_evaluations FROM spaces WHERE id = $1",
    )
    .bind(id)
    .fetch_optional(&mut *conn)
    .await?
    .ok_or(StoreError::NotFound)?;
    let parts: Vec<(i64, Vec<u8>)> =
        sqlx::query_as("SELECT idx, data FROM base_parts WHERE space_id = $1 ORDER BY idx, part")
            .bind(id)
            .fetch_all(&mut *conn)
            .await?;
    let mut blobs: Vec<(Vec<u8>,)> = Vec::with_capacity(record.base_count);
    for (idx, data) in parts {
        match blobs.len() as i64 - 1 {
            last if last == idx => blobs.last_mut().expect("a base").0.extend_from_slice(&data),
            _ => blobs.push((data,)),
        }
    }
    if blobs.len() != record.base_count {
        return Err(StoreError::Corrupt(format!(
            "space {id}: {} of its {} bases",
            blobs.len(),
            record.base_count
        )));
    }
    let read = blobs.iter().map(|(b,)| b.len()).sum::<usize>()
        + heavy.gram.as_ref().map_or(0, Vec::len)
        + heavy.projection.as_ref().map_or(0, Vec::len);
    super::transaction::after_read(&mut conn, read);
    drop(conn);
    let bases = blobs
        .into_iter()
        .map(|(b,)| from_blob(&b))
        .collect::<StoreResult<Vec<_>>>()?;
    let projection = match heavy.projection {
        Some(p) => Some((
            from_blob(&p)?,
            heavy.projection_evaluations.unwrap_or(0).max(0) as u64,
        )),
        None => None,
    };
    Ok(Some(StoredSpace {
        shape: shape_from_doc(record.kind, &heavy.shape)?,
        record,
        bases,
        precomputed: Precomputed {
            gram: heavy.gram.as_deref().map(from_blob).transpose()?,
            projection,
        },
    }))
}

pub(super) async fn page(
    pool: &Pool,
    tenant: &str,
    from: i64,
    limit: i64,
) -> StoreResult<(Vec<SpaceRecord>, i64)> {
    let rows: Vec<Row> = sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM spaces WHERE tenant = $1 AND seq >= $2 ORDER BY seq LIMIT $3"
    ))
    .bind(tenant)
    .bind(from)
    .bind(limit)
    .fetch_all(pool)
    .await?;
    let records = rows
        .into_iter()
        .map(SpaceRecord::try_from)
        .collect::<StoreResult<Vec<_>>>()?;
    Ok((records, count(pool, tenant).await?))
}

pub(super) async fn count(pool: &Pool, tenant: &str) -> StoreResult<i64> {
    Ok(
        sqlx::query_scalar("SELECT COUNT(*) FROM spaces WHERE tenant = $1")
            .bind(tenant)
            .fetch_one(pool)
            .await?,
    )
}

pub(super) async fn set_projection(
    pool: &Pool,
    id: &str,
    entries: Vec<f64>,
    evaluations: u64,
) -> StoreResult<()> {
    sqlx::query("UPDATE spaces SET projection = $1, projection_evaluations = $2 WHERE id = $3")
        .persistent(false)
        .bind(blob_view(&entries).as_ref())
        .bind(evaluations as i64)
        .bind(id)
        .execute(pool)
        .await?;
    Ok(())
}

pub(super) async fn delete(
    store: &Backend,
    id: &str,
    tenant: &str,
) -> StoreResult<Option<Vec<String>>> {
    let (id, tenant) = (id.to_string(), tenant.to_string());
    let error = serde_json::to_string(&Problem::new(
        ErrorCode::SpaceDeleted,
        "the space was deleted",
        None,
    ))
    .expect("a problem serialises");
    super::transaction::write(&store.pool, move |tx| {
            Box::pin(async move {
                let gone = sqlx::query("DELETE FROM spaces WHERE id = $1 AND tenant = $2")
                    .bind(&id)
                    .bind(&tenant)
                    .execute(&mut *tx)
                    .await?
                    .rows_affected();
                if gone == 0 {
                    return Ok(None);
                }
                sqlx::query("DELETE FROM base_parts WHERE space_id = $1")
                    .bind(&id)
                    .execute(&mut *tx)
                    .await?;
                // Its unfinished jobs end canceled, each with its event; in
                // this transaction, the set cannot change on SQLite, and on
                // PostgreSQL the end skips a job that ended meanwhile.
                let unfinished: Vec<(String, String)> = sqlx::query_as(
                    "SELECT id, method FROM jobs WHERE space_id = $1 AND status IN ('enqueued', 'processing')",
                )
                .bind(&id)
                .fetch_all(&mut *tx)
                .await?;
                if unfinished.is_empty() {
                    return Ok(Some(vec![]));
                }
                let finished_at = now();
                let ends: Vec<super::ended::Ending> = unfinished
                    .iter()
                    .map(|(job, method)| {
                        super::ended::Ending::canceled(
                            job,
                            &tenant,
                            &id,
                            method,
                            &finished_at,
                            error.clone(),
                        )
                    })
                    .collect();
                let canceled = super::ended::end(tx, &ends, finished_at, false).await?;
                Ok(Some(canceled))
            })
        })
        .await
}
