//! The web explorer in a real browser: Debian's Chromium driven by
//! playwright-core (`tests/web/explorer.mjs`) against the app started with
//! its demo spaces. Also checks the page's assets and their security headers.
//!
//! `.ci/run` installs Chromium and the npm packages and sets
//! `MORPHSPACE_REQUIRE_TOOLS=1`, so there a missing tool fails the test; on a
//! machine without them the browser part says it is skipped.

use std::path::Path;
use std::process::Command;

use crate::common::spawn_with;

const WEB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/web");

#[tokio::test]
async fn the_explorer_page_and_its_assets_are_served_with_a_strict_csp() {
    let (dir, db) = crate::common::temp_database();
    let app = spawn_with(dir, db, |c| c.workers = Some(0)).await;
    for (path, ctype) in [
        ("/", "text/html; charset=utf-8"),
        ("/ui/app.js", "text/javascript; charset=utf-8"),
        ("/ui/viewer.js", "text/javascript; charset=utf-8"),
        ("/ui/style.css", "text/css; charset=utf-8"),
    ] {
        let r = app.get_raw(path).await;
        assert_eq!(r.status(), 200, "{path}");
        assert_eq!(r.headers()["content-type"], ctype);
        let csp = r.headers()["content-security-policy"].to_str().unwrap();
        assert!(csp.starts_with("default-src 'self'"), "{csp}");
        // Nothing from another origin: no absolute URLs in the assets but
        // the SVG namespace name, which is never fetched.
        let body = r
            .text()
            .await
            .unwrap()
            .replace("http://www.w3.org/2000/svg", "");
        assert!(
            !body.contains("http://") && !body.contains("https://"),
            "{path} refers to another origin"
        );
    }
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_explorer_works_in_chromium() {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    let ready = Path::new(&chromium).exists()
        && Path::new(WEB).join("node_modules/playwright-core").exists();
    let what = format!("{chromium} or playwright-core (npm ci --prefix tests/web)");
    if !crate::common::tool_ready(ready, &what) {
        return;
    }
    let (dir, db) = crate::common::temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(2);
        c.demo = true;
    })
    .await;
    let shots = app.dir.path().join("shots");
    std::fs::create_dir_all(&shots).unwrap();
    let url = app.url.clone();
    let out = tokio::task::spawn_blocking(move || {
        Command::new("node")
            .arg(format!("{WEB}/explorer.mjs"))
            .arg(url)
            .arg(shots)
            .env("CHROMIUM", chromium)
            .output()
            .expect("node runs")
    })
    .await
    .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "browser test failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    app.stop().await;
}
