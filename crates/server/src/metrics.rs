//! `GET /metrics` in the Prometheus text format (0.0.4): requests by route,
//! method and status with latency histograms, jobs by status, job
//! durations, morph evaluations and derived views. The families live in
//! `prometheus-client`; the exposition is its `prometheus_text` encoder,
//! so escaping, `_total` suffixes and bucket lines follow the format
//! without code of ours.
//!
//! The text format rather than OpenMetrics: every Prometheus and agent
//! scrapes it, and it is what `/metrics` served before the crate, so
//! dashboards and the tests' expected lines stay as they were.

use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::middleware::Next;
use axum::response::Response;
use prometheus_client::encoding::{prometheus_text, EncodeLabelSet};
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::Histogram;
use prometheus_client::registry::Registry;

use crate::store::JobStatus;

/// The `Content-Type` of the exposition.
pub const CONTENT_TYPE: &str = prometheus_text::CONTENT_TYPE;

/// Histogram bucket bounds in seconds: from a cached synthesis (about a
/// millisecond) to a long analysis.
const BUCKETS: [f64; 12] = [
    0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0,
];

fn seconds() -> Histogram {
    Histogram::new(BUCKETS)
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RequestLabels {
    route: String,
    method: String,
    status: u16,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct JobLabels {
    method: String,
    status: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct SourceLabel {
    source: &'static str,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct DerivedLabels {
    view: &'static str,
    event: &'static str,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct StatusLabel {
    status: &'static str,
}

type Seconds<L> = Family<L, Histogram, fn() -> Histogram>;

/// The service's counters; a clone is a handle to the same counters.
#[derive(Debug, Clone)]
pub struct Metrics {
    requests: Seconds<RequestLabels>,
    jobs: Seconds<JobLabels>,
    morphs: Family<SourceLabel, Counter>,
    targets: Family<SourceLabel, Counter>,
    derived: Family<DerivedLabels, Counter>,
}

impl Default for Metrics {
    fn default() -> Self {
        Metrics {
            requests: Family::new_with_constructor(seconds),
            jobs: Family::new_with_constructor(seconds),
            morphs: Family::default(),
            targets: Family::default(),
            derived: Family::default(),
        }
    }
}

/// What `/metrics` reads at the scrape rather than counts as it goes.
#[derive(Debug, Clone, Default)]
pub struct Gauges {
    /// Jobs of every tenant by status.
    pub jobs: Vec<(JobStatus, i64)>,
    /// Request-time computations running now.
    pub compute_running: usize,
    /// Derived views being computed or kept failed.
    pub derived_in_flight: usize,
}

impl Metrics {
    /// Records a finished job: its method, final status and duration.
    pub fn job(&self, method: &str, status: &str, seconds: f64) {
        let labels = JobLabels {
            method: method.to_string(),
            status: status.to_string(),
        };
        self.jobs.get_or_create(&labels).observe(seconds);
    }

    /// Adds black-box morph evaluations (`analysis` or `synthesis`).
    pub fn morphs(&self, source: &'static str, n: u64) {
        self.morphs.get_or_create(&SourceLabel { source }).inc_by(n);
    }

    /// Counts a job attempt's target by where it came from: `claim` (in the
    /// job's row), `handoff` (in memory from its submitter) or `database`
    /// (kept apart and read back).
    pub fn target(&self, source: &'static str) {
        self.targets.get_or_create(&SourceLabel { source }).inc();
    }

    /// Counts an event of a derived view's computation (`started`,
    /// `computed`, `failed`, `canceled`).
    pub fn derived(&self, view: &'static str, event: &'static str) {
        self.derived
            .get_or_create(&DerivedLabels { view, event })
            .inc();
    }

    /// The exposition of the counters and of `gauges`. The registry is
    /// built per scrape: the families are handles to the same counters, and
    /// the gauges are values read for this scrape only.
    pub fn render(&self, gauges: &Gauges) -> String {
        let mut registry = Registry::default();
        registry.register(
            "morphspace_http_request_duration_seconds",
            "HTTP requests by route, method and status",
            self.requests.clone(),
        );
        registry.register(
            "morphspace_job_duration_seconds",
            "Finished analysis jobs by method and status",
            self.jobs.clone(),
        );
        registry.register(
            "morphspace_morph_evaluations",
            "Black-box morph evaluations",
            self.morphs.clone(),
        );
        registry.register(
            "morphspace_job_targets",
            "Job attempts by where their target came from",
            self.targets.clone(),
        );
        registry.register(
            "morphspace_derived_views",
            "Computations of derived views (properties, modes) by event",
            self.derived.clone(),
        );
        let jobs = Family::<StatusLabel, Gauge>::default();
        for status in JobStatus::ALL {
            let n = gauges
                .jobs
                .iter()
                .find(|(s, _)| s == status)
                .map_or(0, |(_, n)| *n);
            jobs.get_or_create(&StatusLabel {
                status: status.as_str(),
            })
            .set(n);
        }
        registry.register("morphspace_jobs", "Jobs by status", jobs);
        let gauge = |v: usize| {
            let g = Gauge::<i64>::default();
            g.set(i64::try_from(v).unwrap_or(i64::MAX));
            g
        };
        registry.register(
            "morphspace_compute_running",
            "Request-time computations running now",
            gauge(gauges.compute_running),
        );
        registry.register(
            "morphspace_derived_views_in_flight",
            "Derived views (properties, modes) being computed or kept failed",
            gauge(gauges.derived_in_flight),
        );
        let mut out = String::new();
        prometheus_text::encode(&mut out, &registry).expect("writing to a String cannot fail");
        out
    }
}

/// Middleware on matched routes: counts and times each request.
pub async fn track(State(metrics): State<Metrics>, req: Request, next: Next) -> Response {
    let route = req.extensions().get::<MatchedPath>().cloned();
    let method = req.method().as_str().to_string();
    let start = Instant::now();
    let resp = next.run(req).await;
    let took = start.elapsed().as_secs_f64();
    let labels = RequestLabels {
        route: route
            .as_ref()
            .map_or("unmatched", MatchedPath::as_str)
            .to_string(),
        method,
        status: resp.status().as_u16(),
    };
    metrics.requests.get_or_create(&labels).observe(took);
    resp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exposition_keeps_the_names_and_labels_dashboards_read() {
        let m = Metrics::default();
        m.job("least_squares", "succeeded", 0.003);
        m.morphs("analysis", 5);
        m.morphs("analysis", 2);
        m.target("handoff");
        m.derived("modes", "computed");
        let text = m.render(&Gauges {
            jobs: vec![(JobStatus::Enqueued, 3)],
            compute_running: 1,
            derived_in_flight: 0,
        });
        for line in [
            "# TYPE morphspace_job_duration_seconds histogram\n",
            "morphspace_job_duration_seconds_bucket{method=\"least_squares\",status=\"succeeded\",le=\"0.005\"} 1\n",
            "morphspace_job_duration_seconds_bucket{method=\"least_squares\",status=\"succeeded\",le=\"0.0025\"} 0\n",
            "morphspace_job_duration_seconds_count{method=\"least_squares\",status=\"succeeded\"} 1\n",
            "morphspace_morph_evaluations_total{source=\"analysis\"} 7\n",
            "morphspace_job_targets_total{source=\"handoff\"} 1\n",
            "morphspace_derived_views_total{view=\"modes\",event=\"computed\"} 1\n",
            "morphspace_jobs{status=\"enqueued\"} 3\n",
            "morphspace_jobs{status=\"failed\"} 0\n",
            "morphspace_compute_running 1\n",
            "morphspace_derived_views_in_flight 0\n",
        ] {
            assert!(text.contains(line), "{line:?} missing from\n{text}");
        }
    }
}
