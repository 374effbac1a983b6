//! The test database: a fresh SQLite file in a temp directory, or a fresh
//! PostgreSQL database when `MORPHSPACE_TEST_DATABASE` says so.
//!
//! `MORPHSPACE_TEST_DATABASE=postgres` uses the server at
//! `MORPHSPACE_TEST_POSTGRES` (default `postgres://postgres@127.0.0.1:5432/postgres`,
//! trust auth, as on this project's machines). Each test gets a database of
//! its own, named for this process, and dropped when its [`Scratch`] is; one
//! left behind by a process that died is dropped by the next run.

use std::ops::Deref;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Once;

use sqlx::{Connection, Executor, Row};

/// The test server's administrative URL.
pub fn admin_url() -> String {
    std::env::var("MORPHSPACE_TEST_POSTGRES")
        .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into())
}

/// Whether this run puts the suite on PostgreSQL: asked for with
/// `MORPHSPACE_TEST_DATABASE=postgres`, and a server answers. Asked for
/// without one, the run fails under `MORPHSPACE_REQUIRE_TOOLS=1`, and
/// otherwise says SKIPPED and runs on SQLite.
pub fn on_postgres() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| {
        let asked =
            std::env::var("MORPHSPACE_TEST_DATABASE").is_ok_and(|v| v.starts_with("postgres"));
        asked && {
            let up = blocking(async {
                sqlx::PgConnection::connect(&admin_url()).await.map(|_| ())
            })
            .is_ok();
            super::tool_ready(up, "PostgreSQL for MORPHSPACE_TEST_DATABASE=postgres (the suite runs on SQLite instead)")
        }
    })
}

/// A temp directory, and the PostgreSQL database of the test if it has
/// one: both go when this does.
pub struct Scratch {
    dir: tempfile::TempDir,
    postgres: Option<String>,
}

impl From<tempfile::TempDir> for Scratch {
    fn from(dir: tempfile::TempDir) -> Self {
        Scratch {
            dir,
            postgres: None,
        }
    }
}

impl Deref for Scratch {
    type Target = tempfile::TempDir;
    fn deref(&self) -> &tempfile::TempDir {
        &self.dir
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if let Some(url) = self.postgres.take() {
            // WITH (FORCE): an app that was not stopped still holds
            // connections.
            let (_, name) = url.rsplit_once('/').unwrap();
            let sql = format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)");
            let _ = blocking(async move {
                let mut admin = sqlx::PgConnection::connect(&admin_url()).await?;
                admin.execute(sql.as_str()).await.map(|_| ())
            });
        }
    }
}

/// Runs `f` to completion on a runtime of its own, on a thread of its own
/// (so that it may be called from sync code inside a test's runtime).
fn blocking<T: Send + 'static>(f: impl std::future::Future<Output = T> + Send + 'static) -> T {
    std::thread::spawn(move || {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap()
            .block_on(f)
    })
    .join()
    .unwrap()
}

/// A fresh temp directory and a database URL for a test: a SQLite file
/// inside the directory, or a fresh PostgreSQL database (see the module).
pub fn temp_database() -> (Scratch, String) {
    if on_postgres() {
        let (scratch, url) = postgres_database().expect("PostgreSQL for MORPHSPACE_TEST_DATABASE");
        return (scratch, url);
    }
    let dir = tempfile::tempdir().unwrap();
    let database = format!("sqlite://{}", dir.path().join("test.db").display());
    (dir.into(), database)
}

