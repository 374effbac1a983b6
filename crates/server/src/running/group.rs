//! Writes in groups (group commit): a caller waits for its write's commit
//! as before, but the writes that arrive while one is in flight go out
//! together in the next, as one statement and one commit. With one write
//! at a time nothing waits longer than its own statement; with many short
//! jobs, as in the queue benchmark, one commit serves many. Commits, and
//! statements, were most of a short job's cost to PostgreSQL.

use std::sync::{Arc, OnceLock};

use futures_util::future::BoxFuture;
use tokio::sync::{mpsc, oneshot};

use crate::store::{StoreError, StoreResult};

/// Writes a group: one answer per item, in order.
pub type WriteFn<I, O> =
    Arc<dyn Fn(Vec<I>) -> BoxFuture<'static, StoreResult<Vec<O>>> + Send + Sync>;

/// How a group's writer writes: at most `most` items a statement.
pub struct Writer<I, O> {
    pub most: usize,
    pub write: WriteFn<I, O>,
}

/// An item waiting for its write, and where its answer goes.
type Pending<I, O> = (I, oneshot::Sender<StoreResult<O>>);

/// Items of one kind written in groups by one writer task, one group in
/// flight at a time, started with the first item.
pub struct Group<I, O> {
    tx: OnceLock<mpsc::UnboundedSender<Pending<I, O>>>,
}

impl<I, O> Default for Group<I, O> {
    fn default() -> Self {
        Group {
            tx: OnceLock::new(),
        }
    }
}

impl<I: Send + 'static, O: Send + 'static> Group<I, O> {
    /// Writes `item` with the next group, once committed. `writer` makes
    /// the writer at the first call.
    pub async fn write(&self, item: I, writer: impl FnOnce() -> Writer<I, O>) -> StoreResult<O> {
        let tx = self.tx.get_or_init(|| {
            let (tx, rx) = mpsc::unbounded_channel();
            tokio::spawn(run(writer(), rx));
            tx
        });
        // A writer gone (its runtime shut down) is as if the database
        // were: the caller's usual recovery applies.
        let gone = || StoreError::Unavailable {
            retry_after: 1,
            cause: "the group writer has stopped".into(),
        };
        let (reply, answer) = oneshot::channel();
        tx.send((item, reply)).map_err(|_| gone())?;
        answer.await.unwrap_or_else(|_| Err(gone()))
    }
}

/// Writes what waits, at most `most` at a time, until every sender is gone.
async fn run<I, O>(writer: Writer<I, O>, mut rx: mpsc::UnboundedReceiver<Pending<I, O>>) {
    while let Some(first) = rx.recv().await {
        let mut group = vec![first];
        while group.len() < writer.most {
            match rx.try_recv() {
                Ok(p) => group.push(p),
                Err(_) => break,
            }
        }
        // A caller that gave up (its request was cut off) is not written
        // for: its client was told nothing was done.
        group.retain(|(_, reply)| !reply.is_closed());
        if group.is_empty() {
            continue;
        }
        let (items, replies): (Vec<I>, Vec<_>) = group.into_iter().unzip();
        match (writer.write)(items).await {
            Ok(answers) => {
                for (reply, answer) in replies.into_iter().zip(answers) {
                    let _ = reply.send(Ok(answer));
                }
            }
            Err(e) => {
                for reply in replies {
                    let _ = reply.send(Err(e.clone()));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// Items sent while a group is written go out together in the next;
    /// every caller gets its own answer; an error reaches every caller of
    /// its group and not the next group's.
    #[tokio::test]
    async fn items_waiting_go_out_together_and_answers_go_back_in_order() {
        let sizes = Arc::new(Mutex::new(vec![]));
        let group: Arc<Group<u32, u32>> = Arc::new(Group::default());
        let seen = sizes.clone();
        let writer = move || Writer {
            most: 4,
            write: Arc::new(move |items: Vec<u32>| {
                seen.lock().unwrap().push(items.len());
                Box::pin(async move {
                    tokio::time::sleep(std::time::Duration::from_millis(20)).await;
                    if items.contains(&13) {
                        return Err(StoreError::Internal("thirteen".into()));
                    }
                    Ok(items.iter().map(|i| i * 10).collect())
                })
            }),
        };
        let first = group.write(1, writer.clone()).await.unwrap();
        assert_eq!(first, 10);
        // Sent in order before the idle writer runs: groups of 4, 4 and 3.
        let items: Vec<u32> = (2..12).chain([13]).collect();
        let answers =
            futures_util::future::join_all(items.iter().map(|&i| group.write(i, writer.clone())))
                .await;
        for (i, answer) in items.iter().zip(answers) {
            match answer {
                Ok(a) => assert!(*i < 10 && a == i * 10, "{i}: {a}"),
                Err(e) => assert!(*i >= 10, "only the group of 13 fails, not {i}: {e}"),
            }
        }
        assert_eq!(*sizes.lock().unwrap(), [1, 4, 4, 3]);
    }

    /// A caller that gave up while its item waited is not written for.
    #[tokio::test]
    async fn an_item_whose_caller_gave_up_is_not_written() {
        let written = Arc::new(Mutex::new(vec![]));
        let group: Arc<Group<u32, ()>> = Arc::new(Group::default());
        let seen = written.clone();
        let writer = move || Writer {
            most: 8,
            write: Arc::new(move |items: Vec<u32>| {
                seen.lock().unwrap().extend(items.iter().copied());
                let n = items.len();
                Box::pin(async move {
                    tokio::time::sleep(std::time::Duration::from_millis(50)).await;
                    Ok(vec![(); n])
                })
            }),
        };
        let busy = tokio::spawn({
            let (group, writer) = (group.clone(), writer.clone());
            async move { group.write(1, writer).await }
        });
        tokio::time::sleep(std::time::Duration::from_millis(10)).await;
        let cut = tokio::time::timeout(
            std::time::Duration::from_millis(5),
            group.write(2, writer.clone()),
        )
        .await;
        assert!(cut.is_err(), "the first group is still in flight");
        busy.await.unwrap().unwrap();
        group.write(3, writer).await.unwrap();
        assert_eq!(*written.lock().unwrap(), [1, 3]);
    }
}
