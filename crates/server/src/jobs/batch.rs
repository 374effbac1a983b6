//! Batch analysis: the entries of many objects, each the result its own
//! analysis would give (bit for bit) or the problem+json of its failure in
//! place, so one failing object never fails the batch.

use std::ops::Range;

use morphspace_core::analysis::Options;
use morphspace_core::{Control, CoreError, Method, Progress, Space};
use serde_json::{json, Value};

use super::view::result_json;
use crate::problem::{core_problem, Problem};

/// Evaluations a run of entries took, summed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    pub morph: u64,
    pub distance: u64,
}

impl Tally {
    pub fn add(&mut self, other: Tally) {
        self.morph += other.morph;
        self.distance += other.distance;
    }
}

/// A problem as an entry.
pub fn problem_entry(p: &Problem) -> Value {
    serde_json::to_value(p).expect("a problem serialises")
}

/// The entries of objects `range` of a batch: `values` holds every
/// object's flat values one after another (`d` each), and `invalid` the
/// objects refused at submission, by index, in order. Fails only when
/// `control` cancels: a failing object fails its own entry.
pub fn entries(
    space: &Space,
    values: &[f64],
    invalid: &[(usize, Problem)],
    range: Range<usize>,
    method: Method,
    options: &Options,
    control: &Control,
) -> Result<(Vec<Value>, Tally), CoreError> {
    let d = space.shape().len();
    let mut out = Vec::with_capacity(range.len());
    let mut tally = Tally::default();
    for i in range {
        if let Ok(k) = invalid.binary_search_by_key(&i, |(j, _)| *j) {
            out.push(problem_entry(&invalid[k].1));
            continue;
        }
        if control.is_canceled() {
            return Err(CoreError::Canceled);
        }
        // As a single job reads it (see `Space::target_levels`).
        let t = &values[i * d..(i + 1) * d];
        let levels = space.target_levels(method, t);
        match space.analyze_with_levels(t, levels.as_ref(), method, options, control) {
            Ok(a) => {
                tally.add(Tally {
                    morph: a.morph_evaluations,
                    distance: a.distance_evaluations,
                });
                out.push(result_json(&a));
            }
            Err(CoreError::Canceled) => return Err(CoreError::Canceled),
            Err(e) => out.push(problem_entry(&core_problem(&e))),
        }
    }
    Ok((out, tally))
}

/// A batch job's progress: the job view's progress (phase `batch`, no best
/// point, the step the entries done) with the entries done of the total,
/// and the evaluations the entries of this attempt took.
pub fn progress_json(done: usize, total: usize, tally: Tally) -> Value {
    let mut p = super::view::progress_json(&Progress {
        phase: "batch",
        morph_evaluations: tally.morph,
        distance_evaluations: tally.distance,
        step: done as u64,
        ..Progress::default()
    });
    p["done"] = json!(done);
    p["total"] = json!(total);
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_batch_progress_is_the_job_progress_with_its_counts() {
        let p = progress_json(
            3,
            10,
            Tally {
                morph: 7,
                distance: 9,
            },
        );
        assert_eq!(
            p,
            json!({
                "phase": "batch",
                "evaluations": { "morph": 7, "distance": 9 },
                "best_distance": null,
                "best_weights": null,
                "step": 3,
                "temperature": null,
                "done": 3,
                "total": 10,
            })
        );
    }
}
