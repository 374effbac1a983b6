//! Objects in and out of the API: JSON by kind, PNG, OBJ and SVG.

pub mod gltf;
pub mod json;
pub mod obj;
pub mod ply;
pub mod png;
pub mod svg;