/// A fresh PostgreSQL database on the test server (whatever the run's
/// backend), or `None` when no server answers.
pub fn postgres_database() -> Option<(Scratch, String)> {
    static SWEEP: Once = Once::new();
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    SWEEP.call_once(|| {
        let _ = blocking(sweep_dead_databases());
    });
    let name = format!(
        "morphspace_t_{}_{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    );
    let create = format!("CREATE DATABASE {name}");
    blocking(async move {
        let mut admin = sqlx::PgConnection::connect(&admin_url()).await?;
        admin.execute(create.as_str()).await.map(|_| ())
    })
    .ok()?;
    let (base, _) = admin_url()
        .rsplit_once('/')
        .map(|(b, n)| (b.to_string(), n.to_string()))?;
    let url = format!("{base}/{name}");
    let scratch = Scratch {
        dir: tempfile::tempdir().unwrap(),
        postgres: Some(url.clone()),
    };
    Some((scratch, url))
}

/// Drops the test databases of processes that are gone.
async fn sweep_dead_databases() -> Result<(), sqlx::Error> {
    let mut admin = sqlx::PgConnection::connect(&admin_url()).await?;
    let names: Vec<String> =
        sqlx::query_scalar("SELECT datname FROM pg_database WHERE datname LIKE 'morphspace_t_%'")
            .fetch_all(&mut admin)
            .await?;
    for name in names {
        let pid = name.split('_').nth(2).and_then(|p| p.parse::<u32>().ok());
        let alive = pid.is_some_and(|p| std::path::Path::new(&format!("/proc/{p}")).exists());
        if !alive {
            let _ = admin
                .execute(format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)").as_str())
                .await;
        }
    }
    Ok(())
}

/// Runs `sql` with `$n` parameters bound to `args` on `database` (SQLite or
/// PostgreSQL); the first column of each row, as text.
pub async fn sql(database: &str, sql: &str, args: &[&str]) -> Vec<String> {
    if database.starts_with("postgres") {
        let mut conn = sqlx::PgConnection::connect(database).await.unwrap();
        let mut q = sqlx::query(sql);
        for a in args {
            q = q.bind(*a);
        }
        let rows = q.fetch_all(&mut conn).await.unwrap();
        rows.iter()
            .filter(|r| !r.is_empty())
            .map(|r| r.get::<String, _>(0))
            .collect()
    } else {
        let mut conn = sqlx::SqliteConnection::connect(database).await.unwrap();
        let mut q = sqlx::query(sql);
        for a in args {
            q = q.bind(*a);
        }
        let rows = q.fetch_all(&mut conn).await.unwrap();
        rows.iter()
            .filter(|r| !r.is_empty())
            .map(|r| r.get::<String, _>(0))
            .collect()
    }
}

/// See [`super::TestApp::assert_queue_counted`]; also for a database that
/// several processes shared. One statement, so one snapshot: jobs that
/// end meanwhile cannot make it fail.
pub async fn assert_queue_counted(database: &str) {
    let off = sql(
        database,
        "SELECT tenant || ': ' || CAST(SUM(n) AS TEXT) FROM (
             SELECT tenant, unfinished AS n FROM tenant_queue
             UNION ALL
             SELECT tenant, -1 FROM jobs WHERE status IN ('enqueued', 'processing')) d
         GROUP BY tenant HAVING SUM(n) <> 0 ORDER BY tenant",
        &[],
    )
    .await;
    assert!(
        off.is_empty(),
        "the queue counters against the jobs, kept minus counted: {off:?}"
    );
}

/// Whether `database` is a SQLite URL.
pub fn is_sqlite(database: &str) -> bool {
    database.starts_with("sqlite:")
}

/// SQLite's own check of the file; PostgreSQL keeps its files itself, so
/// there it is `ok` by definition.
pub async fn integrity(database: &str) -> String {
    if is_sqlite(database) {
        sql(database, "PRAGMA integrity_check", &[]).await.remove(0)
    } else {
        "ok".into()
    }
}

/// The store on `database`, opened as the service opens it (to read what
/// a killed process left).
pub async fn open_store(database: &str) -> morphspace_server::store::SharedStore {
    use morphspace_server::store::{postgres::PgStore, sqlite::SqliteStore};
    if is_sqlite(database) {
        std::sync::Arc::new(SqliteStore::open(database).await.unwrap())
    } else {
        std::sync::Arc::new(PgStore::open(database).await.unwrap())
    }
}

/// Another connection holding every write off the given table, until
/// [`Held::release`]: SQLite's `BEGIN EXCLUSIVE` (the whole file), or
/// PostgreSQL's `LOCK TABLE ... EXCLUSIVE` (which still lets reads by).
pub enum Held {
    Sqlite(sqlx::SqliteConnection),
    Postgres(sqlx::PgConnection),
}

/// Takes the lock of [`Held`] on `table`.
pub async fn hold_lock(database: &str, table: &str) -> Held {
    if is_sqlite(database) {
        let mut c = sqlx::SqliteConnection::connect(database).await.unwrap();
        c.execute("BEGIN EXCLUSIVE").await.unwrap();
        Held::Sqlite(c)
    } else {
        let mut c = sqlx::PgConnection::connect(database).await.unwrap();
        c.execute("BEGIN").await.unwrap();
        c.execute(format!("LOCK TABLE {table} IN EXCLUSIVE MODE").as_str())
            .await
            .unwrap();
        Held::Postgres(c)
    }
}

impl Held {
    /// Lets the writes go on.
    pub async fn release(self) {
        match self {
            Held::Sqlite(mut c) => c.execute("ROLLBACK").await.map(|_| ()).unwrap(),
            Held::Postgres(mut c) => c.execute("ROLLBACK").await.map(|_| ()).unwrap(),
        }
    }
}
