//! morphspace-core: spaces of shapes from morphing (Alexa, chapter 5).
//!
//! n base objects and a two-object morph m(A, B, t), used as a black box,
//! span a space whose objects are built from barycentric weights (synthesis,
//! eq. 5.31) and whose weights are found for a given object (analysis, 5.5).
//! No HTTP, SQL or async runtime lives here.

#![forbid(unsafe_code)]

pub mod algebra;
pub mod align;
pub mod analysis;
pub mod control;
pub mod curve;
pub mod distance;
pub mod error;
mod kernels;
pub mod levels;
pub mod line;
pub mod modes;
pub mod morph;
pub mod names;
pub mod object;
pub mod properties;
pub mod quality;
pub mod space;
pub mod synthesis;

pub use analysis::{Analysis, Method};
pub use control::{Control, Progress};
pub use distance::Distance;
pub use error::{CoreError, Result};
pub use modes::Modes;
pub use morph::Morph;
pub use object::{Kind, Object, Shape};
pub use properties::PropertyReport;
pub use quality::{LinearFactor, ProjectionMatrix, Quality};
pub use space::Space;
pub use synthesis::Synthesized;
