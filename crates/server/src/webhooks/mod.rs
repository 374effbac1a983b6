//! Signed webhooks (the Standard Webhooks specification): the delivery
//! loop, which takes due deliveries from the outbox, signs them and POSTs
//! them, with retries. The outbox itself is written by the database in the
//! transaction that ends a job (see the migrations), so every replica's
//! loop may deliver any event, and an event survives any crash.
//!
//! Delivery is at least once: a replica killed mid-attempt leaves the
//! delivery leased until its lease expires, then any replica attempts it
//! again, with the same `webhook-id`, so receivers deduplicate by it.

pub mod guard;

use std::sync::Arc;
use std::time::Duration;

use rand::Rng;
use reqwest::redirect;
use standardwebhooks::Webhook;
use tokio::sync::watch;
use tokio::task::JoinSet;

use crate::clock::unix_now;
use crate::state::AppState;
use crate::store::{DueDelivery, Settled, Signal};

/// Events an endpoint may subscribe to.
pub const EVENTS: [&str; 3] = ["job.succeeded", "job.failed", "job.canceled"];
/// Attempts in flight per replica; one tenant holds at most half of them,
/// and one endpoint four (`store::sql::webhooks`'s lease).
pub const IN_FLIGHT: usize = 16;
/// How often the loop looks for due deliveries while there are some: a
/// job's end is signalled (by any replica), and this replica's retries
/// fall due at known times, but another replica's retries and lost signals
/// are found only by looking. An idle loop looks half as often each time
/// it finds nothing, down to every `IDLE_POLL`, so an idle service hardly
/// touches the database.
const POLL: Duration = Duration::from_millis(200);
const IDLE_POLL: Duration = Duration::from_secs(5);
/// An attempt's time limit; the lease outlasts it.
const ATTEMPT_TIMEOUT: Duration = Duration::from_secs(10);
const LEASE_SECONDS: f64 = 60.0;
/// Redirects followed (each one's target checked by the guard); the next
/// one ends the attempt.
const MAX_REDIRECTS: usize = 3;
/// Backoff of the first retry; it doubles, up to `MAX_BACKOFF`, each with
/// a jitter of +-50% so that retries of many deliveries spread out.
const FIRST_BACKOFF: f64 = 1.0;
const MAX_BACKOFF: f64 = 3600.0;

/// Bytes of a signing key: what the service makes, and the least it takes.
const SECRET_BYTES: usize = 32;
const MIN_SECRET_BYTES: usize = 24;

/// A new signing secret: `whsec_` and the base64 of 32 bytes from the
/// OS's random source.
pub fn new_secret() -> String {
    use base64::Engine;
    use rand::RngCore;
    let mut key = [0u8; SECRET_BYTES];
    rand::rngs::OsRng.fill_bytes(&mut key);
    format!(
        "whsec_{}",
        base64::engine::general_purpose::STANDARD.encode(key)
    )
}

/// Checks a secret a client gives: `whsec_` and the base64 of a key of at
/// least 24 bytes, not one byte repeated. Randomness cannot be seen in a
/// key; these refuse the keys that are plainly not random.
pub fn check_secret(s: &str) -> Result<(), String> {
    use base64::Engine;
    let key = s
        .strip_prefix("whsec_")
        .and_then(|k| base64::engine::general_purpose::STANDARD.decode(k).ok())
        .filter(|_| Webhook::new(s).is_ok())
        .ok_or("expected `whsec_` and the base64 of a key")?;
    if key.len() < MIN_SECRET_BYTES {
        return Err(format!(
            "the key is {} bytes; give at least {MIN_SECRET_BYTES} random bytes (or none, and one is made)",
            key.len()
        ));
    }
    if key.iter().all(|&b| b == key[0]) {
        return Err("the key is one byte repeated; give random bytes".into());
    }
    Ok(())
}

/// The delivery client: no proxy from the environment, redirects bounded
/// and checked, and (unless private addresses are allowed) every name
/// resolved through the guard.
fn client(allow_private: bool) -> reqwest::Result<reqwest::Client> {
    let policy = redirect::Policy::custom(move |attempt| {
        // `previous` holds every URL requested so far, the first one too.
        let followed = attempt.previous().len().saturating_sub(1);
        match redirect_refusal(attempt.url(), followed, allow_private) {
            None => attempt.follow(),
            Some(why) => attempt.error(why),
        }
    });
    let mut b = reqwest::Client::builder()
        .no_proxy()
        .redirect(policy)
        .timeout(ATTEMPT_TIMEOUT)
        .connect_timeout(Duration::from_secs(5))
        .user_agent(concat!("morphspace-webhooks/", env!("CARGO_PKG_VERSION")));
    if !allow_private {
        b = b.dns_resolver(Arc::new(guard::PublicOnly));
    }
    b.build()
}

