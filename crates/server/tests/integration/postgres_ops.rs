//! The PostgreSQL backend in operation: the server down at start or lost
//! while running, limits and caches across replicas, the compose file, and
//! TLS to PostgreSQL. The same server as `postgres.rs`.

use std::time::{Duration, Instant};

use reqwest::Client;
use serde_json::json;

use crate::common::database::sql;
use crate::common::{random_bases, spawn_with, tool_ready, vector, vector_space};
use crate::postgres::{fresh_database, start};

#[test]
fn postgres_down_at_start_is_a_clear_error_and_a_non_zero_exit() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_morphspace"))
        .args([
            "serve",
            "--bind",
            "127.0.0.1:0",
            "--database",
            "postgres://postgres@127.0.0.1:1/nothing",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < deadline, "it hangs instead of exiting");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(!status.success());
    // The log (on stdout) names the server and the cause.
    let mut log = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().unwrap(), &mut log).unwrap();
    assert!(
        log.contains("cannot connect to PostgreSQL at 127.0.0.1:1/nothing")
            && log.contains("refused"),
        "{log}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn postgres_lost_while_running_answers_503_and_recovers_by_itself() {
    let Some((_scratch, db)) = fresh_database() else {
        return;
    };
    let proxy = Proxy::start("127.0.0.1:5432").await;
    let (_, name) = db.rsplit_once('/').unwrap();
    let via = format!("postgres://postgres@127.0.0.1:{}/{name}", proxy.port);
    let app = spawn_with(tempfile::tempdir().unwrap(), via, |c| c.workers = Some(1)).await;
    let bases = random_bases(5, 3, 10);
    let space = app.create_space(vector_space(&bases)).await;
    let sid = space["id"].as_str().unwrap().to_string();
    let target = vector(&bases[1]);
    let before = app.submit(&sid, json!({"object": target})).await;

    // Down: writes and readiness answer 503 with Retry-After; health stays.
    proxy.set(false);
    let r = app.post_json("/v1/spaces", &vector_space(&bases)).await;
    let retry = r.headers().get("retry-after").cloned();
    let (s, p) = app.checked("post", "/v1/spaces", r).await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (503, Some("storage_unavailable")),
        "{p}"
    );
    assert!(retry.is_some());
    let r = app
        .post_json(
            &format!("/v1/spaces/{sid}/analyses"),
            &json!({"object": target}),
        )
        .await;
    assert_eq!(r.status(), 503, "a job not stored is refused, never lost");
    assert_eq!(app.get_raw("/readyz").await.status(), 503);
    assert_eq!(app.get_raw("/healthz").await.status(), 200);

    // Back: the service recovers by itself, and its queue and signals too.
    proxy.set(true);
    let deadline = Instant::now() + Duration::from_secs(20);
    while app.get_raw("/readyz").await.status() != 200 {
        assert!(Instant::now() < deadline, "not ready again");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let done = app.wait_job(before["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let after = app.submit(&sid, json!({"object": target})).await;
    let done = app.wait_job(after["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");

    // Every connection of the service terminated by the database itself.
    let killed = sql(
        &db,
        "SELECT CAST(pg_terminate_backend(pid) AS TEXT) FROM pg_stat_activity WHERE datname = $1 AND pid <> pg_backend_pid()",
        &[name],
    )
    .await;
    assert!(!killed.is_empty(), "the service had connections");
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let r = app.post_json("/v1/spaces", &vector_space(&bases)).await;
        if r.status() == 201 {
            break;
        }
        assert_eq!(r.status(), 503, "only 503 while it reconnects");
        assert!(Instant::now() < deadline, "writes did not come back");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // A job after the terminate is woken by a signal again (the listener
    // reconnected), well before the 1 s fallback poll would find it.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let t = Instant::now();
    let job = app.submit(&sid, json!({"object": target})).await;
    let done = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    eprintln!("a job after the terminate took {:?}", t.elapsed());
    let (_, jobs) = app.get("/v1/jobs", "/v1/jobs?limit=1").await;
    assert_eq!(jobs["total"], 3, "none lost, none doubled");
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn queue_and_space_limits_hold_across_replicas_under_races() {
    let Some((_scratch, db)) = fresh_database() else {
        return;
    };
    let limited = |c: &mut morphspace_server::Config| {
        c.workers = Some(0);
        c.max_queue = 10;
        c.max_spaces = 3;
    };
    let a = spawn_with(tempfile::tempdir().unwrap(), db.clone(), limited).await;
    let b = spawn_with(tempfile::tempdir().unwrap(), db.clone(), limited).await;
    let bases = random_bases(9, 3, 8);
    let space = a.create_space(vector_space(&bases)).await;
    let sid = space["id"].as_str().unwrap().to_string();
    let client = Client::new();
    // 40 submissions at once, half through each replica: exactly 10 fit.
    let submits = (0..40).map(|k| {
        let url = format!(
            "{}/v1/spaces/{sid}/analyses",
            if k % 2 == 0 { &a.url } else { &b.url }
        );
        let body = json!({"object": vector(&bases[k % 3])});
        let client = client.clone();
        async move {
            client
                .post(url)
                .json(&body)
                .send()
                .await
                .unwrap()
                .status()
                .as_u16()
        }
    });
    let mut got = futures_util::future::join_all(submits).await;
    got.sort();
    assert_eq!(got.iter().filter(|s| **s == 202).count(), 10, "{got:?}");
    assert!(got.iter().all(|s| *s == 202 || *s == 429), "{got:?}");
    // 12 registrations at once: the tenant ends with exactly 3 spaces.
    let registers = (0..12).map(|k| {
        let url = format!("{}/v1/spaces", if k % 2 == 0 { &a.url } else { &b.url });
        let body = vector_space(&random_bases(k, 2, 4));
        let client = client.clone();
        async move {
            client
                .post(url)
                .json(&body)
                .send()
                .await
                .unwrap()
                .status()
                .as_u16()
        }
    });
    let got = futures_util::future::join_all(registers).await;
    assert_eq!(got.iter().filter(|s| **s == 201).count(), 2, "{got:?}");
    assert!(got.iter().all(|s| *s == 201 || *s == 403), "{got:?}");
    let (_, list) = b.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(list["total"], 3);
    crate::common::database::assert_queue_counted(&db).await;
    a.stop().await;
    b.stop().await;
}

#[test]
fn the_compose_file_runs_two_replicas_on_postgres_beside_the_sqlite_default() {
    // `docker compose` is not on every machine; this checks what it would
    // read: YAML anchors merged as compose merges them.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docker-compose.yml"
    ))
    .unwrap();
    let mut doc: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
    doc.apply_merge().unwrap();
    let services = &doc["services"];
    let profiles = |s: &str| {
        services[s]["profiles"]
            .as_sequence()
            .cloned()
            .unwrap_or_default()
    };
    assert!(profiles("morphspace").is_empty(), "SQLite is the default");
    assert_eq!(
        services["morphspace"]["environment"]["MORPHSPACE_DATABASE"]
            .as_str()
            .map(|d| d.starts_with("sqlite://")),
        Some(true)
    );
    let pg = &services["postgres"];
    assert_eq!(profiles("postgres"), [serde_yaml::Value::from("postgres")]);
    assert!(pg["image"].as_str().unwrap().starts_with("postgres:"));
    assert!(pg["healthcheck"]["test"].is_sequence());
    assert!(pg["volumes"].as_sequence().is_some_and(|v| !v.is_empty()));
    let mut ports = vec![];
    for r in ["replica-a", "replica-b"] {
        assert_eq!(profiles(r), [serde_yaml::Value::from("postgres")], "{r}");
        let url = services[r]["environment"]["MORPHSPACE_DATABASE"]
            .as_str()
            .unwrap();
        assert!(
            url.starts_with("postgres://") && url.contains("@postgres:5432/"),
            "{r}: {url}"
        );
        assert_eq!(
            services[r]["depends_on"]["postgres"]["condition"].as_str(),
            Some("service_healthy")
        );
        ports.push(services[r]["ports"][0].as_str().unwrap().to_string());
    }
    assert_ne!(ports[0], ports[1], "two replicas on two ports");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_space_deleted_on_one_replica_leaves_the_others_cache() {
    let Some((_scratch, db)) = fresh_database() else {
        return;
    };
    let (a, b) = (start(&db, 0).await, start(&db, 0).await);
    let bases = random_bases(4, 3, 6);
    let space = a.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    // B loads it into its cache by synthesising from it.
    let synth = json!({"weights": [0.2, 0.3, 0.5]});
    let path = format!("/v1/spaces/{id}/synthesize");
    let (s, _) = b.post("/v1/spaces/{id}/synthesize", &path, &synth).await;
    assert_eq!(s, 200);
    let r = a
        .client
        .delete(format!("{}/v1/spaces/{id}", a.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);
    // B serves it from its cache no more: the delete's signal dropped it.
    let t = Instant::now();
    loop {
        let (s, _) = b.post("/v1/spaces/{id}/synthesize", &path, &synth).await;
        if s == 404 {
            break;
        }
        assert!(
            t.elapsed() < Duration::from_secs(1),
            "B still serves a deleted space"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    eprintln!(
        "B dropped the deleted space {:?} after the delete",
        t.elapsed()
    );
    a.stop().await;
    b.stop().await;
}

/// `sslmode` in the URL is honoured: `require` encrypts every connection
/// the service opens and `disable` (as no `sslmode` at all) none, as the
/// server's own statistics show; `verify-full` against a certificate that
/// no root vouches for (a self-signed one) refuses to start, naming the
/// cause. The server is a cluster of the test's own with TLS on (the
/// machine's may have `ssl = off`), so this runs wherever PostgreSQL's
/// binaries are installed.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sslmode_from_the_url_is_honoured() {
    let cluster = crate::common::tls_cluster::TlsCluster::start();
    if let Err(why) = &cluster {
        eprintln!("no TLS cluster: {why}");
    }
    if !tool_ready(
        cluster.is_ok(),
        "PostgreSQL's binaries and openssl (apt install postgresql)",
    ) {
        return;
    }
    let cluster = cluster.unwrap();
    let db = cluster.url.clone();
    assert_eq!(sql(&db, "SELECT current_setting('ssl')", &[]).await, ["on"]);
    let name = db.rsplit_once('/').unwrap().1.to_string();
    // (encrypted, plain) connections of the service, by application name.
    let connections = |app: &'static str| {
        let (db, name) = (db.clone(), name.clone());
        async move {
            let n = |ssl: &'static str| {
                let (db, name) = (db.clone(), name.clone());
                async move {
                    sql(
                        &db,
                        &format!(
                            "SELECT COUNT(*)::text FROM pg_stat_ssl s JOIN pg_stat_activity a ON a.pid = s.pid
                             WHERE a.datname = $1 AND a.application_name = $2 AND {ssl}"
                        ),
                        &[&name, app],
                    )
                    .await[0]
                        .parse::<usize>()
                        .unwrap()
                }
            };
            (n("s.ssl").await, n("NOT s.ssl").await)
        }
    };
    for (query, app, encrypted) in [
        ("?sslmode=require&application_name=tls", "tls", true),
        ("?sslmode=disable&application_name=plain", "plain", false),
        ("?application_name=default", "default", false),
    ] {
        let app_ = start(&format!("{db}{query}"), 1).await;
        let space = app_
            .create_space(vector_space(&random_bases(1, 3, 4)))
            .await;
        assert!(space["id"].is_string());
        let (tls, plain) = connections(app).await;
        if encrypted {
            assert!(
                tls >= 1 && plain == 0,
                "{query}: {tls} encrypted, {plain} plain"
            );
        } else {
            assert!(
                tls == 0 && plain >= 1,
                "{query}: {tls} encrypted, {plain} plain"
            );
        }
        app_.stop().await;
    }
    let mut c = morphspace_server::Config::for_database(format!("{db}?sslmode=verify-full"));
    c.workers = Some(0);
    let e = match morphspace_server::start(c).await {
        Ok(_) => panic!("verify-full accepted a self-signed certificate"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("cannot connect to PostgreSQL") && e.to_lowercase().contains("certificate"),
        "{e}"
    );
}

/// A TCP proxy in front of the test PostgreSQL, which a test can cut (every
/// connection dropped, new ones refused: the database is down as the
/// service sees it) and mend.
struct Proxy {
    port: u16,
    up: tokio::sync::watch::Sender<bool>,
}

impl Proxy {
    async fn start(upstream: &'static str) -> Proxy {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let port = listener.local_addr().unwrap().port();
        let (up, watch) = tokio::sync::watch::channel(true);
        tokio::spawn(async move {
            while let Ok((mut inbound, _)) = listener.accept().await {
                if !*watch.borrow() {
                    continue; // dropped: refused
                }
                let mut watch = watch.clone();
                tokio::spawn(async move {
                    let Ok(mut outbound) = tokio::net::TcpStream::connect(upstream).await else {
                        return;
                    };
                    tokio::select! {
                        _ = tokio::io::copy_bidirectional(&mut inbound, &mut outbound) => {}
                        _ = watch.wait_for(|up| !*up) => {}
                    }
                });
            }
        });
        Proxy { port, up }
    }

    fn set(&self, up: bool) {
        self.up.send_replace(up);
    }
}
