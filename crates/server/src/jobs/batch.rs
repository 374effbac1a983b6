//! Batch analysis: the entries of many objects, each the result its own
//! analysis would give (bit for bit) or the problem+json of its failure in
//! place, so one failing object never fails the batch.

use std::ops::Range;

use morphspace_core::analysis::Options;
use morphspace_core::{Control, CoreError, Method, Progress, Space};
use serde::Serialize;
use serde_json::{json, Value};

use super::view::ResultView;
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

/// Bytes of one entry's text, about (a result of 10 weights is 700).
const ENTRY_BYTES: usize = 768;

/// A run of a batch's entries as the text of one JSON array, each printed
/// as its analysis ends. Entries are only ever written out, into an answer
/// or a stored chunk, never looked into; printing them into one buffer
/// takes a fraction of what a `Value` per entry took to build, print and
/// free (a thousand digits' answer: 2.3 ms of printing against 9 ms).
pub struct Entries {
    text: Vec<u8>,
    len: usize,
}

impl Entries {
    fn with_capacity(n: usize) -> Self {
        let mut text = Vec::with_capacity(n.saturating_mul(ENTRY_BYTES).min(1 << 24) + 2);
        text.push(b'[');
        Entries { text, len: 0 }
    }

    fn push<T: Serialize>(&mut self, entry: &T) {
        if self.len > 0 {
            self.text.push(b',');
        }
        serde_json::to_writer(&mut self.text, entry).expect("an entry serialises");
        self.len += 1;
    }

    fn push_problem(&mut self, p: &Problem) {
        self.push(p)
    }

    /// How many entries.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The array's text.
    pub fn into_json(mut self) -> String {
        self.text.push(b']');
        String::from_utf8(self.text).expect("serde_json prints UTF-8")
    }

    /// The JSON object `{"<key>": <the array>}`, in the entries' own buffer.
    pub fn into_object(mut self, key: &str) -> Vec<u8> {
        let head = serde_json::to_vec(key).expect("a key serialises");
        self.text
            .splice(0..0, [b'{'].into_iter().chain(head).chain([b':']));
        self.text.extend_from_slice(b"]}");
        self.text
    }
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
) -> Result<(Entries, Tally), CoreError> {
    let d = space.shape().len();
    let mut out = Entries::with_capacity(range.len());
    let mut tally = Tally::default();
    for i in range {
        if let Ok(k) = invalid.binary_search_by_key(&i, |(j, _)| *j) {
            out.push_problem(&invalid[k].1);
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
                out.push(&ResultView::of(&a));
            }
            Err(CoreError::Canceled) => return Err(CoreError::Canceled),
            Err(e) => out.push_problem(&core_problem(&e)),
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
    use crate::error::ErrorCode;
    use crate::jobs::view::result_json;
    use crate::problem::Problem;
    use morphspace_core::distance::L2;
    use morphspace_core::morph::Linear;
    use morphspace_core::Object;
    use std::sync::Arc;

    fn plane() -> Space {
        let bases = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
            .into_iter()
            .map(|b| Object::vector(b.to_vec()).unwrap())
            .collect();
        Space::new(bases, Arc::new(Linear), Arc::new(L2)).unwrap()
    }

    /// The entries' text is what a `Value` per entry would print: each
    /// result as its single analysis's view, each problem in its place.
    #[test]
    fn entries_print_each_result_and_problem_in_place() {
        let space = plane();
        let values = [0.2, 0.3, 0.5, 0.0, 0.0, 0.0, -1.0, 2.0, 0.25];
        let refused = Problem::new(ErrorCode::InvalidBody, "refused", Some("objects[1]".into()));
        let invalid = vec![(1, refused.clone())];
        let (method, options, control) =
            (Method::LeastSquares, Options::default(), Control::none());
        let (all, tally) =
            entries(&space, &values, &invalid, 0..3, method, &options, &control).unwrap();
        assert_eq!((all.len(), tally.distance), (3, 2));
        let one = |i: usize| {
            let t = &values[i * 3..i * 3 + 3];
            result_json(&space.analyze(t, method, &options, &control).unwrap())
        };
        let want = json!([one(0), serde_json::to_value(&refused).unwrap(), one(2)]);
        let text = all.into_json();
        assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), want);

        let (some, _) =
            entries(&space, &values, &invalid, 2..3, method, &options, &control).unwrap();
        let object: Value = serde_json::from_slice(&some.into_object("results")).unwrap();
        assert_eq!(object, json!({ "results": [one(2)] }));
        let (none, _) =
            entries(&space, &values, &invalid, 3..3, method, &options, &control).unwrap();
        assert!(none.is_empty());
        assert_eq!(none.into_object("results"), br#"{"results":[]}"#);
    }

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
