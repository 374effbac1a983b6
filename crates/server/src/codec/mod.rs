//! Objects in and out of the API: JSON by kind, PNG, OBJ and SVG.

pub mod encoded;
pub mod gltf;
pub mod json;
pub mod obj;
pub mod options;
pub mod ply;
pub mod png;
pub mod svg;

/// Why a file decoder refused its input.
#[derive(Debug, PartialEq)]
pub enum DecodeError {
    /// The file declares, or holds, this many values: more than allowed.
    TooLarge(usize),
    /// The file is not readable; the reason.
    Invalid(String),
}

impl From<String> for DecodeError {
    fn from(r: String) -> Self {
        DecodeError::Invalid(r)
    }
}

impl From<&str> for DecodeError {
    fn from(r: &str) -> Self {
        DecodeError::Invalid(r.to_string())
    }
}
pub mod wire;
