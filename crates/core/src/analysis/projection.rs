//! The seed's analysis in linear spaces (5.5.3): project the target onto each
//! axis (B0, Bi) by line minimisation, then solve M x = a (eq. 5.32) with the
//! pseudo-inverse of the cached M.

use super::{Analysis, Method, PhaseReport, Solver, Stop};
use crate::control::{Control, Progress};
use crate::error::Result;
use crate::space::{weights_from_coordinates, Space};

/// The solver; it has no settings.
#[derive(Debug, Clone, Copy, Default)]
pub struct Projection;

impl Solver for Projection {
    /// Analysis by axis projection and M+ (5.5.3), using the morph and the
    /// distance only as black boxes. M is built once per space and cached.
    fn method(&self) -> Method {
        Method::Projection
    }

    fn solve(&self, space: &Space, target: &[f64], control: &Control) -> Result<Analysis> {
        let pm = space.projection_matrix(control)?;
        let d = space.dimension();
        let mut progress = Progress::default();
        let mut scratch = vec![0.0; space.shape().len()];
        let mut a = vec![0.0; d];
        for (i, ai) in a.iter_mut().enumerate() {
            progress.step = i as u64;
            if !pm.is_degenerate(i) {
                *ai =
                    space.project_onto_axis(i + 1, target, &mut scratch, &mut progress, control)?;
            }
        }
        let coordinates = pm.solve(&a);
        let weights = weights_from_coordinates(&coordinates);
        let synth = space.synthesize_chain(&weights)?;
        let distance = space.distance().distance(&synth.values, target);
        Ok(Analysis {
            method: Method::Projection,
            weights,
            coordinates,
            distance,
            method_distance: distance,
            phases: vec![PhaseReport {
                name: "projection",
                morph_evaluations: progress.morph_evaluations + synth.morph_calls,
                distance_evaluations: progress.distance_evaluations + 1,
                distance,
                steps: space.dimension() as u64,
            }],
            stopped: Stop::Converged,
            morph_evaluations: progress.morph_evaluations + synth.morph_calls,
            distance_evaluations: progress.distance_evaluations + 1,
        })
    }
}
