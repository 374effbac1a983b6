//! The Job view: the JSON of a job, its progress and its result, as the
//! API serves them and the worker stores them.

use morphspace_core::{Analysis, Progress};
use serde::Serialize;
use serde_json::{json, Value};

use crate::store::{JobRecord, JobStatus};

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The Job view of a record.
pub fn job_json(job: &JobRecord) -> Value {
    json!({
        "id": job.id,
        "type": "analysis",
        "space_id": job.space_id,
        "status": job.status.as_str(),
        "method": job.method.as_str(),
        "progress": job.progress,
        "result": if job.status == JobStatus::Succeeded && job.batch_total.is_none() { job.result.clone() } else { None },
        "results": job.results,
        "error": job.error,
        "attempts": job.attempts,
        "enqueued_at": job.enqueued_at,
        "started_at": job.started_at,
        "finished_at": job.finished_at,
    })
}

/// A running job's progress snapshot.
pub fn progress_json(p: &Progress) -> Value {
    json!({
        "phase": if p.phase.is_empty() { None } else { Some(p.phase) },
        "evaluations": { "morph": p.morph_evaluations, "distance": p.distance_evaluations },
        "best_distance": finite(p.best_distance),
        "best_weights": if p.best_weights.is_empty() { None } else { Some(&p.best_weights) },
        "step": p.step,
        "temperature": finite(p.temperature),
    })
}

/// The result of a succeeded analysis, serialised straight from the
/// analysis: a batch's thousand results built as `Value` trees first took
/// four times the analyses themselves (a map and a string per key, freed
/// again); a batch prints them into one buffer (`batch::Entries`). The fields are in alphabetical order, the order a `Value`'s map
/// gives, so both forms print the same text.
#[derive(Serialize)]
pub struct ResultView<'a> {
    budget_exhausted: bool,
    coordinates: &'a [f64],
    distance: Option<f64>,
    evaluations: Evaluations,
    method: &'static str,
    method_distance: Option<f64>,
    phases: Vec<PhaseView>,
    stopped: &'static str,
    weights: &'a [f64],
}

#[derive(Serialize)]
struct Evaluations {
    distance: u64,
    morph: u64,
}

#[derive(Serialize)]
struct PhaseView {
    distance: Option<f64>,
    evaluations: Evaluations,
    name: &'static str,
    steps: u64,
}

impl<'a> ResultView<'a> {
    pub fn of(a: &'a Analysis) -> Self {
        ResultView {
            budget_exhausted: a.stopped.on_budget(),
            coordinates: &a.coordinates,
            distance: finite(a.distance),
            evaluations: Evaluations {
                distance: a.distance_evaluations,
                morph: a.morph_evaluations,
            },
            method: a.method.as_str(),
            method_distance: finite(a.method_distance),
            phases: a
                .phases
                .iter()
                .map(|p| PhaseView {
                    distance: finite(p.distance),
                    evaluations: Evaluations {
                        distance: p.distance_evaluations,
                        morph: p.morph_evaluations,
                    },
                    name: p.name,
                    steps: p.steps,
                })
                .collect(),
            stopped: a.stopped.as_str(),
            weights: &a.weights,
        }
    }
}

/// The result of a succeeded analysis.
pub fn result_json(a: &Analysis) -> Value {
    serde_json::to_value(ResultView::of(a)).expect("a result serialises")
}

#[cfg(test)]
mod tests {
    use super::*;
    use morphspace_core::distance::L2;
    use morphspace_core::morph::Linear;
    use morphspace_core::{Control, Method, Object, Space};
    use std::sync::Arc;

    /// A result prints its keys in the order its `Value` form sorts them,
    /// so a batch's entry and a job's stored result are the same text; a
    /// field added out of order, or a non-finite distance printed other
    /// than as null, fails this.
    #[test]
    fn a_result_prints_as_its_value_form() {
        let bases = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
            .into_iter()
            .map(|b| Object::vector(b.to_vec()).unwrap())
            .collect();
        let space = Space::new(bases, Arc::new(Linear), Arc::new(L2)).unwrap();
        let mut a = space
            .analyze(
                &[0.25, 0.5],
                Method::LeastSquares,
                &Default::default(),
                &Control::none(),
            )
            .unwrap();
        for distance in [0.5, f64::NAN] {
            a.distance = distance;
            a.phases[0].distance = distance;
            let direct = serde_json::to_string(&ResultView::of(&a)).unwrap();
            let value = result_json(&a);
            assert_eq!(direct, value.to_string());
            assert_eq!(value["phases"][0]["name"], "least_squares");
            assert_eq!(value["distance"].is_null(), distance.is_nan());
        }
    }
}
