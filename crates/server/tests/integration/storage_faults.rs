//! A database on a real small filesystem (an ext4 image on a loop device,
//! made for the test) that fills up and then turns read-only the way the
//! kernel turns it after an I/O error (`remount,abort`, which works with files
//! open for writing): writes answer 503 problem+json, reads go on, nothing
//! panics, and the service recovers when the fault clears.
//!
//! Mounting needs root and loop devices (CI runs as root); elsewhere the test
//! says it is skipped rather than pretending to pass.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{spawn_with, vector};
use reqwest::StatusCode;
use serde_json::{json, Value};

/// An ext4 image of `mib` MiB mounted at a temp dir, unmounted on drop.
struct Mount {
    image: tempfile::TempDir,
    dir: tempfile::TempDir,
}

fn run(cmd: &str, args: &[&str], path: &Path) -> bool {
    Command::new(cmd)
        .args(args)
        .arg(path)
        .stdout(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

impl Mount {
    fn new(mib: u64) -> Option<Mount> {
        let image = tempfile::tempdir().ok()?;
        let file = std::fs::File::create(image.path().join("fs.img")).ok()?;
        file.set_len(mib << 20).ok()?;
        if !run("mkfs.ext4", &["-q", "-F"], &image.path().join("fs.img")) {
            return None;
        }
        let m = Mount {
            image,
            dir: tempfile::tempdir().ok()?,
        };
        m.mount().then_some(m)
    }

    fn mount(&self) -> bool {
        let img = self.image.path().join("fs.img");
        Command::new("mount")
            .args(["-o", "loop"])
            .arg(img)
            .arg(self.dir.path())
            .status()
            .map(|s| s.success())
            .unwrap_or(false)
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// What the kernel does after an I/O error: read-only at once.
    /// False where the kernel does not offer `abort` (then the read-only
    /// half is skipped, and says so).
    fn abort(&self) -> bool {
        run("mount", &["-o", "remount,abort"], self.path())
    }

    /// The operator's fix: unmount, check, mount again.
    fn repair(&self) {
        // sqlx closes SQLite handles on their worker threads, a moment after
        // the pool reports closed: retry while the mount is still busy, for
        // up to 10 s (with the whole suite sharing 2 cores in one binary, 2 s
        // was once too short). A handle that never closes is a leak, and
        // fails the test.
        let unmounted = (0..100).any(|_| {
            let done = run("umount", &[], self.path());
            if !done {
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            done
        });
        if !unmounted {
            let open: Vec<String> = std::fs::read_dir("/proc/self/fd")
                .map(|d| {
                    d.filter_map(|e| std::fs::read_link(e.ok()?.path()).ok())
                        .map(|p| p.display().to_string())
                        .filter(|p| p.starts_with(&self.path().display().to_string()))
                        .collect()
                })
                .unwrap_or_default();
            // Which threads are left says whose handle it is: a live
            // `sqlx-sqlite-worker` is a connection not closed.
            let threads: Vec<String> = std::fs::read_dir("/proc/self/task")
                .map(|d| {
                    d.filter_map(|e| {
                        let task = e.ok()?.path();
                        let read =
                            |f: &str| std::fs::read_to_string(task.join(f)).unwrap_or_default();
                        Some(format!(
                            "{} (wchan {}, syscall {})",
                            read("comm").trim(),
                            read("wchan").trim(),
                            read("syscall").trim()
                        ))
                    })
                    .filter(|n| n.starts_with("sqlx"))
                    .collect()
                })
                .unwrap_or_default();
            panic!("the service left files open on the aborted mount: {open:?}; sqlx threads: {threads:?}");
        }
        run("e2fsck", &["-p"], &self.image.path().join("fs.img"));
        assert!(self.mount(), "mount again");
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount")
            .arg("-l")
            .arg(self.dir.path())
            .status();
    }
}

/// Writes a file until the filesystem is full; returns its path.
fn fill(dir: &Path) -> PathBuf {
    let path = dir.join("filler");
    let mut f = std::fs::File::create(&path).unwrap();
    let chunk = vec![7u8; 64 * 1024];
    while f.write_all(&chunk).and_then(|_| f.flush()).is_ok() {}
    let mut byte = [7u8; 1];
    while f.write_all(&byte).is_ok() {
        byte[0] = 7;
    }
    path
}

/// A space of two bases of `size` values (16 bytes each on disk, in all).
fn space_of(size: usize, seed: f64) -> Value {
    let values = |k: f64| {
        (0..size)
            .map(|i| (i as f64 * 0.37 + k).sin())
            .collect::<Vec<_>>()
    };
    json!({"kind": "vector", "bases": [vector(&values(seed)), vector(&values(seed + 1.0))]})
}

/// A space whose rows need far more than the free space left.
fn big_space(seed: f64) -> Value {
    space_of(20_000, seed)
}

#[tokio::test]
async fn a_full_or_read_only_disk_answers_503_and_recovers() {
    // The fault is SQLite's file on a full disk; PostgreSQL's disk is its
    // server's (its faults: `postgres::*`).
    if crate::common::database::on_postgres() {
        eprintln!("SKIPPED on PostgreSQL: the SQLite file's disk faults");
        return;
    }
    let mount = Mount::new(32);
    if !crate::common::tool_ready(mount.is_some(), "an ext4 loop mount (needs root)") {
        return;
    }
    let mount = mount.unwrap();
    let db = format!("sqlite://{}", mount.path().join("faults.db").display());
    let app = spawn_with(tempfile::tempdir().unwrap(), db, |c| {
        c.workers = Some(0);
        c.busy_timeout = 0.2;
    })
    .await;
    let first = app.create_space(big_space(0.0)).await;
    let id = first["id"].as_str().unwrap().to_string();

    // Full: a write fails with SQLITE_FULL and answers 503; reads go on.
    let filler = fill(mount.path());
    for attempt in 0..2 {
        let r = app
            .post_json("/v1/spaces", &big_space(attempt as f64))
            .await;
        assert_eq!(r.headers()["retry-after"], "1");
        let (s, p) = app.checked("post", "/v1/spaces", r).await;
        assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{p}");
        assert_eq!(p["code"], "storage_unavailable");
    }
    let (s, v) = app
        .get("/v1/spaces/{id}", &format!("/v1/spaces/{id}"))
        .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let (s, v) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!((s, v["total"].as_i64()), (StatusCode::OK, Some(1)));
    // Freed: writes work again, and nothing half-written is visible.
    std::fs::remove_file(filler).unwrap();
    app.create_space(big_space(5.0)).await;
    // Both rows, on every pooled connection: a connection left inside the
    // failed transaction served a stale snapshot listing only the first
    // (this test caught that; see Store::write_transaction).
    for _ in 0..8 {
        let (s, v) = app.get("/v1/spaces", "/v1/spaces").await;
        assert_eq!(s, StatusCode::OK);
        assert_eq!(v["results"].as_array().unwrap().len(), 2, "{v}");
        assert_eq!(v["total"], 2);
    }

    // Read-only with the service's files open: writes answer 503 (never
    // 500), reads and health go on. The write is larger than the WAL has
    // ever been: an aborted ext4 still lets a write into blocks a file
    // already owns reach the page cache (and be lost), but it refuses every
    // write that needs new blocks, so this one must fail.
    if !crate::common::tool_ready(mount.abort(), "`mount -o remount,abort` on this kernel") {
        app.stop().await;
        return;
    }
    for seed in [9.0, 10.0] {
        let r = app.post_json("/v1/spaces", &space_of(150_000, seed)).await;
        let (s, p) = app.checked("post", "/v1/spaces", r).await;
        assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{p}");
        assert_eq!(p["code"], "storage_unavailable");
    }
    let (s, v) = app.get("/v1/spaces", "/v1/spaces").await;
    assert!(
        s == StatusCode::OK || s == StatusCode::SERVICE_UNAVAILABLE,
        "a read on a read-only disk: {s} {v}"
    );
    let r = app.get_raw("/healthz").await;
    assert_eq!(r.status(), 200);
    // The open files belong to the aborted mount, so recovery is the
    // operator's repair and a restart: every committed space is there.
    let (dir, db) = app.stop().await;
    mount.repair();
    let app = spawn_with(dir, db, |c| c.workers = Some(0)).await;
    let (_, v) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(v["total"], 2, "{v}");
    app.create_space(big_space(11.0)).await;
    let (s, v) = app
        .get("/v1/spaces/{id}", &format!("/v1/spaces/{id}"))
        .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    app.stop().await;
}
