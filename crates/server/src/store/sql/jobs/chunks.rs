//! A batch job's chunks: the spans done, and one written with its progress.

use super::*;

pub(in super::super) async fn chunk_spans(
    pool: &Pool,
    id: &str,
) -> StoreResult<Vec<(usize, usize)>> {
    let rows: Vec<(i64, i64)> =
        sqlx::query_as("SELECT start, count FROM job_chunks WHERE job_id = $1 ORDER BY start")
            .bind(id)
            .fetch_all(pool)
            .await?;
    Ok(rows
        .into_iter()
        .map(|(s, n)| (s as usize, n as usize))
        .collect())
}

/// The progress and the chunk commit together, and only while the attempt
/// owns its job: a chunk of a stale attempt would otherwise land beside
/// the current attempt's.
pub(in super::super) async fn write_chunk(
    pool: &Pool,
    id: &str,
    attempt: i64,
    chunk: &Chunk,
    progress: &Value,
) -> StoreResult<bool> {
    let (id, progress) = (id.to_string(), progress.to_string());
    let (start, count) = (chunk.start as i64, chunk.count as i64);
    let entries = chunk.entries.clone();
    super::super::transaction::write(pool, move |tx| {
        Box::pin(async move {
            let owned = sqlx::query(
                "UPDATE jobs SET progress = $1 WHERE id = $2 AND attempts = $3 AND status = 'processing'",
            )
            .bind(progress)
            .bind(&id)
            .bind(attempt)
            .execute(&mut *tx)
            .await?
            .rows_affected()
                == 1;
            if owned {
                sqlx::query(
                    "INSERT INTO job_chunks (job_id, start, count, entries) VALUES ($1, $2, $3, $4)
                     ON CONFLICT (job_id, start) DO UPDATE SET count = excluded.count, entries = excluded.entries",
                )
                .bind(&id)
                .bind(start)
                .bind(count)
                .bind(entries)
                .execute(&mut *tx)
                .await?;
            }
            Ok(owned)
        })
    })
    .await
}
