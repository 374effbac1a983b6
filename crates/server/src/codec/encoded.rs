//! An encoded answer body and its media type, in memory or spooled to an
//! unlinked temporary file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::sync::Arc;

use axum::body::{Body, Bytes};
use serde_json::Value;
use tempfile::{SpooledData, SpooledTempFile};

use crate::error::{ApiError, ApiResult};

/// An answer up to this size is kept in memory; a larger one is written to
/// an unlinked file in `$TMPDIR` as it is made and streamed from there, so
/// a large answer costs disk, not memory, and its computation's slot is
/// free before the client has read it.
pub const SPOOL_MEMORY: usize = 8 << 20;

/// The write buffer in front of the spool.
const SPOOL_BUFFER: usize = 64 << 10;

/// Bytes read from a spooled file per chunk of the answer.
const STREAM_CHUNK: usize = 256 << 10;

/// Memory a spool of an answer of `text` bytes holds at most: its text up
/// to [`SPOOL_MEMORY`] (twice that for the growth of its vector, and the
/// copy when it rolls to disk) and its write buffer.
pub fn spool_bytes(text: usize) -> usize {
    2 * text.min(SPOOL_MEMORY) + SPOOL_BUFFER
}

/// An encoded body with its media type: formats are encoded on the
/// computation's thread (PNG compression, glTF and large JSON cost as much as
/// the synthesis), and only handed to the runtime as bytes or a file.
#[derive(Clone)]
pub struct Encoded {
    pub content_type: &'static str,
    body: Content,
}

#[derive(Clone)]
enum Content {
    Memory(Bytes),
    /// Read with positional reads, so clones share the file but no offset.
    Spooled {
        file: Arc<File>,
        len: u64,
    },
}

impl Encoded {
    pub fn new(content_type: &'static str, bytes: Vec<u8>) -> Encoded {
        Encoded {
            content_type,
            body: Content::Memory(bytes.into()),
        }
    }

    /// `v` as `application/json`.
    pub fn json(v: &Value) -> ApiResult<Encoded> {
        let bytes = serde_json::to_vec(v).map_err(|e| ApiError::Internal(e.to_string()))?;
        Ok(Encoded::new("application/json", bytes))
    }

    /// What `spool` holds, as `content_type`.
    pub fn spooled(content_type: &'static str, spool: Spool) -> ApiResult<Encoded> {
        let inner = spool.0.into_inner().map_err(|e| internal(e.into_error()))?;
        let body = match inner.into_inner() {
            SpooledData::InMemory(cursor) => Content::Memory(cursor.into_inner().into()),
            SpooledData::OnDisk(file) => {
                let len = file.metadata().map_err(internal)?.len();
                Content::Spooled {
                    file: Arc::new(file),
                    len,
                }
            }
        };
        Ok(Encoded { content_type, body })
    }

    /// Whether the body is on disk rather than in memory.
    pub fn is_spooled(&self) -> bool {
        matches!(self.body, Content::Spooled { .. })
    }
}

fn internal(e: std::io::Error) -> ApiError {
    ApiError::Internal(format!("spooling an answer: {e}"))
}

/// Where a large answer is written as it is made: memory up to
/// [`SPOOL_MEMORY`], an unlinked temporary file beyond.
pub struct Spool(BufWriter<SpooledTempFile>);

impl Spool {
    pub fn new() -> Spool {
        Spool(BufWriter::with_capacity(
            SPOOL_BUFFER,
            SpooledTempFile::new(SPOOL_MEMORY),
        ))
    }
}

impl Default for Spool {
    fn default() -> Self {
        Spool::new()
    }
}

impl Write for Spool {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush()
    }
}

/// The file's bytes from `offset`, one chunk, read off the runtime.
async fn chunk(file: Arc<File>, offset: u64, len: u64) -> std::io::Result<Bytes> {
    tokio::task::spawn_blocking(move || {
        use std::os::unix::fs::FileExt;
        let mut buf = vec![0; STREAM_CHUNK.min((len - offset) as usize)];
        file.read_exact_at(&mut buf, offset)?;
        Ok(Bytes::from(buf))
    })
    .await
    .map_err(std::io::Error::other)?
}

impl axum::response::IntoResponse for Encoded {
    fn into_response(self) -> axum::response::Response {
        let body = match self.body {
            Content::Memory(bytes) => Body::from(bytes),
            Content::Spooled { file, len } => {
                let chunks = futures_util::stream::try_unfold(0u64, move |offset| {
                    let file = file.clone();
                    async move {
                        if offset >= len {
                            return Ok(None);
                        }
                        let bytes = chunk(file, offset, len).await?;
                        let next = offset + bytes.len() as u64;
                        Ok::<_, std::io::Error>(Some((bytes, next)))
                    }
                });
                Body::from_stream(chunks)
            }
        };
        (
            [(axum::http::header::CONTENT_TYPE, self.content_type)],
            body,
        )
            .into_response()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    async fn body_of(e: Encoded) -> Vec<u8> {
        use axum::response::IntoResponse;
        let body = e.into_response().into_body();
        axum::body::to_bytes(body, usize::MAX)
            .await
            .expect("body")
            .to_vec()
    }

    fn spooled(n: usize) -> (Vec<u8>, Encoded) {
        let want: Vec<u8> = (0..n).map(|i| (i * 31 % 251) as u8).collect();
        let mut s = Spool::new();
        // Many small writes, as serde_json makes them.
        for piece in want.chunks(7) {
            s.write_all(piece).expect("write");
        }
        let e = Encoded::spooled("application/json", s).expect("spooled");
        (want, e)
    }

    #[tokio::test]
    async fn a_small_answer_stays_in_memory_and_a_large_one_streams_from_disk_unchanged() {
        let (want, small) = spooled(1000);
        assert!(!small.is_spooled());
        assert_eq!(body_of(small).await, want);
        // Over the limit and not a multiple of the chunk: the last chunk is short.
        let (want, large) = spooled(SPOOL_MEMORY + 3 * STREAM_CHUNK + 12_345);
        assert!(large.is_spooled());
        // A clone streams the same bytes: reads are positional.
        let again = large.clone();
        assert_eq!(body_of(large).await, want);
        assert_eq!(body_of(again).await, want);
    }
}
