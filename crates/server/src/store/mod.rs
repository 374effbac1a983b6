//! Persistence: spaces, bases and jobs in SQLite.

pub mod sqlite;

pub use sqlite::{JobRow, SpaceRow, Store};

/// f64 values as a little-endian blob (bit-exact round trip).
pub fn to_blob(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// The inverse of [`to_blob`].
pub fn from_blob(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
        .collect()
}
