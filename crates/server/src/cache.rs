//! The in-memory cache of loaded spaces: a least-recently-used map bounded
//! by bytes (`--cache-bytes`), so that many large spaces cannot hold the
//! process's memory for good. An evicted space is loaded from the database
//! again when it is next asked for; a space in use by a request or job stays
//! alive through its `Arc` whatever the cache does.

use std::collections::HashMap;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use morphspace_core::Space;

use crate::store::SpaceRecord;

/// A space in memory with its record.
pub struct LoadedSpace {
    pub record: SpaceRecord,
    pub space: Arc<Space>,
    /// Whether the black-box M is in the store (a job may build it later).
    pub projection_saved: AtomicBool,
}

impl LoadedSpace {
    /// Bytes it holds in memory: bases, Gram matrix and M (each n x n at
    /// most), and the pseudo-inverse beside M.
    pub fn bytes(&self) -> usize {
        let f = std::mem::size_of::<f64>();
        let n = self.space.base_count();
        self.space
            .bases()
            .iter()
            .map(|b| b.len() * f)
            .sum::<usize>()
            + 3 * n * n * f
    }
}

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
        if let Some(old) = inner.entries.remove(&space.record.id) {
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
            .insert(space.record.id.clone(), Entry { space, bytes, used });
    }

    /// Drops the space `id`.
    pub fn remove(&self, id: &str) {
        let mut inner = self.inner.lock().expect("space cache lock");
        if let Some(old) = inner.entries.remove(id) {
            inner.bytes -= old.bytes;
        }
    }

    /// The ids and tenants of the spaces held.
    pub fn held(&self) -> Vec<(String, String)> {
        let inner = self.inner.lock().expect("space cache lock");
        inner
            .entries
            .values()
            .map(|e| (e.space.record.id.clone(), e.space.record.tenant.clone()))
            .collect()
    }

    /// Bytes held now, and the number of spaces.
    pub fn usage(&self) -> (usize, usize) {
        let inner = self.inner.lock().expect("space cache lock");
        (inner.bytes, inner.entries.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loaded(id: &str, values: usize) -> Arc<LoadedSpace> {
        let bases = vec![
            morphspace_core::Object::vector(vec![0.0; values]).unwrap(),
            morphspace_core::Object::vector(vec![1.0; values]).unwrap(),
        ];
        let space = morphspace_core::Space::new(
            bases,
            morphspace_core::morph::by_name("linear").unwrap(),
            morphspace_core::distance::by_name("l2").unwrap(),
        )
        .unwrap();
        Arc::new(LoadedSpace {
            record: crate::store::SpaceRecord {
                seq: 0,
                id: id.into(),
                tenant: String::new(),
                name: None,
                kind: morphspace_core::Kind::Vector,
                morph: morphspace_core::morph::by_name("linear").unwrap(),
                distance: morphspace_core::distance::by_name("l2").unwrap(),
                base_count: 2,
                object_size: values,
                quality: morphspace_core::Quality {
                    singular_values: vec![],
                    condition_ratio: 1.0,
                    rank: 1,
                    independent: true,
                },
                align: crate::store::Align::None,
                alignment: None,
                created_at: String::new(),
            },
            space: Arc::new(space),
            projection_saved: AtomicBool::new(false),
        })
    }

    #[test]
    fn the_least_recently_used_space_goes_first_and_bytes_stay_bounded() {
        let each = loaded("a", 1000).bytes();
        let cache = SpaceCache::new(2 * each + 10);
        cache.insert(loaded("a", 1000));
        cache.insert(loaded("b", 1000));
        assert!(cache.get("a").is_some()); // a is now the more recent
        cache.insert(loaded("c", 1000));
        assert!(cache.get("b").is_none(), "b was least recently used");
        assert!(cache.get("a").is_some() && cache.get("c").is_some());
        assert_eq!(cache.usage(), (2 * each, 2));
        // Larger than the whole limit: not kept, and nothing else evicted.
        cache.insert(loaded("huge", 100_000));
        assert!(cache.get("huge").is_none());
        assert_eq!(cache.usage().1, 2);
        cache.remove("a");
        assert_eq!(cache.usage(), (each, 1));
    }
}
