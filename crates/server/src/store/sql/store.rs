//! The `Store` trait for a backend, in terms of its aggregates (compiled
//! once per backend, like the aggregates themselves).

use std::sync::Arc;
use std::time::Duration;

use futures_util::future::BoxFuture;
use morphspace_core::Space;
use serde_json::Value;

use super::Backend;
use crate::problem::Problem;
use crate::store::{
    signals, Call, Chunk, ClaimedJob, DeliveryRecord, DueDelivery, End, JobFilter, JobPage,
    JobRecord, JobStatus, KeptResponse, NewJob, Outcome, Precomputed, Settled, Signal, SpaceRecord,
    Store, StoreError, StoreResult, StoredResponse, StoredSpace, WebhookRecord,
};

impl Store for Backend {
    fn insert_space(
        &self,
        record: SpaceRecord,
        precomputed: Precomputed,
        space: Arc<Space>,
        limit: i64,
    ) -> Call<'_, bool> {
        Box::pin(super::spaces::insert(
            self,
            record,
            precomputed,
            space,
            limit,
        ))
    }

    fn space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<SpaceRecord>> {
        Box::pin(super::spaces::get(&self.pool, id, tenant))
    }

    fn load_space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<StoredSpace>> {
        Box::pin(super::spaces::load(&self.pool, id, tenant))
    }

    fn spaces<'a>(
        &'a self,
        tenant: &'a str,
        from: i64,
        limit: i64,
    ) -> Call<'a, (Vec<SpaceRecord>, i64)> {
        Box::pin(super::spaces::page(&self.pool, tenant, from, limit))
    }

    fn space_count<'a>(&'a self, tenant: &'a str) -> Call<'a, i64> {
        Box::pin(super::spaces::count(&self.pool, tenant))
    }

    fn set_projection<'a>(
        &'a self,
        id: &'a str,
        entries: Vec<f64>,
        evaluations: u64,
    ) -> Call<'a, ()> {
        Box::pin(super::spaces::set_projection(
            &self.pool,
            id,
            entries,
            evaluations,
        ))
    }

    fn delete_space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<Vec<String>>> {
        Box::pin(super::spaces::delete(self, id, tenant))
    }

    fn insert_job(&self, job: NewJob, limit: i64) -> Call<'_, Option<JobRecord>> {
        Box::pin(super::jobs::insert(&self.pool, job, limit))
    }

    fn insert_jobs(
        &self,
        jobs: Vec<NewJob>,
        limit: i64,
    ) -> Call<'_, Vec<StoreResult<Option<JobRecord>>>> {
        Box::pin(super::jobs::insert_many(&self.pool, jobs, limit))
    }

    fn job<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<JobRecord>> {
        Box::pin(super::jobs::get(&self.pool, id, tenant))
    }

    fn job_state<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<JobRecord>> {
        Box::pin(super::jobs::get_state(&self.pool, id, tenant))
    }

    fn jobs<'a>(&'a self, filter: &'a JobFilter, from: i64, limit: i64) -> Call<'a, JobPage> {
        Box::pin(super::jobs::page(&self.pool, filter, from, limit))
    }

    fn job_counts(&self) -> Call<'_, Vec<(JobStatus, i64)>> {
        Box::pin(super::jobs::counts(&self.pool))
    }

    fn claim<'a>(&'a self, owner: &'a str, lease: f64, max: usize) -> Call<'a, Vec<ClaimedJob>> {
        Box::pin(super::jobs::claim(&self.relaxed, owner, lease, max, false))
    }

    fn claim_short<'a>(&'a self, owner: &'a str, lease: f64) -> Call<'a, Option<ClaimedJob>> {
        Box::pin(async move {
            Ok(super::jobs::claim(&self.relaxed, owner, lease, 1, true)
                .await?
                .pop())
        })
    }

    fn job_target<'a>(&'a self, id: &'a str) -> Call<'a, Option<Vec<f64>>> {
        Box::pin(super::jobs::target(&self.relaxed, id))
    }

    // A lost drop costs disk until the next sweep, nothing more: the
    // relaxed pool's commits are enough.
    fn drop_targets<'a>(&'a self, id: Option<&'a str>) -> Call<'a, u64> {
        Box::pin(super::jobs::drop_targets(&self.relaxed, id))
    }

    fn sweep_base_parts(&self) -> Call<'_, u64> {
        Box::pin(super::spaces::sweep_parts(&self.pool))
    }

    fn heartbeat<'a>(&'a self, id: &'a str, attempt: i64, lease: f64) -> Call<'a, bool> {
        Box::pin(super::jobs::heartbeat(&self.relaxed, id, attempt, lease))
    }

    fn set_progress<'a>(&'a self, id: &'a str, attempt: i64, progress: &'a Value) -> Call<'a, ()> {
        Box::pin(super::jobs::set_progress(
            &self.relaxed,
            id,
            attempt,
            progress,
        ))
    }

    fn retry<'a>(
        &'a self,
        id: &'a str,
        attempt: i64,
        backoff: f64,
        error: &'a Problem,
    ) -> Call<'a, bool> {
        Box::pin(super::jobs::retry(&self.pool, id, attempt, backoff, error))
    }

    fn release<'a>(&'a self, owner: &'a str) -> Call<'a, u64> {
        Box::pin(super::jobs::release(&self.pool, owner))
    }

    fn set_canceled_progress<'a>(&'a self, id: &'a str, progress: &'a Value) -> Call<'a, ()> {
        Box::pin(super::jobs::set_canceled_progress(&self.pool, id, progress))
    }

    fn finish<'a>(&'a self, id: &'a str, attempt: i64, outcome: Outcome) -> Call<'a, bool> {
        Box::pin(super::jobs::finish(&self.pool, id, attempt, outcome))
    }

    fn finish_many(&self, ends: Vec<End>) -> Call<'_, Vec<bool>> {
        Box::pin(async move { super::jobs::finish_many(&self.pool, &ends).await })
    }

    fn chunk_spans<'a>(&'a self, id: &'a str) -> Call<'a, Vec<(usize, usize)>> {
        Box::pin(super::jobs::chunk_spans(&self.pool, id))
    }

    fn write_chunk<'a>(
        &'a self,
        id: &'a str,
        attempt: i64,
        chunk: &'a Chunk,
        progress: &'a Value,
    ) -> Call<'a, bool> {
        Box::pin(super::jobs::write_chunk(
            &self.pool, id, attempt, chunk, progress,
        ))
    }

    fn cancel<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<(JobRecord, bool)>> {
        Box::pin(super::jobs::cancel(&self.pool, id, tenant))
    }

    fn insert_webhook(&self, webhook: WebhookRecord, limit: i64) -> Call<'_, bool> {
        Box::pin(super::webhooks::insert(&self.pool, webhook, limit))
    }

    fn webhook<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<WebhookRecord>> {
        Box::pin(super::webhooks::get(&self.pool, id, tenant))
    }

    fn webhooks<'a>(&'a self, tenant: &'a str) -> Call<'a, Vec<WebhookRecord>> {
        Box::pin(super::webhooks::list(&self.pool, tenant))
    }

    fn delete_webhook<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, bool> {
        Box::pin(super::webhooks::delete(&self.pool, id, tenant))
    }

    fn deliveries<'a>(
        &'a self,
        webhook_id: &'a str,
        tenant: &'a str,
        limit: i64,
    ) -> Call<'a, Vec<DeliveryRecord>> {
        Box::pin(super::webhooks::deliveries(
            &self.pool, webhook_id, tenant, limit,
        ))
    }

    fn claim_deliveries(&self, until: f64, max: usize) -> Call<'_, Vec<DueDelivery>> {
        Box::pin(super::webhooks::claim(&self.pool, until, max))
    }

    fn prune_deliveries(&self, before: f64) -> Call<'_, u64> {
        Box::pin(super::webhooks::prune(&self.pool, before))
    }

    fn settle_delivery<'a>(
        &'a self,
        delivery: &'a DueDelivery,
        settled: Settled,
        disable_after: i64,
    ) -> Call<'a, ()> {
        Box::pin(super::webhooks::settle(
            &self.pool,
            delivery,
            settled,
            disable_after,
        ))
    }

    fn idempotency_claim<'a>(
        &'a self,
        key: &'a str,
        fingerprint: &'a str,
        stale_before: f64,
    ) -> Call<'a, bool> {
        Box::pin(super::idempotency::claim(
            &self.pool,
            key,
            fingerprint,
            stale_before,
        ))
    }

    fn idempotency_kept<'a>(&'a self, key: &'a str) -> Call<'a, Option<KeptResponse>> {
        Box::pin(super::idempotency::kept(&self.pool, key))
    }

    fn idempotency_done<'a>(&'a self, key: &'a str, response: StoredResponse) -> Call<'a, ()> {
        Box::pin(super::idempotency::done(&self.pool, key, response))
    }

    fn idempotency_release<'a>(&'a self, key: &'a str) -> Call<'a, ()> {
        Box::pin(super::idempotency::release(&self.pool, key))
    }

    fn idempotency_job<'a>(&'a self, key: &'a str) -> Call<'a, Option<JobRecord>> {
        Box::pin(super::jobs::keyed(&self.pool, key))
    }

    fn idempotency_expire(&self, before: f64) -> Call<'_, u64> {
        Box::pin(super::idempotency::expire(&self.pool, before))
    }

    fn publish(&self, signal: Signal) {
        super::publish(self, signal)
    }

    fn subscribe(&self) -> signals::Receiver {
        self.signals.subscribe()
    }

    fn computing(&self, started: bool) {
        super::computing(self, started)
    }

    fn setting<'a>(&'a self, name: &'a str) -> Call<'a, Option<Vec<u8>>> {
        Box::pin(async move {
            Ok(
                sqlx::query_scalar("SELECT value FROM settings WHERE name = $1")
                    .bind(name)
                    .fetch_optional(&self.pool)
                    .await?,
            )
        })
    }

    /// Readiness means writes work, not only reads: the probe begins and
    /// rolls back an empty write transaction on its own task, so giving up
    /// on it early leaves nothing open.
    fn can_write(&self, within: Duration) -> Call<'_, ()> {
        Box::pin(async move {
            let probe = super::transaction::write(&self.pool, |tx| {
                Box::pin(async move { sqlx::query("SELECT 1").execute(&mut *tx).await.map(|_| ()) })
            });
            tokio::time::timeout(within, probe)
                .await
                .map_err(|_| StoreError::Unavailable {
                    retry_after: 1,
                    cause: "no write transaction began within the readiness bound".into(),
                })?
        })
    }

    fn close(&self) -> BoxFuture<'_, ()> {
        Box::pin(super::close(self))
    }
}
