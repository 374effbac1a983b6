//! The generated clients in `clients/`: the committed code is what the
//! generators make of openapi.yaml, without a warning, and each client's
//! end-to-end script passes against the running service (registering a
//! space of each kind, the renditions decoded, every method with default
//! and explicit options, the event stream, a cancel, paging, a typed
//! problem). tests/run.sh installs the generators and the scripts' readers.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::{spawn_with, tool_ready};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn python_has(module: &str) -> bool {
    Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn typescript_ready() -> bool {
    tool_ready(
        Path::new(ROOT)
            .join("clients/typescript/node_modules/.bin/tsc")
            .exists(),
        "clients/typescript's packages (npm ci --prefix clients/typescript)",
    )
}

/// Runs `cmd`, failing the test with its output unless it succeeds.
fn run(what: &str, cmd: &mut Command) -> Output {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn java_runs() -> bool {
    Command::new("java")
        .arg("-version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The committed clients are what their generators make of openapi.yaml,
/// without a warning; openapi-generator's python and typescript-fetch
/// clients (not committed) import and compile, and pass their end-to-end
/// flows against the running service.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_committed_clients_are_what_the_spec_generates_and_a_third_generator_works() {
    if !tool_ready(
        python_has("openapi_python_client"),
        "openapi-python-client (pip install -r clients/python/requirements.txt)",
    ) || !typescript_ready()
        || !tool_ready(
            java_runs()
                && python_has("openapi_generator_cli")
                && python_has("pydantic")
                && python_has("dateutil"),
            "openapi-generator-cli and a Java runtime (pip install -r clients/python/requirements.txt)",
        )
    {
        return;
    }
    end_to_end(
        |url| {
            run(
                "clients/regenerate.sh --check URL",
                Command::new("bash")
                    .env("PYTHONDONTWRITEBYTECODE", "1")
                    .arg(format!("{ROOT}/clients/regenerate.sh"))
                    .arg("--check")
                    .arg(url),
            )
        },
        "clients match openapi.yaml",
    )
    .await;
}

/// Starts the service and runs `script` with its URL.
async fn end_to_end(script: impl FnOnce(String) -> Output + Send + 'static, says: &str) {
    let (dir, db) = crate::common::temp_database();
    let app = spawn_with(dir, db, |c| c.workers = Some(2)).await;
    let url = app.url.clone();
    let out = tokio::task::spawn_blocking(move || script(url))
        .await
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains(says), "{stdout}");
    eprintln!("{stdout}");
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_generated_python_client_works_end_to_end() {
    let missing: Vec<&str> = ["httpx", "attrs", "PIL", "trimesh"]
        .into_iter()
        .filter(|m| !python_has(m))
        .collect();
    if !tool_ready(
        missing.is_empty(),
        &format!("Python modules {missing:?} (pip install -r clients/python/requirements.txt)"),
    ) {
        return;
    }
    end_to_end(
        |url| {
            run(
                "clients/python/e2e.py",
                Command::new("python3")
                    // No __pycache__ in the committed package's tree.
                    .env("PYTHONDONTWRITEBYTECODE", "1")
                    .arg(format!("{ROOT}/clients/python/e2e.py"))
                    .arg(url),
            )
        },
        "python client e2e: ok",
    )
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_generated_typescript_client_works_end_to_end() {
    if !typescript_ready() {
        return;
    }
    let dir = format!("{ROOT}/clients/typescript");
    // The compiler checks the script against the generated types first.
    run(
        "tsc",
        Command::new(format!("{dir}/node_modules/.bin/tsc")).args(["-p", &dir]),
    );
    end_to_end(
        move |url| {
            run(
                "clients/typescript/dist/e2e.js",
                Command::new("node")
                    .arg(format!("{dir}/dist/e2e.js"))
                    .arg(url),
            )
        },
        "typescript client e2e: ok",
    )
    .await;
}
