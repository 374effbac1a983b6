//! File descriptors under a flood of idle sockets: the connection cap holds
//! them, whatever the burst, and `/healthz` still answers. An evicted
//! connection used to stay counted until its task ended, so a burst kept
//! "evicting" the same one while the count grew past the cap.

use std::time::{Duration, Instant};

use tokio::net::TcpStream;

use crate::common::{start_binary, temp_database};

fn open_fds(pid: u32) -> usize {
    std::fs::read_dir(format!("/proc/{pid}/fd"))
        .map(|d| d.count())
        .unwrap_or(0)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_flood_of_idle_sockets_stays_within_the_connection_cap() {
    let (_dir, db) = temp_database();
    let cap = 100;
    let (mut child, url) = start_binary(&db, &["--max-connections", &cap.to_string()]);
    let pid = child.id();
    let client = reqwest::Client::new();
    assert_eq!(
        client
            .get(format!("{url}/healthz"))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
    let baseline = open_fds(pid);
    let addr = url.trim_start_matches("http://").to_string();
    // Four times the cap, as fast as they connect, none sending a byte.
    let mut hoard = Vec::new();
    let mut peak = 0;
    for i in 0..4 * cap {
        if let Ok(s) = TcpStream::connect(&addr).await {
            hoard.push(s);
        }
        if i % 20 == 0 {
            peak = peak.max(open_fds(pid));
        }
    }
    let settle = Instant::now() + Duration::from_secs(2);
    while Instant::now() < settle {
        peak = peak.max(open_fds(pid));
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // The cap, the evictions in flight (at most 64), what the service held
    // before (its database, its listener), and what its database pools may
    // still open lazily: SQLite's 8 + 4 connections of a file and its WAL
    // each, or PostgreSQL's 16 + 8 sockets (24 either way).
    let pools = 24;
    let bound = baseline + cap + 64 + pools;
    assert!(
        peak <= bound,
        "{peak} descriptors open at the peak, over {bound} ({baseline} before, a cap of {cap} connections)"
    );
    let start = Instant::now();
    let r = client.get(format!("{url}/healthz")).send().await.unwrap();
    assert_eq!(r.status(), 200, "a client with a request gets through");
    eprintln!(
        "{} sockets opened: peak {peak} descriptors ({baseline} before), /healthz in {:?}",
        hoard.len(),
        start.elapsed()
    );
    child.kill().unwrap();
    child.wait().unwrap();
}
