//! A PostgreSQL cluster of the test's own with TLS on: initdb into a
//! temporary directory, a self-signed certificate made by openssl, trust
//! authentication on 127.0.0.1 at a free port and a private socket
//! directory. It runs wherever PostgreSQL's binaries are installed, whatever
//! the machine's own server is configured with, and stops when dropped.
//! Run as root, the cluster belongs to the `postgres` user (PostgreSQL
//! refuses to run as root).

use std::path::{Path, PathBuf};
use std::process::Command;

pub struct TlsCluster {
    pub url: String,
    bin: PathBuf,
    data: PathBuf,
    owner: Option<&'static str>,
    _dir: tempfile::TempDir,
}

/// The newest installed PostgreSQL's bin directory.
fn postgres_bin() -> Option<PathBuf> {
    let mut versions: Vec<PathBuf> = std::fs::read_dir("/usr/lib/postgresql")
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path().join("bin")))
        .filter(|b| b.join("initdb").exists() && b.join("pg_ctl").exists())
        .collect();
    versions.sort_by_key(|p| {
        p.parent()
            .and_then(|v| v.file_name()?.to_str()?.parse::<u32>().ok())
            .unwrap_or(0)
    });
    versions.pop()
}

fn run(owner: Option<&str>, program: &Path, args: &[&str]) -> Result<(), String> {
    let mut cmd = match owner {
        Some(user) => {
            let mut c = Command::new("runuser");
            c.args(["-u", user, "--"]).arg(program);
            c
        }
        None => Command::new(program),
    };
    let out = cmd
        .args(args)
        .output()
        .map_err(|e| format!("{program:?}: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{program:?} {args:?}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

impl TlsCluster {
    /// Starts the cluster; an error says why not (PostgreSQL's binaries or
    /// openssl missing, or the server's own complaint).
    pub fn start() -> Result<TlsCluster, String> {
        let bin = postgres_bin().ok_or("no PostgreSQL binaries under /usr/lib/postgresql")?;
        let root = is_root();
        let owner = root.then_some("postgres");
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let (data, sock) = (dir.path().join("data"), dir.path().join("sock"));
        std::fs::create_dir(&sock).map_err(|e| e.to_string())?;
        let (key, crt) = (dir.path().join("server.key"), dir.path().join("server.crt"));
        let s = |p: &Path| p.to_str().unwrap().to_string();
        run(
            None,
            Path::new("openssl"),
            &[
                "req",
                "-new",
                "-x509",
                "-nodes",
                "-days",
                "2",
                "-subj",
                "/CN=localhost",
                "-newkey",
                "rsa:2048",
                "-keyout",
                &s(&key),
                "-out",
                &s(&crt),
            ],
        )?;
        let chmod = |p: &Path, mode: u32| {
            std::fs::set_permissions(p, std::os::unix::fs::PermissionsExt::from_mode(mode))
        };
        chmod(&key, 0o600).map_err(|e| e.to_string())?;
        if root {
            chmod(dir.path(), 0o755).map_err(|e| e.to_string())?;
            run(
                None,
                Path::new("chown"),
                &["-R", "postgres:postgres", &s(dir.path())],
            )?;
        }
        let port = super::free_port();
        run(
            owner,
            &bin.join("initdb"),
            &[
                "-D",
                &s(&data),
                "-A",
                "trust",
                "-U",
                "postgres",
                "--no-sync",
            ],
        )?;
        let options = format!(
            "-p {port} -k {} -c listen_addresses=127.0.0.1 -c ssl=on -c ssl_cert_file={} -c ssl_key_file={} -c fsync=off",
            s(&sock),
            s(&crt),
            s(&key)
        );
        let log = s(&dir.path().join("log"));
        run(
            owner,
            &bin.join("pg_ctl"),
            &["-D", &s(&data), "-o", &options, "-l", &log, "-w", "start"],
        )
        .map_err(|e| format!("{e}\n{}", std::fs::read_to_string(&log).unwrap_or_default()))?;
        Ok(TlsCluster {
            url: format!("postgres://postgres@127.0.0.1:{port}/postgres"),
            bin,
            data,
            owner,
            _dir: dir,
        })
    }
}

fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions and cannot fail.
    unsafe { libc::geteuid() == 0 }
}

impl Drop for TlsCluster {
    fn drop(&mut self) {
        let data = self.data.to_str().unwrap().to_string();
        let _ = run(
            self.owner,
            &self.bin.join("pg_ctl"),
            &["-D", &data, "-m", "immediate", "-w", "stop"],
        );
    }
}
