//! The in-memory cache of loaded spaces: a least-recently-used map bounded
//! by bytes (`--cache-bytes`), so that many large spaces cannot hold the
//! process's memory for good. An evicted space is loaded from the database
//! again when it is next asked for; a space in use by a request or job stays
//! alive through its `Arc` whatever the cache does.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::app::LoadedSpace;

struct Entry {
    space: Arc<LoadedSpace>,
    bytes: usize,
    used: u64,
}

#[derive(Default)]
struct Inner {
    entries: HashMap<String, Entry>,
    bytes: usize,
    clock: u64,
}

/// Loaded spaces by id, at most `limit` bytes of them.
pub struct SpaceCache {
    inner: Mutex<Inner>,
    limit: usize,
}

impl SpaceCache {
    /// An empty cache holding at most `limit` bytes.
    pub fn new(limit: usize) -> SpaceCache {
        SpaceCache {
            inner: Mutex::default(),
            limit,
        }
    }

    /// The space `id`, marked as just used.
    pub fn get(&self, id: &str) -> Option<Arc<LoadedSpace>> {
        let mut inner = self.inner.lock().expect("space cache lock");
        inner.clock += 1;
        let now = inner.clock;
        inner.entries.get_mut(id).map(|e| {
            e.used = now;
            e.space.clone()
        })
    }

    /// Keeps `space`, dropping the least recently used others until the
    /// total fits. A space larger than the whole limit is not kept at all.
    pub fn insert(&self, space: Arc<LoadedSpace>) {
        let bytes = space.bytes();
        let mut inner = self.inner.lock().expect("space cache lock");
        if let Some(old) = inner.entries.remove(&space.row.id) {
            inner.bytes -= old.bytes;
        }
        if bytes > self.limit {
            return;
        }
        while inner.bytes + bytes > self.limit {
            let Some(oldest) = inner
                .entries
                .iter()
                .min_by_key(|(_, e)| e.used)
                .map(|(k, _)| k.clone())
            else {
                break;
            };
            let gone = inner.entries.remove(&oldest).expect("present");
            inner.bytes -= gone.bytes;
        }
        inner.clock += 1;
        let used = inner.clock;
        inner.bytes += bytes;
        inner
            .entries
            .insert(space.row.id.clone(), Entry { space, bytes, used });
    }

    /// Drops the space `id`.
    pub fn remove(&self, id: &str) {
        let mut inner = self.inner.lock().expect("space cache lock");
        if let Some(old) = inner.entries.remove(id) {
            inner.bytes -= old.bytes;
        }
    }

    /// Bytes held now, and the number of spaces.
    pub fn usage(&self) -> (usize, usize) {
        let inner = self.inner.lock().expect("space cache lock");
        (inner.bytes, inner.entries.len())
    }
}
