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
    // The API reference: a page of local references only, and Redoc's
    // bundle as vendored, under a policy that still takes scripts from this
    // origin alone (the browser test renders it).
    let page = app.get_raw("/docs").await;
    assert_eq!(page.status(), 200);
    assert_eq!(page.headers()["content-type"], "text/html; charset=utf-8");
    let csp = page.headers()["content-security-policy"]
        .to_str()
        .unwrap()
        .to_string();
    assert!(csp.contains("script-src 'self';"), "{csp}");
    let html = page.text().await.unwrap();
    assert!(
        html.contains(r#"spec-url="openapi.yaml""#)
            && html.contains(r#"src="docs/redoc.standalone.js""#)
    );
    assert!(!html.contains("http://") && !html.contains("https://"));
    let bundle = app.get_raw("/docs/redoc.standalone.js").await;
    assert_eq!(
        bundle.headers()["content-type"],
        "text/javascript; charset=utf-8"
    );
    let vendored = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/web/vendor/redoc.standalone.js"
    );
    let vendored = std::fs::read(vendored).unwrap();
    assert_eq!(bundle.bytes().await.unwrap(), vendored);
    // The vendored file is npm's bundle with only the logo's URL changed
    // (web/vendor/update.sh), where npm's packages are installed.
    let npm = Path::new(WEB).join("node_modules/redoc/bundles/redoc.standalone.js");
    if crate::common::tool_ready(npm.exists(), "redoc (npm ci --prefix tests/web)") {
        let npm = String::from_utf8(std::fs::read(npm).unwrap()).unwrap();
        let logo = "https://cdn.redoc.ly/redoc/logo-mini.svg";
        assert_eq!(npm.matches(logo).count(), 1);
        let ours = String::from_utf8(vendored).unwrap();
        assert!(!ours.contains("cdn.redoc.ly"));
        let inline = "data:image/svg+xml,%3Csvg xmlns=%27http://www.w3.org/2000/svg%27/%3E";
        assert!(
            ours == npm.replace(logo, inline),
            "run web/vendor/update.sh"
        );
    }
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_explorer_works_in_chromium() {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    let missing: Vec<String> = [
        (
            Path::new(&chromium).exists(),
            format!("{chromium} (apt-get install chromium)"),
        ),
        (
            Path::new(WEB).join("node_modules/playwright-core").exists(),
            "playwright-core (npm ci --prefix tests/web)".to_string(),
        ),
    ]
    .into_iter()
    .filter(|(there, _)| !there)
    .map(|(_, what)| what)
    .collect();
    if !crate::common::tool_ready(missing.is_empty(), &missing.join(" and ")) {
        return;
    }
    let (dir, db) = crate::common::temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(2);
        c.demo = true;
    })
    .await;
    // Kept after the run, in the workspace's target directory, for a look.
    let shots =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/explorer-shots");
    std::fs::create_dir_all(&shots).unwrap();
    eprintln!("screenshots in {}", shots.display());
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
