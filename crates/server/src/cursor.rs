//! Opaque, tenant-local list cursors.
//!
//! Rows are paged by their global sequence number, but handing that number
//! out let a tenant count every other tenant's writes between two pages. A
//! cursor is instead the sequence number under a keyed pseudo-random
//! permutation of 64-bit integers: a four-round Feistel network whose round
//! function is SHA-256 of the database's `cursor_key`, the tenant and the
//! round (Luby-Rackoff: four rounds of a pseudo-random function make a
//! strong pseudo-random permutation). It is base64url, 11 characters. The
//! key lives in the database, so cursors survive restarts; the tenant is in
//! the key, so one tenant's cursor means nothing under another's.

use base64::Engine;
use sha2::{Digest, Sha256};

use crate::error::{ApiError, ApiResult};

/// The database's key of cursors.
pub struct CursorKey(pub Vec<u8>);

impl CursorKey {
    /// The cursor codec of `tenant`.
    pub fn of<'a>(&'a self, tenant: &'a str) -> Cursors<'a> {
        Cursors {
            key: &self.0,
            tenant,
        }
    }
}

/// The cursor codec of one tenant.
pub struct Cursors<'a> {
    pub key: &'a [u8],
    pub tenant: &'a str,
}

const ROUNDS: u8 = 4;

impl Cursors<'_> {
    fn round(&self, r: u8, half: u32) -> u32 {
        let mut h = Sha256::new();
        h.update(self.key);
        h.update(self.tenant.as_bytes());
        h.update([0, r]);
        h.update(half.to_le_bytes());
        let d = h.finalize();
        u32::from_le_bytes([d[0], d[1], d[2], d[3]])
    }

    /// The cursor of sequence number `seq`.
    pub fn encode(&self, seq: i64) -> String {
        let x = seq as u64;
        let (mut l, mut r) = ((x >> 32) as u32, x as u32);
        for k in 0..ROUNDS {
            (l, r) = (r, l ^ self.round(k, r));
        }
        let out = ((l as u64) << 32) | r as u64;
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(out.to_be_bytes())
    }

    /// The sequence number of a cursor, or a 422 naming `field`.
    pub fn decode(&self, cursor: &str, field: &str) -> ApiResult<i64> {
        let bad = || ApiError::invalid(field, "not a cursor from this list's `next`");
        let bytes = base64::engine::general_purpose::URL_SAFE_NO_PAD
            .decode(cursor)
            .map_err(|_| bad())?;
        let bytes: [u8; 8] = bytes.try_into().map_err(|_| bad())?;
        let y = u64::from_be_bytes(bytes);
        let (mut l, mut r) = ((y >> 32) as u32, y as u32);
        for k in (0..ROUNDS).rev() {
            (l, r) = (r ^ self.round(k, l), l);
        }
        // Every 8-byte cursor is some position: one that no `next` ever gave
        // (beyond i64) reads as past the end, an empty page.
        let seq = ((l as u64) << 32) | r as u64;
        Ok(i64::try_from(seq).unwrap_or(i64::MAX))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cursors_round_trip_and_hide_their_order() {
        let c = Cursors {
            key: b"0123456789abcdef0123456789abcdef",
            tenant: "t1",
        };
        for seq in [0i64, 1, 2, 41, 1 << 40, i64::MAX] {
            let s = c.encode(seq);
            assert_eq!(s.len(), 11);
            assert_eq!(c.decode(&s, "from").unwrap(), seq);
        }
        // Consecutive numbers give unrelated cursors, and another tenant's
        // codec reads them as something else.
        assert_ne!(c.encode(1)[..4], c.encode(2)[..4]);
        let other = Cursors {
            key: c.key,
            tenant: "t2",
        };
        assert_ne!(other.decode(&c.encode(5), "from").ok(), Some(5));
        assert!(c.decode("not!base64", "from").is_err());
        assert!(c.decode("AAAA", "from").is_err());
        // Any 11 characters of the spec's pattern decode.
        for s in ["00000000000", "__________w", "AAAAAAAAAAA"] {
            assert!(c.decode(s, "from").is_ok(), "{s}");
        }
    }
}
