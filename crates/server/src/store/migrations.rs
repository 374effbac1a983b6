//! The migrations of each backend, embedded by `build.rs` and read as
//! `sqlx::migrate!` reads a directory: `<version>_<description>.sql`, the
//! description with `_` as spaces, the checksum of the text (so a database
//! migrated by an earlier build stays valid), and `-- no-transaction` as
//! the first line to run outside a transaction.

use std::borrow::Cow;

use futures_util::future::BoxFuture;
use sqlx::error::BoxDynError;
use sqlx::migrate::{Migration, MigrationSource, MigrationType, Migrator};

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/migrations.rs"));
}

pub use embedded::{POSTGRES, SQLITE};

/// Embedded migration files: (file name, text), in order.
#[derive(Debug)]
pub struct Embedded(pub &'static [(&'static str, &'static str)]);

impl MigrationSource<'static> for Embedded {
    fn resolve(self) -> BoxFuture<'static, Result<Vec<Migration>, BoxDynError>> {
        Box::pin(async move { self.migrations() })
    }
}

impl Embedded {
    fn migrations(&self) -> Result<Vec<Migration>, BoxDynError> {
        self.0
            .iter()
            .map(|&(name, sql)| {
                let (version, rest) = name
                    .split_once('_')
                    .ok_or_else(|| format!("{name}: not <version>_<description>.sql"))?;
                let description = rest.trim_end_matches(".sql").replace('_', " ");
                Ok(Migration::new(
                    version.parse()?,
                    Cow::Owned(description),
                    MigrationType::Simple,
                    Cow::Borrowed(sql),
                    sql.starts_with("-- no-transaction"),
                ))
            })
            .collect()
    }

    /// A migrator of these migrations.
    pub async fn migrator(self) -> Result<Migrator, sqlx::migrate::MigrateError> {
        Migrator::new(self).await
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `sqlx::migrate!` reads from the directory, read again here
    /// with sqlx's own resolver.
    async fn from_directory(backend: &str) -> Vec<Migration> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../migrations")
            .join(backend);
        Migrator::new(dir.as_path())
            .await
            .expect("the directory")
            .iter()
            .cloned()
            .collect()
    }

    #[tokio::test]
    async fn the_embedded_migrations_are_sqlx_s_reading_of_the_directory() {
        for (backend, files) in [("sqlite", SQLITE), ("postgres", POSTGRES)] {
            let want = from_directory(backend).await;
            let got = Embedded(files).migrations().expect("embedded");
            assert_eq!(got.len(), want.len(), "{backend}");
            assert!(!got.is_empty(), "{backend}");
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(g.version, w.version, "{backend}");
                assert_eq!(g.description, w.description, "{backend} {}", w.version);
                assert_eq!(g.checksum, w.checksum, "{backend} {}", w.version);
                assert_eq!(g.no_tx, w.no_tx, "{backend} {}", w.version);
                assert_eq!(
                    g.migration_type, w.migration_type,
                    "{backend} {}",
                    w.version
                );
            }
        }
    }
}
