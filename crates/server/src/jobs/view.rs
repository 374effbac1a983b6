//! The Job view: the JSON of a job, its progress and its result, as the
//! API serves them and the worker stores them.

use morphspace_core::{Analysis, Progress};
use serde::Serialize;
use serde_json::value::RawValue;
use serde_json::{json, Value};

use crate::problem::Problem;
use crate::store::{JobRecord, JobStatus};

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The Job view of a record, serialised as it stands: a batch job's
/// results are the text its chunks were stored as (10 000 entries are 7
/// MB), which a `Value` would parse into a tree ten times that size and
/// print again. The fields are in the order a `Value`'s map sorts them.
#[derive(Serialize)]
pub struct JobView<'a> {
    attempts: i64,
    enqueued_at: &'a str,
    error: Option<&'a Problem>,
    finished_at: Option<&'a str>,
    id: &'a str,
    method: &'static str,
    progress: Option<&'a Value>,
    result: Option<&'a Value>,
    results: Option<&'a [Box<RawValue>]>,
    space_id: &'a str,
    started_at: Option<&'a str>,
    status: &'static str,
    #[serde(rename = "type")]
    kind: &'static str,
}

impl<'a> JobView<'a> {
    pub fn of(job: &'a JobRecord) -> Self {
        let single = job.status == JobStatus::Succeeded && job.batch_total.is_none();
        JobView {
            attempts: job.attempts,
            enqueued_at: &job.enqueued_at,
            error: job.error.as_ref(),
            finished_at: job.finished_at.as_deref(),
            id: &job.id,
            method: job.method.as_str(),
            progress: job.progress.as_ref(),
            result: job.result.as_ref().filter(|_| single),
            results: job.results.as_deref(),
            space_id: &job.space_id,
            started_at: job.started_at.as_deref(),
            status: job.status.as_str(),
            kind: "analysis",
        }
    }
}

/// The Job view of a record as a value, for a view to add to.
pub fn job_json(job: &JobRecord) -> Value {
    serde_json::to_value(JobView::of(job)).expect("a job view serialises")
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

    /// A job view prints the job as its `Value` form does, a batch's
    /// results verbatim, and a single job's result only once it succeeded.
    #[test]
    fn a_job_view_prints_its_value_form_and_results_verbatim() {
        let entry = r#"{"coordinates":[0.1],"weights":[0.9,0.1]}"#;
        let mut job = JobRecord {
            seq: 1,
            id: "j".into(),
            space_id: "s".into(),
            tenant: "t".into(),
            status: JobStatus::Failed,
            method: Method::LeastSquares,
            progress: Some(json!({"step": 3})),
            result: Some(json!({"weights": [1.0]})),
            error: Some(Problem::new(
                crate::error::ErrorCode::InvalidBody,
                "why",
                Some("object".into()),
            )),
            batch_total: Some(2),
            results: Some(vec![RawValue::from_string(entry.into()).unwrap(); 2]),
            attempts: 1,
            enqueued_at: "2026-12-21T00:00:00Z".into(),
            started_at: None,
            finished_at: Some("2026-12-21T00:00:01Z".into()),
        };
        let text = serde_json::to_string(&JobView::of(&job)).unwrap();
        assert!(
            text.contains(&format!(r#""results":[{entry},{entry}]"#)),
            "{text}"
        );
        let parsed: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(parsed, job_json(&job));
        assert_eq!(parsed["type"], "analysis");
        assert_eq!(parsed["error"]["field"], "object");
        assert_eq!(
            parsed["result"],
            Value::Null,
            "a failed job shows no result"
        );
        job.status = JobStatus::Succeeded;
        assert_eq!(job_json(&job)["result"], Value::Null, "nor does a batch");
        job.batch_total = None;
        assert_eq!(job_json(&job)["result"], json!({"weights": [1.0]}));
    }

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
