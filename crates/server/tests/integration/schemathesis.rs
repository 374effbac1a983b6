//! Schemathesis (property-based API testing from PyPI) against the running
//! service and the served openapi.yaml, every check on, bounded in examples.
//!
//! `.ci/run` installs schemathesis and sets `MORPHSPACE_REQUIRE_TOOLS=1`, so
//! in CI a missing tool fails the test; on a machine without it the test
//! says it is skipped.

use std::process::Command;

use crate::common::spawn_with;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn schemathesis_finds_no_failures() {
    let have = Command::new("schemathesis")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !crate::common::tool_ready(have, "schemathesis (pip install schemathesis)") {
        return;
    }
    let (dir, db) = crate::common::temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        // Fuzzed bodies can be large; keep each request's work small.
        c.max_body = 1 << 20;
    })
    .await;
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let url = format!("{}/openapi.yaml", app.url);
    let report = app.dir.path().join("report");
    let work = app.dir.path().to_path_buf();
    let out = tokio::task::spawn_blocking(move || {
        Command::new("schemathesis")
            .arg("--config-file")
            .arg(format!("{root}/tests/schemathesis/schemathesis.toml"))
            .args(["run", &url, "--checks", "all", "--seed", "1"])
            .arg("--report-dir")
            .arg(report)
            .env("NO_COLOR", "1")
            // Its cache goes in the working directory: keep it out of the tree.
            .current_dir(&work)
            .output()
            .expect("schemathesis runs")
    })
    .await
    .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let tail: String = stdout
        .lines()
        .rev()
        .take(60)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        out.status.success(),
        "schemathesis reported failures:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{tail}");
    app.stop().await;
}
