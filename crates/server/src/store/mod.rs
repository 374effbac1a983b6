//! Persistence: spaces, bases and jobs in SQLite.

pub mod sqlite;

pub use sqlite::{JobRow, SpaceRow, Store};

/// f64 values as a little-endian blob (bit-exact round trip).
pub fn to_blob(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// The bytes of [`to_blob`] without a copy where the machine is
/// little-endian (as every target we build for is): registering a space of
/// hundreds of MB no longer doubles its memory on the way to the database.
pub fn blob_view(values: &[f64]) -> std::borrow::Cow<'_, [u8]> {
    if cfg!(target_endian = "little") {
        std::borrow::Cow::Borrowed(bytemuck::cast_slice(values))
    } else {
        std::borrow::Cow::Owned(to_blob(values))
    }
}

/// The inverse of [`to_blob`].
pub fn from_blob(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_blob_view_is_the_blob() {
        let v = [1.5, -0.0, f64::MIN_POSITIVE, 1e300];
        assert_eq!(super::blob_view(&v).as_ref(), super::to_blob(&v).as_slice());
        assert_eq!(super::from_blob(&super::to_blob(&v)), v);
    }
}
