//! Reading jobs: one, its state, a tenant's page, the counts by status.

use super::*;

/// The row of job `id` of `tenant`.
pub(super) async fn row_of(pool: &Pool, id: &str, tenant: &str) -> StoreResult<Option<Row>> {
    Ok(sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM jobs WHERE id = $1 AND tenant = $2"
    ))
    .bind(id)
    .bind(tenant)
    .fetch_optional(pool)
    .await?)
}

pub(in super::super) async fn get(
    pool: &Pool,
    id: &str,
    tenant: &str,
) -> StoreResult<Option<JobRecord>> {
    let row = row_of(pool, id, tenant).await?;
    record(pool, row).await
}

pub(in super::super) async fn get_state(
    pool: &Pool,
    id: &str,
    tenant: &str,
) -> StoreResult<Option<JobRecord>> {
    let mut job = row_of(pool, id, tenant)
        .await?
        .map(JobRecord::try_from)
        .transpose()?;
    if let Some(j) = &mut job {
        j.results = None;
    }
    Ok(job)
}

/// Bytes of batch results a page of jobs holds at most beyond its first
/// job. Without it one page of 1000 batch jobs of 10 000 entries each read
/// 7 GB of results, and held several times that as values; a page cut
/// short by it has fewer than `limit` jobs and says where the next begins.
pub const PAGE_RESULT_BYTES: i64 = 8 << 20;

/// Bytes of the results each of the batch jobs `ids` has written.
pub(super) async fn result_bytes(
    pool: &Pool,
    ids: &[&str],
) -> StoreResult<std::collections::HashMap<String, i64>> {
    let mut q = QueryBuilder::<Db>::new(
        "SELECT job_id, CAST(SUM(LENGTH(entries)) AS BIGINT) FROM job_chunks WHERE job_id IN (",
    );
    let mut list = q.separated(", ");
    for id in ids {
        list.push_bind(id.to_string());
    }
    q.push(") GROUP BY job_id");
    Ok(q.build_query_as()
        .fetch_all(pool)
        .await?
        .into_iter()
        .collect())
}

pub(in super::super) async fn page(
    pool: &Pool,
    filter: &JobFilter,
    from: i64,
    limit: i64,
) -> StoreResult<JobPage> {
    fn filtered<'a>(q: &mut QueryBuilder<'a, Db>, f: &'a JobFilter) {
        q.push(" AND tenant = ").push_bind(&f.tenant);
        if let Some(s) = f.status {
            q.push(" AND status = ").push_bind(s.as_str());
        }
        if let Some(s) = &f.space_id {
            q.push(" AND space_id = ").push_bind(s);
        }
    }
    let mut q = QueryBuilder::new(format!("SELECT {COLUMNS} FROM jobs WHERE seq >= "));
    q.push_bind(from);
    filtered(&mut q, filter);
    // One row more than the page: its seq is where the next page begins.
    q.push(" ORDER BY seq LIMIT ").push_bind(limit + 1);
    let mut rows: Vec<Row> = q.build_query_as().fetch_all(pool).await?;
    let mut next = rows.get(limit as usize).map(|r| r.seq);
    rows.truncate(limit as usize);
    let batches: Vec<&str> = rows
        .iter()
        .filter(|r| r.batch_total.is_some())
        .map(|r| r.id.as_str())
        .collect();
    if !batches.is_empty() {
        let sizes = result_bytes(pool, &batches).await?;
        let mut sum = 0;
        let over = rows.iter().enumerate().position(|(i, r)| {
            sum += sizes.get(&r.id).copied().unwrap_or(0);
            i > 0 && sum > PAGE_RESULT_BYTES
        });
        if let Some(k) = over {
            next = Some(rows[k].seq);
            rows.truncate(k);
        }
    }
    let mut c = QueryBuilder::new("SELECT COUNT(*) FROM jobs WHERE 1 = 1");
    filtered(&mut c, filter);
    let total: i64 = c.build_query_scalar().fetch_one(pool).await?;
    Ok(JobPage {
        jobs: records(pool, rows).await?,
        next,
        total,
    })
}

pub(in super::super) async fn counts(pool: &Pool) -> StoreResult<Vec<(JobStatus, i64)>> {
    let rows: Vec<(String, i64)> =
        sqlx::query_as("SELECT status, COUNT(*) FROM jobs GROUP BY status")
            .fetch_all(pool)
            .await?;
    rows.into_iter()
        .map(|(s, n)| {
            JobStatus::parse(&s)
                .map(|s| (s, n))
                .ok_or_else(|| StoreError::Corrupt(format!("a job status `{s}`")))
        })
        .collect()
}
