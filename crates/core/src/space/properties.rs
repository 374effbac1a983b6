//! The property checks of a space's morph (see `crate::properties` for what
//! they report), and the report a space keeps.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Space;
use crate::control::{Control, Progress};
use crate::error::Result;
use crate::line;
use crate::properties::{record, Drawn, Evidence, PropertyReport, NEAT_TOL, SAMPLES, SEED};

impl Space {
    /// [`Space::check_properties`] with [`SAMPLES`] and [`SEED`], computed
    /// on the first call and kept: a space never changes.
    pub fn properties(&self) -> Result<&PropertyReport> {
        self.properties_with(&Control::none())
    }

    /// [`Space::properties`], stopping with `Canceled` at the first morph
    /// after `control` is canceled; nothing is kept then.
    pub fn properties_with(&self, control: &Control) -> Result<&PropertyReport> {
        if let Some(r) = self.properties.get() {
            return Ok(r);
        }
        let r = self.check_properties_with(SAMPLES, SEED, control)?;
        Ok(self.properties.get_or_init(|| r))
    }

    /// Whether the property report is kept already (a read costs nothing).
    pub fn properties_ready(&self) -> bool {
        self.properties.get().is_some()
    }

    /// Tests the space's morph on `samples` random triples (bases and random
    /// in-between objects) with parameters drawn from [-0.5, 1.5], seeded.
    pub fn check_properties(&self, samples: usize, seed: u64) -> Result<PropertyReport> {
        self.check_properties_with(samples, seed, &Control::none())
    }

    /// [`Space::check_properties`], polling `control` before each morph.
    pub fn check_properties_with(
        &self,
        samples: usize,
        seed: u64,
        control: &Control,
    ) -> Result<PropertyReport> {
        let idle = Progress::default();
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
        let m = |a: &[f64], b: &[f64], t: f64| {
            control.poll(&idle)?;
            self.morph().morph(self.shape(), a, b, t)
        };
        let mut r = PropertyReport {
            identity: 0.0,
            linearity: 0.0,
            distributivity: 0.0,
            compositionability: 0.0,
            neat: false,
            samples,
            evidence: [None, None, None, None],
        };
        for s in 0..samples {
            let [a, b, c] = [0, 1, 2].map(|_| self.sample_object(&mut rng, s % 2 == 1));
            let ((a, da), (b, db), (c, dc)) = (a?, b?, c?);
            let drawn = [da, db, dc];
            let at = |parameters: Vec<f64>| {
                let objects = drawn.clone();
                move || Evidence {
                    sample: s,
                    objects,
                    parameters,
                }
            };
            let x: f64 = rng.gen_range(-0.5..1.5);
            let y: f64 = rng.gen_range(-0.5..1.5);
            let z: f64 = rng.gen_range(-0.5..1.5);
            let identity = d(&m(&a, &b, 0.0)?, &a).max(d(&m(&a, &b, 1.0)?, &b));
            let [e_id, e_lin, e_dist, e_comp] = &mut r.evidence;
            record(&mut r.identity, e_id, identity, at(vec![]));
            let lhs = m(&m(&a, &b, x)?, &m(&a, &b, y)?, z)?;
            let linearity = d(&lhs, &m(&a, &b, x + z * (y - x))?);
            record(&mut r.linearity, e_lin, linearity, at(vec![x, y, z]));
            let lhs = m(&m(&a, &b, x)?, &m(&a, &c, x)?, z)?;
            let distributivity = d(&lhs, &m(&a, &m(&b, &c, z)?, x)?);
            record(
                &mut r.distributivity,
                e_dist,
                distributivity,
                at(vec![x, z]),
            );
            let tau: f64 = rng.gen_range(0.1..0.9);
            let sp: f64 = rng.gen_range(0.0..1.0);
            let cm = m(&a, &b, tau)?;
            for (side, probe) in [m(&a, &cm, sp)?, m(&cm, &b, sp)?].into_iter().enumerate() {
                let fit = line::minimize(
                    |t| {
                        let p = m(&a, &b, t)?;
                        Ok(d(&p, &probe))
                    },
                    line::DEFAULT_TOL,
                )?;
                record(
                    &mut r.compositionability,
                    e_comp,
                    fit.value,
                    at(vec![tau, sp, side as f64]),
                );
            }
        }
        r.neat = r.linearity <= NEAT_TOL && r.distributivity <= NEAT_TOL;
        Ok(r)
    }

    /// A base, or (when `mixed`) the synthesis at random weights in the
    /// simplex, and how it was drawn.
    fn sample_object(&self, rng: &mut ChaCha8Rng, mixed: bool) -> Result<(Vec<f64>, Drawn)> {
        let n = self.base_count();
        if !mixed {
            let i = rng.gen_range(0..n);
            return Ok((self.base(i).to_vec(), Drawn::Base(i)));
        }
        let raw: Vec<f64> = (0..n).map(|_| rng.gen_range(0.05..1.0)).collect();
        let sum: f64 = raw.iter().sum();
        let w: Vec<f64> = raw.iter().map(|x| x / sum).collect();
        Ok((self.synthesize_chain(&w)?.values, Drawn::Mix(w)))
    }
}