/// Why a redirect to `to`, after `hops` redirects were followed, is not
/// followed. A
/// name in it is checked when it resolves (by the guard's resolver).
/// A refused address is the guard's [`guard::Refused`], so that the
/// attempt fails for good, as one refused after DNS does.
fn redirect_refusal(
    to: &reqwest::Url,
    hops: usize,
    allow_private: bool,
) -> Option<Box<dyn std::error::Error + Send + Sync>> {
    if hops >= MAX_REDIRECTS {
        return Some(format!("more than {MAX_REDIRECTS} redirects").into());
    }
    if !matches!(to.scheme(), "http" | "https") {
        return Some(format!("redirected to a {} URL", to.scheme()).into());
    }
    guard::check_host(to, allow_private)
        .err()
        .map(|_| Box::new(guard::Refused) as Box<dyn std::error::Error + Send + Sync>)
}

/// Delivers due deliveries until `stop` turns true. Attempts in flight
/// then are dropped: their leases expire and they are attempted again.
pub async fn run(state: Arc<AppState>, mut stop: watch::Receiver<bool>) {
    let client = match client(state.config.webhook_allow_private) {
        Ok(c) => c,
        Err(e) => {
            tracing::error!(error = %e, "no webhook client; webhooks are not delivered");
            return;
        }
    };
    let mut signals = state.store.subscribe();
    let mut attempts = JoinSet::new();
    // A short retention (tests) is pruned as often as it makes sense to.
    let every = Duration::from_secs_f64((state.config.webhook_retention / 4.0).clamp(0.5, 60.0));
    let mut prune = tokio::time::interval(every);
    let mut wait = POLL;
    let mut signalled = true;
    // The earliest retry this replica scheduled (seconds since the epoch).
    let mut retry_at = f64::INFINITY;
    loop {
        if *stop.borrow() {
            break;
        }
        let room = IN_FLIGHT - attempts.len();
        if room > 0 {
            if retry_at <= unix_now() {
                retry_at = f64::INFINITY;
            }
            match state
                .store
                .claim_deliveries(unix_now() + LEASE_SECONDS, room)
                .await
            {
                Ok(due) if due.is_empty() => wait = (wait * 2).min(IDLE_POLL),
                Ok(due) => {
                    wait = POLL;
                    for d in due {
                        attempts.spawn(attempt(state.clone(), client.clone(), d));
                    }
                }
                Err(e) => tracing::warn!(error = %e, "could not look for webhook deliveries"),
            }
        }
        let until_retry = Duration::from_secs_f64((retry_at - unix_now()).clamp(0.0, 3600.0));
        tokio::select! {
            _ = tokio::time::sleep(wait.min(until_retry)) => {}
            Some(done) = attempts.join_next() => {
                if let Ok(Some(at)) = done {
                    retry_at = retry_at.min(at);
                }
                wait = POLL;
            }
            s = signals.recv(), if signalled => {
                // A job ended somewhere (or signals were lost): its events
                // are in the outbox now.
                match s {
                    Some(Signal::Changed(_) | Signal::Canceled(_) | Signal::Resync) => wait = POLL,
                    Some(_) => {}
                    None => signalled = false,
                }
            }
            _ = prune.tick() => {
                let before = unix_now() - state.config.webhook_retention;
                match state.store.prune_deliveries(before).await {
                    Ok(n) if n > 0 => tracing::debug!(pruned = n, "settled webhook deliveries deleted"),
                    Ok(_) => {}
                    Err(e) => tracing::warn!(error = %e, "could not prune webhook deliveries"),
                }
            }
            _ = stop.changed() => {}
        }
    }
    attempts.abort_all();
}

/// One attempt at a delivery, and its record; the time of its retry, if
/// one is due.
async fn attempt(state: Arc<AppState>, client: reqwest::Client, d: DueDelivery) -> Option<f64> {
    let sent = match guard::check_url(&d.url, state.config.webhook_allow_private) {
        // Checked again here: an endpoint registered under
        // --webhook-allow-private keeps its URL after the flag is dropped.
        Err(_) => Sent::Refused,
        Ok(_) => post(&client, &d).await,
    };
    let settled = match sent {
        Sent::Delivered(code) => Settled::Delivered { code },
        // What the guard refuses it refuses on every retry: failed at once.
        Sent::Refused => Settled::Failed {
            code: None,
            error: guard::Refused::TEXT.into(),
        },
        Sent::NotDelivered { code, error } => {
            let at = unix_now() + backoff(d.attempts + 1);
            if at > d.created_unix + state.config.webhook_retry_seconds {
                Settled::Failed { code, error }
            } else {
                Settled::Retry { code, error, at }
            }
        }
    };
    if let Settled::Failed { code, error } = &settled {
        tracing::warn!(delivery = %d.id, ?code, %error, "webhook delivery failed for good");
    }
    let retry = match settled {
        Settled::Retry { at, .. } => Some(at),
        _ => None,
    };
    let disable_after = state.config.webhook_disable_after;
    if let Err(e) = state
        .store
        .settle_delivery(&d, settled, disable_after)
        .await
    {
        // The lease expires and the delivery is attempted again.
        tracing::warn!(delivery = %d.id, error = %e, "could not record a webhook attempt");
    }
    retry
}

