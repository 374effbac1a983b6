//! What the numerical checks of a morph's properties on a space report (5.1
//! to 5.3): the identities (5.1, 5.2), linearity (5.12), distributivity
//! (5.13) and compositionability (5.6, 5.7), on seeded random samples. The
//! checks themselves are `Space::check_properties` (space/properties.rs).

/// Residuals at or below this (relative to the space's scale) count as zero
/// for the `neat` verdict; linear interpolation lands around 1e-15.
pub const NEAT_TOL: f64 = 1e-9;

/// Compositionability's residual is a distance found by line minimisation,
/// which places t to [`crate::line::DEFAULT_TOL`] (1.5e-8, relative): a residual
/// below this is the search's accuracy, not the morph's.
pub const COMPOSITION_TOL: f64 = 1e-7;

/// The largest residual of each property over the samples, each divided by
/// the largest distance between two bases so that they compare across spaces.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyReport {
    /// max of d(m(A,B,0), A) and d(m(A,B,1), B).
    pub identity: f64,
    /// d(m(m(A,B,x), m(A,B,y), z), m(A,B, x + z(y - x))), eq. 5.12.
    pub linearity: f64,
    /// d(m(m(A,B,x), m(A,C,x), z), m(A, m(B,C,z), x)), eq. 5.13.
    pub distributivity: f64,
    /// With C = m(A,B,tau): how far m(A,C,s) and m(C,B,s) lie from the line
    /// (A, B), found by line minimisation (eq. 5.6, 5.7).
    pub compositionability: f64,
    /// Linearity and distributivity both hold (5.14).
    pub neat: bool,
    /// Samples tried.
    pub samples: usize,
    /// Where each residual above was largest, in the order identity,
    /// linearity, distributivity, compositionability: `None` where every
    /// sample gave exactly zero.
    pub evidence: [Option<Evidence>; 4],
}

/// How one sampled object was drawn: a base, or the synthesis at weights
/// drawn in the simplex.
#[derive(Debug, Clone, PartialEq)]
pub enum Drawn {
    Base(usize),
    Mix(Vec<f64>),
}

/// The sample where a property's residual was largest: its index, the
/// triple A, B, C and the parameters, enough to recompute it.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    pub sample: usize,
    pub objects: [Drawn; 3],
    /// identity: []; linearity: [x, y, z]; distributivity: [x, z];
    /// compositionability: [tau, s] and 0 for m(A, C, s) or 1 for m(C, B, s).
    pub parameters: Vec<f64>,
}

/// Raises `worst` to `residual` and keeps its evidence when it is larger.
pub(crate) fn record(
    worst: &mut f64,
    evidence: &mut Option<Evidence>,
    residual: f64,
    at: impl FnOnce() -> Evidence,
) {
    if residual > *worst || (residual.is_nan() && !worst.is_nan()) {
        *worst = residual;
        *evidence = Some(at());
    }
}

/// Samples and seed of the report a space keeps (`Space::properties`):
/// 24 triples cost about 1 500 morphs, a few seconds for the largest arap
/// meshes, once per space.
pub const SAMPLES: usize = 24;
pub const SEED: u64 = 0;
