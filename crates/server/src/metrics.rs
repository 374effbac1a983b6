//! `GET /metrics` in the Prometheus text format: requests by route, method
//! and status with latency histograms, queue depth by status, job durations
//! and morph evaluations. Hand-written: a few counters behind one mutex.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::http::Method;
use axum::middleware::Next;
use axum::response::Response;

use crate::store::JobStatus;

/// Histogram bucket bounds in seconds.
const BUCKETS: [f64; 12] = [
    0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0,
];

#[derive(Debug, Default, Clone)]
struct Histogram {
    counts: [u64; BUCKETS.len()],
    count: u64,
    sum: f64,
}

impl Histogram {
    fn observe(&mut self, v: f64) {
        for (c, b) in self.counts.iter_mut().zip(BUCKETS) {
            if v <= b {
                *c += 1;
            }
        }
        self.count += 1;
        self.sum += v;
    }

    fn write(&self, out: &mut String, name: &str, labels: &str) {
        let sep = if labels.is_empty() { "" } else { "," };
        for (c, b) in self.counts.iter().zip(BUCKETS) {
            let _ = writeln!(out, "{name}_bucket{{{labels}{sep}le=\"{b}\"}} {c}");
        }
        let _ = writeln!(
            out,
            "{name}_bucket{{{labels}{sep}le=\"+Inf\"}} {}",
            self.count
        );
        let _ = writeln!(out, "{name}_sum{{{labels}}} {}", self.sum);
        let _ = writeln!(out, "{name}_count{{{labels}}} {}", self.count);
    }
}

/// The service's counters; a clone is a handle to the same counters.
#[derive(Debug, Default, Clone)]
pub struct Metrics {
    inner: Arc<Mutex<Inner>>,
}

#[derive(Debug, Default)]
struct Inner {
    /// route -> (method, status) -> latencies; nested so that a request
    /// looks its entry up without allocating.
    requests: BTreeMap<String, HashMap<(Method, u16), Histogram>>,
    jobs: BTreeMap<(String, String), Histogram>,
    morphs: BTreeMap<&'static str, u64>,
    targets: BTreeMap<&'static str, u64>,
    derived: BTreeMap<(&'static str, &'static str), u64>,
}

impl Metrics {
    /// Records a finished job: its method, final status and duration.
    pub fn job(&self, method: &str, status: &str, seconds: f64) {
        let mut m = self.inner.lock().expect("metrics lock");
        m.jobs
            .entry((method.to_string(), status.to_string()))
            .or_default()
            .observe(seconds);
    }

    /// Adds black-box morph evaluations (`analysis` or `synthesis`).
    pub fn morphs(&self, source: &'static str, n: u64) {
        *self
            .inner
            .lock()
            .expect("metrics lock")
            .morphs
            .entry(source)
            .or_default() += n;
    }
}

impl Metrics {
    /// Counts a job attempt's target by where it came from: `claim` (in the
    /// job's row), `handoff` (in memory from its submitter) or `database`
    /// (kept apart and read back).
    pub fn target(&self, source: &'static str) {
        *self
            .inner
            .lock()
            .expect("metrics lock")
            .targets
            .entry(source)
            .or_default() += 1;
    }
}

impl Metrics {
    /// Counts an event of a derived view's computation (`started`,
    /// `computed`, `failed`, `canceled`).
    pub fn derived(&self, view: &'static str, event: &'static str) {
        *self
            .inner
            .lock()
            .expect("metrics lock")
            .derived
            .entry((view, event))
            .or_default() += 1;
    }
}

/// Middleware on matched routes: counts and times each request.
pub async fn track(State(metrics): State<Metrics>, req: Request, next: Next) -> Response {
    let route = req.extensions().get::<MatchedPath>().cloned();
    let method = req.method().clone();
    let start = Instant::now();
    let resp = next.run(req).await;
    let took = start.elapsed().as_secs_f64();
    let route = route
        .as_ref()
        .map(MatchedPath::as_str)
        .unwrap_or("unmatched");
    let mut m = metrics.inner.lock().expect("metrics lock");
    let by_route = match m.requests.get_mut(route) {
        Some(r) => r,
        None => m.requests.entry(route.to_string()).or_default(),
    };
    by_route
        .entry((method, resp.status().as_u16()))
        .or_default()
        .observe(took);
    resp
}

/// A counter labelled by `source`, in the Prometheus text format.
fn counters(out: &mut String, name: &str, help: &str, by_source: &BTreeMap<&'static str, u64>) {
    let _ = writeln!(out, "# HELP {name} {help}\n# TYPE {name} counter");
    for (source, n) in by_source {
        let _ = writeln!(out, "{name}{{source=\"{source}\"}} {n}");
    }
}

impl Metrics {
    /// The Prometheus text of the counters, and of `jobs` by status.
    pub fn render(&self, jobs: &[(JobStatus, i64)]) -> String {
        let mut out = String::new();
        out.push_str("# HELP morphspace_http_request_duration_seconds HTTP requests by route, method and status.\n");
        out.push_str("# TYPE morphspace_http_request_duration_seconds histogram\n");
        {
            let m = self.inner.lock().expect("metrics lock");
            for (route, by) in &m.requests {
                let mut rows: Vec<_> = by.iter().collect();
                rows.sort_by_key(|((method, status), _)| (method.as_str().to_string(), *status));
                for ((method, status), h) in rows {
                    let labels =
                        format!("route=\"{route}\",method=\"{method}\",status=\"{status}\"");
                    h.write(
                        &mut out,
                        "morphspace_http_request_duration_seconds",
                        &labels,
                    );
                }
            }
            out.push_str(
            "# HELP morphspace_job_duration_seconds Finished analysis jobs by method and status.\n",
        );
            out.push_str("# TYPE morphspace_job_duration_seconds histogram\n");
            for ((method, status), h) in &m.jobs {
                let labels = format!("method=\"{method}\",status=\"{status}\"");
                h.write(&mut out, "morphspace_job_duration_seconds", &labels);
            }
            counters(
                &mut out,
                "morphspace_morph_evaluations_total",
                "Black-box morph evaluations.",
                &m.morphs,
            );
            counters(
                &mut out,
                "morphspace_job_targets_total",
                "Job attempts by where their target came from.",
                &m.targets,
            );
            out.push_str("# HELP morphspace_derived_views_total Computations of derived views (properties, modes) by event.\n# TYPE morphspace_derived_views_total counter\n");
            for ((view, event), n) in &m.derived {
                let _ = writeln!(
                    out,
                    "morphspace_derived_views_total{{view=\"{view}\",event=\"{event}\"}} {n}"
                );
            }
        }
        out.push_str("# HELP morphspace_jobs Jobs by status.\n# TYPE morphspace_jobs gauge\n");
        for status in JobStatus::ALL {
            let n = jobs
                .iter()
                .find(|(s, _)| s == status)
                .map(|(_, n)| *n)
                .unwrap_or(0);
            let _ = writeln!(out, "morphspace_jobs{{status=\"{}\"}} {n}", status.as_str());
        }
        out
    }
}
