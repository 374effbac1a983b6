//! The space as a vector space with B0 as zero (5.4): scalar multiple (eq. 5.15)
//! and addition (eq. 5.16), both built from the black-box morph.

use crate::error::Result;
use crate::space::Space;

impl Space {
    /// Scalar multiple, eq. 5.15: lambda A = m(0, A, lambda), with 0 = B0.
    pub fn scale(&self, lambda: f64, a: &[f64]) -> Result<Vec<f64>> {
        self.morph().morph(self.shape(), self.base(0), a, lambda)
    }

    /// Addition, eq. 5.16: A + B = m(0, m(A, B, 1/2), 2), with 0 = B0.
    pub fn add(&self, a: &[f64], b: &[f64]) -> Result<Vec<f64>> {
        let mid = self.morph().morph(self.shape(), a, b, 0.5)?;
        self.morph().morph(self.shape(), self.base(0), &mid, 2.0)
    }
}
