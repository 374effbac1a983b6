//! tests/run.sh's last line (tests/summary.py): what ran per phase, the
//! failing tests by name and the skips, with a non-zero exit on a failure
//! or on a phase that did not run to its end, read from cargo's own output.

use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn summary(logs: &[(&str, &str)], skipped: &str, failed: u8) -> (bool, String) {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![format!("{ROOT}/tests/summary.py")];
    for (phase, text) in logs {
        let p = dir.path().join(format!("{phase}.log"));
        std::fs::write(&p, text).unwrap();
        args.push(p.display().to_string());
    }
    let skip = dir.path().join("skipped.txt");
    std::fs::write(&skip, skipped).unwrap();
    args.extend(["--skipped".into(), skip.display().to_string()]);
    args.extend(["--failed".into(), failed.to_string()]);
    let out = Command::new("python3").args(&args).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    (out.status.success(), text.trim().to_string())
}

// Two binaries, and a test's re-run of itself in a child (its own result
// line, the others filtered out), which is not counted twice.
const PASSING: &str = "test a::b ... ok\ntest result: ok. 7 passed; 0 failed; 1 ignored; 0 measured; 0 filtered out\n\
                       test result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 9 filtered out\n\
                       test result: ok. 3 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out\n";

#[test]
fn the_summary_line_names_what_ran_failed_and_was_skipped() {
    let (ok, line) = summary(&[("sqlite", PASSING), ("postgres", PASSING)], "", 0);
    assert!(ok, "{line}");
    assert_eq!(
        line,
        "TESTS PASSED: sqlite 10 passed, 0 failed, 1 ignored; postgres 10 passed, 0 failed, 1 ignored; failed: none; skipped: none"
    );
    let failing = "test soak::a_mixed ... FAILED\ntest x::y ... ok\n\
                   test result: FAILED. 5 passed; 1 failed; 0 ignored; 0 measured; 0 filtered out\n";
    let (ok, line) = summary(
        &[("sqlite", failing), ("postgres", PASSING)],
        "web::the_explorer (Chromium)\n",
        1,
    );
    assert!(!ok, "{line}");
    assert!(
        line.starts_with("TESTS FAILED: sqlite 5 passed, 1 failed"),
        "{line}"
    );
    assert!(line.contains("failed: sqlite:soak::a_mixed;"), "{line}");
    assert!(
        line.ends_with("skipped: web::the_explorer (Chromium)"),
        "{line}"
    );
    // A phase that stopped before any test (a build error) is a failure.
    let (ok, line) = summary(
        &[("sqlite", PASSING), ("postgres", "error[E0425]: x\n")],
        "",
        1,
    );
    assert!(
        !ok && line.contains("postgres did not run to its end"),
        "{line}"
    );
}
