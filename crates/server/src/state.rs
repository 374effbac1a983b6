//! The state shared by routes and workers, and the loader of spaces.
//!
//! Middleware takes only its own piece of the state (`State<Gate>`,
//! `State<RequestLimits>`, ...) through axum's `FromRef`, so that auth,
//! limits and metrics know nothing of the rest.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use axum::extract::FromRef;
use morphspace_core::{Object, Space};

use crate::cache::{LoadedSpace, SpaceCache};
use crate::compute::{ComputePool, Cost};
use crate::config::Config;
use crate::cursor::{CursorKey, Cursors};
use crate::derived::Derived;
use crate::error::{ApiError, ApiResult};
use crate::http::auth::Gate;
use crate::http::idempotency::Idempotency;
use crate::http::limits::RequestLimits;
use crate::metrics::Metrics;
use crate::running::Running;
use crate::store::{SharedStore, StoredSpace};
use crate::tenant::Tenant;

/// The state as handlers extract it.
pub type AppS = axum::extract::State<Arc<AppState>>;

/// State shared by routes and workers.
pub struct AppState {
    pub store: SharedStore,
    pub config: Config,
    /// Spaces by id, loaded once and cached.
    pub spaces: Spaces,
    /// The jobs running in this process and the wake-up of idle workers.
    pub running: Running,
    /// This process's name in job leases (workers add their index).
    pub instance: String,
    /// Counters served at `/metrics`.
    pub metrics: Metrics,
    /// API keys and failed-authentication limits.
    pub gate: Gate,
    /// The time and rate limits of requests.
    pub limits: RequestLimits,
    /// The bounded pool of request-time computations.
    pub compute: ComputePool,
    /// Replays of requests with an `Idempotency-Key`.
    pub idempotency: Idempotency,
    /// Derived views (properties, modes) in flight.
    pub derived: Arc<Derived>,
    cursor_key: CursorKey,
}

impl AppState {
    /// New state over an open store.
    pub fn new(store: SharedStore, config: Config, cursor_key: Vec<u8>, gate: Gate) -> Self {
        let compute = ComputePool::new(
            config.compute_thread_count(),
            config.compute_queue,
            config.inflight_byte_count(),
        );
        let metrics = Metrics::default();
        AppState {
            cursor_key: CursorKey(cursor_key),
            spaces: Spaces {
                store: store.clone(),
                cache: SpaceCache::new(config.cache_byte_count()),
                compute: compute.clone(),
            },
            idempotency: Idempotency::new(store.clone(), &config),
            store,
            running: Running::default(),
            instance: uuid::Uuid::new_v4().to_string(),
            derived: Arc::new(Derived::new(
                config.compute_thread_count(),
                Duration::from_secs_f64(config.derived_wait.max(0.0)),
                Duration::from_secs_f64(config.derived_linger.max(0.1)),
                Duration::from_secs_f64(config.max_job_seconds.max(1.0)),
                metrics.clone(),
            )),
            metrics,
            gate,
            limits: RequestLimits::new(&config),
            compute,
            config,
        }
    }

    /// A space of `tenant`, or 404 (also for another tenant's space).
    pub async fn tenant_space(&self, id: &str, tenant: &Tenant) -> ApiResult<Arc<LoadedSpace>> {
        self.spaces.get(id, &tenant.0).await
    }

    /// The list cursors of `tenant`.
    pub fn cursors(&self, tenant: &Tenant) -> Cursors {
        self.cursor_key.of(&tenant.0)
    }
}

macro_rules! sub_states {
    ($($field:ident: $ty:ty,)*) => {
        $(impl FromRef<Arc<AppState>> for $ty {
            fn from_ref(state: &Arc<AppState>) -> Self {
                state.$field.clone()
            }
        })*
    };
}

sub_states! {
    metrics: Metrics,
    gate: Gate,
    limits: RequestLimits,
    compute: ComputePool,
    idempotency: Idempotency,
}

/// The loader of spaces: from the cache, or rebuilt from the store with its
/// stored precomputation (Gram matrix, M), so nothing is recomputed.
pub struct Spaces {
    store: SharedStore,
    cache: SpaceCache,
    compute: ComputePool,
}

impl Spaces {
    /// A space of `tenant` by id (404 also for another tenant's). Another
    /// tenant's id is refused before anything is loaded for it.
    pub async fn get(&self, id: &str, tenant: &str) -> ApiResult<Arc<LoadedSpace>> {
        if let Some(s) = self.cache.get(id) {
            return if s.record.tenant == tenant {
                Ok(s)
            } else {
                Err(ApiError::not_found("space", id))
            };
        }
        let stored = self
            .store
            .load_space(id, tenant)
            .await?
            .ok_or_else(|| ApiError::not_found("space", id))?;
        let size = stored.record.base_count * stored.record.object_size;
        // Rebuilding the space (an `arap` factorisation, a triangulation) is
        // CPU work: it runs in the pool like any other.
        let cost = Cost::new(size * 8, size * 8);
        let loaded = Arc::new(self.compute.run(cost, move |_| rebuild(stored)).await??);
        self.cache.insert(loaded.clone());
        Ok(loaded)
    }

    /// A space of `tenant` if it is cached now, without waiting.
    pub fn cached(&self, id: &str, tenant: &str) -> Option<Arc<LoadedSpace>> {
        self.cache.get(id).filter(|s| s.record.tenant == tenant)
    }

    /// Caches a space just created (and committed).
    pub fn insert(&self, loaded: LoadedSpace) -> Arc<LoadedSpace> {
        let loaded = Arc::new(loaded);
        self.cache.insert(loaded.clone());
        loaded
    }

    /// Bytes the cache holds now, and its number of spaces.
    pub fn usage(&self) -> (usize, usize) {
        self.cache.usage()
    }

    /// Drops a space from the cache.
    pub fn forget(&self, id: &str) {
        self.cache.remove(id);
    }

    /// Drops the cached spaces that are no longer stored: after signals
    /// may have been missed, a delete on another replica among them. (Kept
    /// on a failed look: the next resync looks again.)
    pub async fn recheck(&self) {
        for (id, tenant) in self.cache.held() {
            if let Ok(None) = self.store.space(&id, &tenant).await {
                self.cache.remove(&id);
            }
        }
    }
}

fn rebuild(stored: StoredSpace) -> ApiResult<LoadedSpace> {
    let StoredSpace {
        record,
        shape,
        bases,
        precomputed,
    } = stored;
    let broken =
        |what: &str| ApiError::Internal(format!("stored space {} has a bad {what}", record.id));
    let objects = bases
        .into_iter()
        .map(|b| Object::new(shape.clone(), b))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|_| broken("base"))?;
    let space = Space::new(objects, record.morph.clone(), record.distance.clone())
        .map_err(|_| broken("basis"))?;
    if let Some(g) = &precomputed.gram {
        space.restore_gram(g);
        // The 16-bit copy of PNG bases the least-squares pass reads, built
        // here in the pool rather than by the first job.
        space.linear_levels();
    }
    if let Some((p, evaluations)) = &precomputed.projection {
        space.restore_projection_matrix(p, *evaluations);
    }
    Ok(LoadedSpace {
        projection_saved: AtomicBool::new(precomputed.projection.is_some()),
        record,
        space: Arc::new(space),
    })
}
