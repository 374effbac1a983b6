//! Linear interpolation of the flat values, the neat morph of seed 5.4/5.36.

use super::Morph;
use crate::error::Result;
use crate::object::Shape;

/// m(A, B, t) = A + t (B - A) on the flat values: pixels for images, vertex
/// coordinates for polygons and meshes (eq. 5.36).
#[derive(Debug, Clone, Copy, Default)]
pub struct Linear;

impl Morph for Linear {
    /// A pass over both objects: about 0.5 ns a value, 50 ns a call.
    fn evaluation_seconds(&self, values: usize) -> f64 {
        5e-8 + 5e-10 * values as f64
    }

    fn name(&self) -> &'static str {
        "linear"
    }

    fn morph_into(
        &self,
        _shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        // a + t (b - a) rather than (1 - t) a + t b: it returns a exactly at
        // t = 0 and b to one rounding at t = 1, for every t in R.
        for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
        if t == 1.0 {
            out.copy_from_slice(b);
        }
        Ok(())
    }

    fn is_linear(&self) -> bool {
        true
    }
}
