//! The README's API tour (its walk-through), run as written (its `sh` block, with the
//! service's address and a free port for the receiver in place of
//! localhost:8080 and 9000) against a live service that, as the demo does,
//! delivers webhooks to private addresses: every answer is one line of
//! JSON, the batch's deliberately wrong entry is the problem it says, and
//! the receiver on 127.0.0.1 gets the job's event (nothing goes to an
//! outside host).

use std::process::Command;

use serde_json::Value;

use crate::common::{spawn_with, temp_database};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn walk_through() -> String {
    let readme = std::fs::read_to_string(format!("{ROOT}/README.md")).unwrap();
    let at = readme.find("## API tour").expect("the API tour");
    let rest = &readme[at..];
    let start = rest.find("```sh\n").expect("its sh block") + 6;
    let end = rest[start..].find("```").unwrap() + start;
    rest[start..end].to_string()
}

/// Runs a README block with `bash -euo pipefail` in `cwd` (off the
/// runtime); its standard output, the test failing with both outputs
/// unless it succeeds.
async fn run_block(what: &'static str, script: String, cwd: &std::path::Path) -> String {
    let cwd = cwd.to_path_buf();
    let out = tokio::task::spawn_blocking(move || {
        Command::new("bash")
            .args(["-euo", "pipefail", "-c", &script])
            .current_dir(cwd)
            .env("npm_config_fund", "false")
            .env("npm_config_audit", "false")
            .output()
            .unwrap()
    })
    .await
    .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{what} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_walk_through_runs_as_written() {
    let script = walk_through();
    assert!(
        !script.contains("example.com"),
        "the walk-through sends to an outside host"
    );
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.webhook_allow_private = true;
    })
    .await;
    let port = crate::common::free_port();
    let script = script
        .replace("localhost:8080", app.url.trim_start_matches("http://"))
        .replace("127.0.0.1\", 9000", &format!("127.0.0.1\", {port}"))
        .replace("127.0.0.1:9000", &format!("127.0.0.1:{port}"));
    let work = tempfile::tempdir().unwrap();
    let stdout = run_block("the walk-through", script, work.path()).await;
    let mut answers = Vec::new();
    let mut received = Vec::new();
    for line in stdout.lines() {
        if let Some(rest) = line.strip_prefix("received ") {
            let (_, body) = rest.split_once(' ').expect("an id and a body");
            received.push(serde_json::from_str::<Value>(body).unwrap());
        } else {
            let v: Value = serde_json::from_str(line)
                .unwrap_or_else(|e| panic!("not one line of JSON ({e}): {line}\n{stdout}"));
            answers.push(v);
        }
    }
    assert_eq!(answers.len(), 7, "{stdout}");
    // The batch: entry 1 is the problem the comment names, 0 and 2 results.
    let batch = answers[4]["results"].as_array().unwrap();
    assert_eq!(batch[1]["code"], "invalid_field", "{}", answers[4]);
    assert_eq!(batch[1]["field"], "objects[1].values", "{}", answers[4]);
    assert!(batch[0]["weights"].is_array() && batch[2]["weights"].is_array());
    // The secret, shown once, and the job's event at the receiver.
    assert!(
        answers[5]["secret"]
            .as_str()
            .is_some_and(|s| s.starts_with("whsec_")),
        "{}",
        answers[5]
    );
    let job = &answers[6];
    assert_eq!(job["status"], "succeeded", "{job}");
    assert_eq!(received.len(), 1, "{stdout}");
    assert_eq!(received[0]["type"], "job.succeeded", "{}", received[0]);
    assert_eq!(received[0]["data"]["id"], job["id"], "{}", received[0]);
    app.stop().await;
}

/// The README's TypeScript client snippet, as written (its `sh` block after
/// "TypeScript"), in an empty directory against a live service: npm
/// installs the two packages it names, tsc compiles, node prints the job.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_typescript_snippet_runs_as_written() {
    let npm_ready = Command::new("npm")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !crate::common::tool_ready(npm_ready, "npm (Node 20)") {
        return;
    }
    let readme = std::fs::read_to_string(format!("{ROOT}/README.md")).unwrap();
    let at = readme
        .find("\nTypeScript (")
        .expect("the TypeScript client");
    let rest = &readme[at..];
    let start = rest.find("```sh\n").unwrap() + 6;
    let end = rest[start..].find("\n```").unwrap() + start;
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| c.workers = Some(1)).await;
    let script = rest[start..end]
        .replace("/path/to/morphspace", ROOT)
        .replace("http://127.0.0.1:8080", &app.url);
    let work = tempfile::tempdir().unwrap();
    let stdout = run_block("the TypeScript snippet", script, work.path()).await;
    let last = stdout.lines().last().unwrap_or_default();
    let (id, status) = last.split_once(' ').expect("`<job id> <status>`");
    assert!(
        status == "enqueued" || status == "processing" || status == "succeeded",
        "{last}"
    );
    let job = app.wait_job(id).await;
    assert_eq!(job["status"], "succeeded", "{job}");
    app.stop().await;
}

/// The README's configuration table, between its `config:begin` and
/// `config:end` markers, made from `morphspace serve`'s own arguments: each
/// flag with its variable, its default and its help. With
/// `MORPHSPACE_WRITE_README=1` the test writes the table instead.
fn configuration_table() -> String {
    use clap::CommandFactory;
    let cli = morphspace_server::config::Cli::command();
    let serve = cli.find_subcommand("serve").expect("the serve command");
    let mut out = String::from("| flag | variable | default | what it sets |\n|---|---|---|---|\n");
    for a in serve.get_arguments() {
        let Some(long) = a.get_long() else { continue };
        if long == "help" {
            continue;
        }
        let env = a
            .get_env()
            .map(|e| format!("`{}`", e.to_string_lossy()))
            .unwrap_or_default();
        let default: Vec<String> = a
            .get_default_values()
            .iter()
            .map(|v| v.to_string_lossy().into_owned())
            .collect();
        let default = if default.is_empty() {
            if a.get_action().takes_values() {
                "none".into()
            } else {
                "off".into()
            }
        } else {
            format!("`{}`", default.join(","))
        };
        let help = a
            .get_long_help()
            .or(a.get_help())
            .map(|h| h.to_string())
            .unwrap_or_default()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .replace('|', "\\|");
        out.push_str(&format!("| `--{long}` | {env} | {default} | {help} |\n"));
    }
    out
}

#[test]
fn the_configuration_table_is_the_commands_own() {
    let path = format!("{ROOT}/README.md");
    let readme = std::fs::read_to_string(&path).unwrap();
    let (begin, end) = ("<!-- config:begin -->\n", "<!-- config:end -->");
    let start = readme.find(begin).expect("the config:begin marker") + begin.len();
    let stop = readme[start..].find(end).expect("the config:end marker") + start;
    let table = configuration_table();
    if std::env::var("MORPHSPACE_WRITE_README").is_ok() {
        std::fs::write(
            &path,
            format!("{}{table}{}", &readme[..start], &readme[stop..]),
        )
        .unwrap();
        return;
    }
    assert_eq!(
        &readme[start..stop],
        table,
        "the README's configuration table is not `morphspace serve`'s: MORPHSPACE_WRITE_README=1 cargo test -p morphspace-server --test integration readme::the_configuration_table_is_the_commands_own"
    );
}