/// How an attempt's POST ended.
enum Sent {
    /// A 2xx answer, with its status.
    Delivered(i64),
    /// Another answer (its status) or none, and why it did not count.
    NotDelivered { code: Option<i64>, error: String },
    /// The guard refused the address (after DNS, or a redirect's).
    Refused,
}

/// POSTs the delivery, signed.
async fn post(client: &reqwest::Client, d: &DueDelivery) -> Sent {
    let ts = unix_now() as i64;
    let signature = Webhook::new(&d.secret).and_then(|w| w.sign(&d.id, ts, d.payload.as_bytes()));
    let signature = match signature {
        Ok(s) => s,
        Err(e) => {
            return Sent::NotDelivered {
                code: None,
                error: format!("the signing secret does not read: {e}"),
            }
        }
    };
    let sent = client
        .post(&d.url)
        .header("content-type", "application/json")
        .header(standardwebhooks::HEADER_WEBHOOK_ID, &d.id)
        .header(standardwebhooks::HEADER_WEBHOOK_TIMESTAMP, ts.to_string())
        .header(standardwebhooks::HEADER_WEBHOOK_SIGNATURE, signature)
        .body(d.payload.clone())
        .send()
        .await;
    match sent {
        Ok(r) if r.status().is_success() => Sent::Delivered(r.status().as_u16() as i64),
        Ok(r) => Sent::NotDelivered {
            code: Some(r.status().as_u16() as i64),
            error: format!("answered {}", r.status()),
        },
        Err(e) if guard::refused_in(&e) => Sent::Refused,
        Err(e) => Sent::NotDelivered {
            code: None,
            error: error_chain(&e),
        },
    }
}

/// An error with its causes (the guard's refusal is a cause of reqwest's
/// connect error).
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cause = c.source();
    }
    s
}

/// Seconds before attempt `n + 1`, after `n` attempts failed.
fn backoff(failed: i64) -> f64 {
    let base = (FIRST_BACKOFF * 2f64.powi((failed - 1).clamp(0, 30) as i32)).min(MAX_BACKOFF);
    base * rand::thread_rng().gen_range(0.5..1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backoff_doubles_with_jitter_up_to_its_cap() {
        for n in 1..40 {
            let b = backoff(n);
            let base = (2f64.powi(n as i32 - 1)).min(MAX_BACKOFF);
            assert!(b >= 0.5 * base && b < 1.5 * base, "{n}: {b}");
        }
    }

    #[test]
    fn redirects_are_bounded_and_checked() {
        let url = |u: &str| reqwest::Url::parse(u).unwrap();
        assert!(redirect_refusal(&url("https://example.com/b"), 0, false).is_none());
        for (to, hops) in [
            ("http://169.254.169.254/latest/meta-data", 0),
            ("http://127.0.0.1:8080/", 1),
            ("http://[fd00::1]/", 0),
            ("file:///etc/passwd", 0),
            ("https://example.com/c", MAX_REDIRECTS),
        ] {
            assert!(redirect_refusal(&url(to), hops, false).is_some(), "{to}");
        }
        assert!(redirect_refusal(&url("http://127.0.0.1/"), 0, true).is_none());
    }

    #[test]
    fn weak_secrets_are_refused() {
        use base64::Engine;
        let b64 = |k: &[u8]| {
            format!(
                "whsec_{}",
                base64::engine::general_purpose::STANDARD.encode(k)
            )
        };
        for weak in [
            "whsec_".to_string(),
            "whsec_AA==".into(),
            "whsec_not base64!".into(),
            "nope".into(),
            b64(&[7; 23]),
            b64(&[0; 32]),
        ] {
            assert!(check_secret(&weak).is_err(), "{weak}");
        }
        let mut key: Vec<u8> = (0..24).collect();
        assert!(check_secret(&b64(&key)).is_ok());
        key.truncate(23);
        assert!(check_secret(&b64(&key)).is_err());
        assert!(check_secret(&new_secret()).is_ok());
    }

    #[test]
    fn secrets_are_standard_webhooks_keys() {
        let s = new_secret();
        assert!(s.starts_with("whsec_"));
        assert_ne!(s, new_secret());
        let w = Webhook::new(&s).unwrap();
        assert!(w.sign("msg_1", 1, b"{}").unwrap().starts_with("v1,"));
    }
}
