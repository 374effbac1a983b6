//! Numerical checks of a morph's properties on a space (5.1 to 5.3): the
//! identities (5.1, 5.2), linearity (5.12), distributivity (5.13) and
//! compositionability (5.6, 5.7), on seeded random samples.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::line;
use crate::space::Space;

/// Residuals at or below this (relative to the space's scale) count as zero
/// for the `neat` verdict; linear interpolation lands around 1e-15.
pub const NEAT_TOL: f64 = 1e-9;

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
}

impl Space {
    /// Tests the space's morph on `samples` random triples (bases and random
    /// in-between objects) with parameters drawn from [-0.5, 1.5], seeded.
    pub fn check_properties(&self, samples: usize, seed: u64) -> Result<PropertyReport> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = self.base_count();
        let mut scale = 0.0f64;
        for i in 0..n {
            for j in i + 1..n {
                scale = scale.max(self.distance().distance(self.base(i), self.base(j)));
            }
        }
        let scale = if scale > 0.0 { scale } else { 1.0 };
        let d = |a: &[f64], b: &[f64]| self.distance().distance(a, b) / scale;
        let m = |a: &[f64], b: &[f64], t: f64| self.morph().morph(self.shape(), a, b, t);
        let mut r = PropertyReport {
            identity: 0.0,
            linearity: 0.0,
            distributivity: 0.0,
            compositionability: 0.0,
            neat: false,
            samples,
        };
        for s in 0..samples {
            let [a, b, c] = [0, 1, 2].map(|_| self.sample_object(&mut rng, s % 2 == 1));
            let (a, b, c) = (a?, b?, c?);
            let x: f64 = rng.gen_range(-0.5..1.5);
            let y: f64 = rng.gen_range(-0.5..1.5);
            let z: f64 = rng.gen_range(-0.5..1.5);
            r.identity = r
                .identity
                .max(d(&m(&a, &b, 0.0)?, &a))
                .max(d(&m(&a, &b, 1.0)?, &b));
            let lhs = m(&m(&a, &b, x)?, &m(&a, &b, y)?, z)?;
            r.linearity = r.linearity.max(d(&lhs, &m(&a, &b, x + z * (y - x))?));
            let lhs = m(&m(&a, &b, x)?, &m(&a, &c, x)?, z)?;
            r.distributivity = r.distributivity.max(d(&lhs, &m(&a, &m(&b, &c, z)?, x)?));
            let tau: f64 = rng.gen_range(0.1..0.9);
            let sp: f64 = rng.gen_range(0.0..1.0);
            let cm = m(&a, &b, tau)?;
            for probe in [m(&a, &cm, sp)?, m(&cm, &b, sp)?] {
                let fit = line::minimize(
                    |t| {
                        let p = m(&a, &b, t)?;
                        Ok(d(&p, &probe))
                    },
                    line::DEFAULT_TOL,
                )?;
                r.compositionability = r.compositionability.max(fit.value);
            }
        }
        r.neat = r.linearity <= NEAT_TOL && r.distributivity <= NEAT_TOL;
        Ok(r)
    }

    /// A base, or (when `mixed`) the synthesis at random weights in the simplex.
    fn sample_object(&self, rng: &mut ChaCha8Rng, mixed: bool) -> Result<Vec<f64>> {
        let n = self.base_count();
        if !mixed {
            return Ok(self.base(rng.gen_range(0..n)).to_vec());
        }
        let raw: Vec<f64> = (0..n).map(|_| rng.gen_range(0.05..1.0)).collect();
        let sum: f64 = raw.iter().sum();
        let w: Vec<f64> = raw.iter().map(|x| x / sum).collect();
        Ok(self.synthesize_chain(&w)?.values)
    }
}
