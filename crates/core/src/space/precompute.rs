//! A space's registration-time precomputation and its caches: the Gram
//! factor of a linear space, the black-box M of the projection method
//! (5.5.3) built by line searches, the basis quality, and the cost estimate
//! that registration checks.

use super::Space;
use crate::control::{Control, Progress};
use crate::error::Result;
use crate::line;
use crate::quality::{
    gram_entries, LinearFactor, PrecomputeEstimate, ProjectionMatrix, Quality, LINE_EVALUATIONS,
    LINE_EVALUATIONS_L2,
};

impl Space {
    /// The cached Gram factor of a linear space (built on first use).
    pub fn linear_factor(&self) -> &LinearFactor {
        self.linear
            .get_or_init(|| LinearFactor::from_gram(self.dimension(), &gram_entries(self.bases())))
    }

    /// The bases as 16-bit levels when every value of every base is one
    /// exactly (a PNG's samples, k / 65535), built on first use; see
    /// [`crate::levels`].
    pub fn linear_levels(&self) -> Option<&crate::levels::Levels> {
        self.levels
            .get_or_init(|| crate::levels::Levels::of(self.bases()))
            .as_ref()
    }

    /// Installs a Gram matrix stored with the space, so that a restarted
    /// service does not recompute it. Ignored if one is already cached.
    pub fn restore_gram(&self, entries: &[f64]) {
        let _ = self
            .linear
            .set(LinearFactor::from_gram(self.dimension(), entries));
    }

    /// The cached M of the projection method, built by black-box line
    /// searches (5.5.3) on first use.
    pub fn projection_matrix(&self, control: &Control) -> Result<&ProjectionMatrix> {
        if let Some(p) = self.projection.get() {
            return Ok(p);
        }
        let p = self.build_projection_matrix(control)?;
        Ok(self.projection.get_or_init(|| p))
    }

    /// Installs a stored M (row-major), found by line searches.
    pub fn restore_projection_matrix(&self, entries: &[f64], evaluations: u64) {
        let _ = self.projection.set(ProjectionMatrix::from_entries(
            self.dimension(),
            entries,
            false,
            evaluations,
        ));
    }

    /// The cached M if it has been built or restored.
    pub fn cached_projection_matrix(&self) -> Option<&ProjectionMatrix> {
        self.projection.get()
    }

    /// What registering this space will cost: the morph evaluations its
    /// quality needs and an estimate of the seconds they take, from the
    /// morph's own cost model.
    ///
    /// A linear l2 space needs only its Gram matrix: d(d + 1) / 2 inner
    /// products of the base differences, at about 1 ns a value. Any other
    /// space builds M by d (d - 1) line searches (the diagonal is 1 by 5.2),
    /// each of about [`LINE_EVALUATIONS_L2`] evaluations under l2 (the search
    /// minimises d^2, nearly a parabola) or [`LINE_EVALUATIONS`] otherwise,
    /// counts measured on arap, intrinsic and linear spaces.
    pub fn precompute_estimate(&self) -> PrecomputeEstimate {
        let d = self.dimension() as f64;
        let values = self.shape().len();
        if self.is_linear() && self.distance().is_l2() {
            return PrecomputeEstimate {
                evaluations: 0.0,
                seconds: d * (d + 1.0) / 2.0 * values as f64 * 1e-9,
            };
        }
        let per_search = if self.distance().is_l2() {
            LINE_EVALUATIONS_L2
        } else {
            LINE_EVALUATIONS
        };
        let evaluations = d * (d - 1.0) * per_search;
        // Each evaluation is a morph and a distance (a pass over the values).
        let each = self.morph().evaluation_seconds(values) + 1e-9 * values as f64;
        PrecomputeEstimate {
            evaluations,
            seconds: evaluations * each,
        }
    }

    /// Basis quality (5.5.3). For a linear morph with l2 it comes from the
    /// closed-form M (exact); otherwise from the black-box M, which it builds.
    pub fn quality(&self, control: &Control) -> Result<Quality> {
        if self.is_linear() && self.distance().is_l2() {
            let f = self.linear_factor();
            let d = self.dimension();
            Ok(
                ProjectionMatrix::from_entries(d, &f.projection_entries(), true, 0)
                    .quality()
                    .clone(),
            )
        } else {
            Ok(self.projection_matrix(control)?.quality().clone())
        }
    }

    fn build_projection_matrix(&self, control: &Control) -> Result<ProjectionMatrix> {
        let d = self.dimension();
        let mut entries = vec![0.0; d * d];
        let mut progress = Progress::default();
        let mut scratch = vec![0.0; self.shape().len()];
        for i in 0..d {
            if self.axis_is_degenerate(i + 1) {
                continue;
            }
            for j in 0..d {
                entries[i * d + j] = if i == j {
                    // w(B0, Bi, Bi) = 1 by eq. 5.2 for an injective morph.
                    1.0
                } else {
                    self.project_onto_axis(
                        i + 1,
                        self.base(j + 1),
                        &mut scratch,
                        &mut progress,
                        control,
                    )?
                };
            }
        }
        Ok(ProjectionMatrix::from_entries(
            d,
            &entries,
            false,
            progress.morph_evaluations,
        ))
    }

    /// True when B_axis and B0 coincide under the distance, so that the axis
    /// (B0, B_axis) is a single point.
    pub(crate) fn axis_is_degenerate(&self, axis: usize) -> bool {
        self.distance().distance(self.base(0), self.base(axis)) == 0.0
    }

    /// w(B0, B_axis, target): the parameter of the point on the morph line
    /// (B0, B_axis) closest to `target`, minima outside [0, 1] included.
    pub(crate) fn project_onto_axis(
        &self,
        axis: usize,
        target: &[f64],
        scratch: &mut [f64],
        progress: &mut Progress,
        control: &Control,
    ) -> Result<f64> {
        let (b0, bi) = (self.base(0), self.base(axis));
        // Minimising d^2 instead of d: same argmin, and for l2 along a linear
        // morph it is an exact parabola, which Brent's parabolic step hits.
        let m = line::minimize(
            |t| {
                self.morph().morph_into(self.shape(), b0, bi, t, scratch)?;
                let dist = self.distance().distance(scratch, target);
                progress.morph_evaluations += 1;
                progress.distance_evaluations += 1;
                control.poll(progress)?;
                Ok(dist * dist)
            },
            line::DEFAULT_TOL,
        )?;
        Ok(m.t)
    }
}

impl Space {
    /// The principal modes of the bases, computed on the first call and
    /// cached: the thin SVD of the centred d x n matrix of bases. Modes whose
    /// singular value is below n d eps of the largest are dropped as
    /// rounding (at most n - 1 remain).
    pub fn modes(&self) -> &crate::modes::Modes {
        self.modes
            .get_or_init(|| crate::modes::principal_modes(self.bases()))
    }

    /// Whether the modes are kept already (a read costs nothing).
    pub fn modes_ready(&self) -> bool {
        self.modes.get().is_some()
    }
}
