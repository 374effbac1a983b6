//! Opaque, tenant-local list cursors.
//!
//! Rows are paged by their global sequence number, but handing that number
//! out let a tenant count every other tenant's writes between two pages. A
//! cursor is instead the sequence number encrypted as one 64-bit block by
//! Blowfish (RustCrypto's `blowfish`: a keyed permutation of 64-bit
//! integers, so every cursor is 8 bytes and every 8 bytes is a position)
//! under a key of the tenant's own, derived by HKDF-SHA-256 from the
//! database's `cursor_key` with the tenant as its info. It is base64url,
//! 11 characters. The key lives in the database, so cursors survive
//! restarts; the tenant is in the key, so one tenant's cursor means nothing
//! under another's. A 64-bit block is what keeps the cursor at 11
//! characters (the spec's pattern); a 128-bit cipher or an AEAD would
//! double or triple it, and what is hidden (a position) needs no integrity:
//! a forged cursor is only another position of the tenant's own list.

use base64::Engine;
use blowfish::cipher::{BlockDecrypt, BlockEncrypt, KeyInit};
use blowfish::Blowfish;
use hkdf::Hkdf;
use sha2::Sha256;

use crate::error::{ApiError, ApiResult};

/// The database's key of cursors.
pub struct CursorKey(pub Vec<u8>);

impl CursorKey {
    /// The cursor codec of `tenant`.
    pub fn of(&self, tenant: &str) -> Cursors {
        Cursors::new(&self.0, tenant)
    }
}

/// The cursor codec of one tenant.
pub struct Cursors {
    cipher: Blowfish,
}

impl Cursors {
    /// The codec of `tenant` under the database's `key`.
    pub fn new(key: &[u8], tenant: &str) -> Cursors {
        let mut own = [0u8; 32];
        Hkdf::<Sha256>::new(Some(b"morphspace cursors"), key)
            .expand(tenant.as_bytes(), &mut own)
            .expect("32 bytes are a valid HKDF-SHA-256 length");
        Cursors {
            cipher: Blowfish::new_from_slice(&own).expect("32 bytes are a valid Blowfish key"),
        }
    }

    /// The cursor of sequence number `seq`.
    pub fn encode(&self, seq: i64) -> String {
        let mut block = (seq as u64).to_be_bytes().into();
        self.cipher.encrypt_block(&mut block);
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(block)
    }

    /// The sequence number of a cursor, or a 422 naming `field`.
    pub fn decode(&self, cursor: &str, field: &str) -> ApiResult<i64> {
        let bad = || ApiError::invalid(field, "not a cursor from this list's `next`");
        let bytes = base64::engine::general_purpose::URL_SAFE_NO_PAD
            .decode(cursor)
            .map_err(|_| bad())?;
        let bytes: [u8; 8] = bytes.try_into().map_err(|_| bad())?;
        let mut block = bytes.into();
        self.cipher.decrypt_block(&mut block);
        // Every 8-byte cursor is some position: one that no `next` ever gave
        // (beyond i64) reads as past the end, an empty page.
        let seq = u64::from_be_bytes(block.into());
        Ok(i64::try_from(seq).unwrap_or(i64::MAX))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cursors_round_trip_and_hide_their_order() {
        let key = b"0123456789abcdef0123456789abcdef";
        let c = Cursors::new(key, "t1");
        for seq in [0i64, 1, 2, 41, 1 << 40, i64::MAX] {
            let s = c.encode(seq);
            assert_eq!(s.len(), 11);
            assert_eq!(c.decode(&s, "from").unwrap(), seq);
        }
        // Consecutive numbers give unrelated cursors, and another tenant's
        // codec reads them as something else.
        assert_ne!(c.encode(1)[..4], c.encode(2)[..4]);
        let other = Cursors::new(key, "t2");
        assert_ne!(other.decode(&c.encode(5), "from").ok(), Some(5));
        assert!(c.decode("not!base64", "from").is_err());
        assert!(c.decode("AAAA", "from").is_err());
        // Any 11 characters of the spec's pattern decode.
        for s in ["00000000000", "__________w", "AAAAAAAAAAA"] {
            assert!(c.decode(s, "from").is_ok(), "{s}");
        }
    }
}
