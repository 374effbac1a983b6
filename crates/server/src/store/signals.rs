//! Signals between replicas: hints that something changed, so that idle
//! workers, running jobs, event streams and space caches act at once
//! instead of at their next poll.
//!
//! Signals are hints, never the truth: the truth is in the database, and
//! everyone who waits on a signal also looks again after a fallback of about
//! a second. So a lost signal (a listener reconnecting, a lagging receiver)
//! costs latency, never correctness. On SQLite (one process) a signal goes
//! straight to the process's own [`Hub`]; on PostgreSQL it goes out with
//! `NOTIFY` and comes back, to every replica, through `LISTEN`.

use tokio::sync::broadcast;

/// What one replica tells all (itself included).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Signal {
    /// A job was enqueued or handed back to the queue: an idle worker
    /// should claim.
    Enqueued,
    /// A job's status or progress changed: its event streams look again.
    Changed(String),
    /// A job was canceled: the replica running it stops it.
    Canceled(String),
    /// A space was deleted: every replica drops it from its cache.
    SpaceDeleted(String),
    /// Signals may have been missed (a listener reconnected, a receiver
    /// lagged): everyone looks again.
    Resync,
}

/// The most bytes one `NOTIFY` payload may carry (PostgreSQL's limit is
/// 8000).
pub const PAYLOAD_LIMIT: usize = 7900;

/// The longest id a signal carries; longer ones are not ids of ours.
const MAX_ID: usize = 200;

impl Signal {
    /// The signal as one line of a payload.
    pub fn encode(&self) -> String {
        match self {
            Signal::Enqueued => "e".into(),
            Signal::Changed(id) => format!("p {id}"),
            Signal::Canceled(id) => format!("c {id}"),
            Signal::SpaceDeleted(id) => format!("d {id}"),
            Signal::Resync => "r".into(),
        }
    }

    /// Reads one line; `None` for a line this version does not know (a
    /// newer replica's), which is skipped rather than trusted.
    pub fn decode(line: &str) -> Option<Signal> {
        let (tag, id) = match line.split_once(' ') {
            Some((tag, id)) => (tag, Some(id)),
            None => (line, None),
        };
        let id = id.filter(|id| {
            !id.is_empty()
                && id.len() <= MAX_ID
                && id
                    .bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
        });
        match (tag, id) {
            ("e", None) => Some(Signal::Enqueued),
            ("r", None) => Some(Signal::Resync),
            ("p", Some(id)) => Some(Signal::Changed(id.into())),
            ("c", Some(id)) => Some(Signal::Canceled(id.into())),
            ("d", Some(id)) => Some(Signal::SpaceDeleted(id.into())),
            _ => None,
        }
    }

    /// Whether this signal concerns job `id`'s event stream.
    pub fn touches_job(&self, id: &str) -> bool {
        match self {
            Signal::Changed(j) | Signal::Canceled(j) => j == id,
            Signal::Resync => true,
            _ => false,
        }
    }
}

/// Packs signals into as few payloads as fit, dropping repeats (a burst of
/// enqueues is one wake-up; a job's progress twice is once).
pub fn pack(signals: &[Signal]) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    let mut payloads = Vec::new();
    let mut current = String::new();
    for s in signals {
        if !seen.insert(s) {
            continue;
        }
        let line = s.encode();
        if !current.is_empty() && current.len() + 1 + line.len() > PAYLOAD_LIMIT {
            payloads.push(std::mem::take(&mut current));
        }
        if !current.is_empty() {
            current.push('\n');
        }
        current.push_str(&line);
    }
    if !current.is_empty() {
        payloads.push(current);
    }
    payloads
}

/// Reads a payload of [`pack`].
pub fn unpack(payload: &str) -> impl Iterator<Item = Signal> + '_ {
    payload.lines().filter_map(Signal::decode)
}

/// One process's receivers of signals.
#[derive(Debug, Clone)]
pub struct Hub {
    tx: broadcast::Sender<Signal>,
}

impl Default for Hub {
    fn default() -> Self {
        // A receiver that falls this far behind is told it lagged and
        // resyncs (see `Signal::Resync`).
        let (tx, _) = broadcast::channel(4096);
        Hub { tx }
    }
}

impl Hub {
    /// Hands `signal` to every receiver of this process.
    pub fn deliver(&self, signal: Signal) {
        // No receiver is not an error: nobody waits.
        let _ = self.tx.send(signal);
    }

    /// A receiver of this process's signals from now on.
    pub fn subscribe(&self) -> Receiver {
        Receiver(self.tx.subscribe())
    }
}

/// A receiver of signals that turns a lag into [`Signal::Resync`].
#[derive(Debug)]
pub struct Receiver(broadcast::Receiver<Signal>);

impl Receiver {
    /// The next signal; `None` once no sender is left.
    pub async fn recv(&mut self) -> Option<Signal> {
        match self.0.recv().await {
            Ok(s) => Some(s),
            Err(broadcast::error::RecvError::Lagged(_)) => Some(Signal::Resync),
            Err(broadcast::error::RecvError::Closed) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_round_trip_and_strangers_are_skipped() {
        let all = [
            Signal::Enqueued,
            Signal::Changed("job_1".into()),
            Signal::Canceled("job-2".into()),
            Signal::SpaceDeleted("sp_3".into()),
            Signal::Resync,
        ];
        for s in &all {
            assert_eq!(Signal::decode(&s.encode()).as_ref(), Some(s));
        }
        for bad in ["", "x", "e extra", "p", "p ", "c a b", "d a;b", "p \u{e9}"] {
            assert_eq!(Signal::decode(bad), None, "{bad:?}");
        }
        assert_eq!(Signal::decode(&format!("p {}", "a".repeat(201))), None);
    }

    #[test]
    fn packing_drops_repeats_and_respects_the_payload_limit() {
        let mut signals = vec![Signal::Enqueued; 50];
        signals.extend((0..2000).map(|i| Signal::Changed(format!("job_{i:06}"))));
        signals.push(Signal::Changed("job_000001".into()));
        let payloads = pack(&signals);
        assert!(payloads.len() > 1);
        assert!(payloads.iter().all(|p| p.len() <= PAYLOAD_LIMIT));
        let back: Vec<Signal> = payloads.iter().flat_map(|p| unpack(p)).collect();
        assert_eq!(back.len(), 2001);
        assert_eq!(back[0], Signal::Enqueued);
        assert_eq!(back[2000], Signal::Changed("job_001999".into()));
    }

    #[tokio::test]
    async fn a_lagging_receiver_resyncs() {
        let hub = Hub::default();
        let mut rx = hub.subscribe();
        for _ in 0..5000 {
            hub.deliver(Signal::Enqueued);
        }
        assert_eq!(rx.recv().await, Some(Signal::Resync));
        assert_eq!(rx.recv().await, Some(Signal::Enqueued));
    }
}
