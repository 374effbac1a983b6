//! The SSRF guard: deliveries go only to public addresses unless
//! `--webhook-allow-private`. A URL is checked when it is registered (its
//! form, and an address written in it), and every connection is checked
//! after DNS resolution by the client's resolver, which also serves the
//! hosts of redirects; addresses written in a redirect's URL are checked
//! by the redirect policy. So a name that resolves to 127.0.0.1, or a
//! public endpoint that redirects to 169.254.169.254, is refused.

use std::net::{IpAddr, Ipv4Addr, Ipv6Addr, SocketAddr};

use reqwest::dns::{Addrs, Name, Resolve, Resolving};
use reqwest::Url;

/// Longest URL accepted.
pub const MAX_URL: usize = 2048;

/// Whether `ip` is a public unicast address: outside every range of
/// IANA's IPv4 and IPv6 Special-Purpose Address Registries that is not
/// globally reachable (loopback, private, shared, link-local with the cloud
/// metadata address 169.254.169.254, documentation, benchmarking, discard,
/// translation, 6to4, Teredo, ORCHID and the rest of 2001::/23), and not
/// multicast or reserved. IPv6 must also lie in 2000::/3, the only range
/// IANA allocates as global unicast; the one exception is NAT64's
/// well-known prefix 64:ff9b::/96 and the IPv4-mapped ::ffff:0:0/96, each
/// judged by the IPv4 address it carries.
/// Ranges that are globally reachable but special (AS112, AMT) are refused
/// too: no webhook receiver lives there, and refusing is the safe side.
pub fn is_public(ip: IpAddr) -> bool {
    match ip {
        IpAddr::V4(v4) => public_v4(v4),
        IpAddr::V6(v6) => public_v6(v6),
    }
}

fn public_v6(v6: Ipv6Addr) -> bool {
    // ::ffff:0:0/96, IPv4-mapped: the IPv4 address it stands for.
    if let Some(v4) = v6.to_ipv4_mapped() {
        return public_v4(v4);
    }
    let s = v6.segments();
    // 64:ff9b::/96, RFC 6052: the IPv4 address is the last 32 bits.
    if s[0..6] == [0x64, 0xff9b, 0, 0, 0, 0] {
        return public_v4(Ipv4Addr::from(((s[6] as u32) << 16) | s[7] as u32));
    }
    let bits = u128::from(v6);
    let within = |prefix: u128, len: u32| bits >> (128 - len) == prefix >> (128 - len);
    // Global unicast is 2000::/3; everything else (::/8 with loopback,
    // IPv4-mapped and -translated forms, 100::/64 discard, 5f00::/16 SRv6,
    // fc00::/7, fe80::/10, ff00::/8) is not a receiver's address.
    if !within(0x2000 << 112, 3) {
        return false;
    }
    !(within(0x2001 << 112, 23) // IETF protocol assignments: Teredo, benchmarking, ORCHID, ...
        || within(0x2001_0db8 << 96, 32) // documentation
        || within(0x2002 << 112, 16) // 6to4, which embeds any IPv4 address
        || within(0x2620_004f_8000 << 80, 48) // AS112 direct delegation
        || within(0x3fff << 112, 20)) // documentation, RFC 9637
}

fn public_v4(ip: Ipv4Addr) -> bool {
    let [a, b, c, _] = ip.octets();
    !(ip.is_unspecified()
        || ip.is_loopback()
        || ip.is_private()
        || ip.is_link_local()
        || ip.is_broadcast()
        || ip.is_documentation()
        || ip.is_multicast()
        || a == 0
        || (a == 100 && (64..128).contains(&b)) // shared, RFC 6598
        || (a == 192 && b == 0 && c == 0) // IETF protocol assignments
        || (a == 192 && b == 31 && c == 196) // AS112-v4
        || (a == 192 && b == 52 && c == 193) // AMT
        || (a == 192 && b == 88 && c == 99) // 6to4 relay anycast, deprecated
        || (a == 192 && b == 175 && c == 48) // AS112 direct delegation
        || (a == 198 && (b == 18 || b == 19)) // benchmarking
        || a >= 240) // reserved
}

/// Checks a URL's form: absolute http or https with a host, no user
/// information, and (unless `allow_private`) no non-public address
/// written in it. Names are checked when they resolve.
pub fn check_url(url: &str, allow_private: bool) -> Result<Url, String> {
    if url.len() > MAX_URL {
        return Err(format!("at most {MAX_URL} characters"));
    }
    let u = Url::parse(url).map_err(|e| format!("not an absolute URL: {e}"))?;
    if !matches!(u.scheme(), "http" | "https") {
        return Err("the scheme must be http or https".into());
    }
    if !u.username().is_empty() || u.password().is_some() {
        return Err("credentials in the URL are not accepted; use the signature".into());
    }
    check_host(&u, allow_private)?;
    Ok(u)
}

/// The host of `u`, refused when it is a non-public address literal.
pub fn check_host(u: &Url, allow_private: bool) -> Result<(), String> {
    let ip = match u.host() {
        None => return Err("the URL has no host".into()),
        Some(url::Host::Domain(_)) => return Ok(()),
        Some(url::Host::Ipv4(v4)) => IpAddr::V4(v4),
        Some(url::Host::Ipv6(v6)) => IpAddr::V6(v6),
    };
    if allow_private || is_public(ip) {
        Ok(())
    } else {
        Err(refused(ip))
    }
}

fn refused(ip: IpAddr) -> String {
    format!("{ip} is not a public address (loopback, private, link-local or reserved); --webhook-allow-private lifts this")
}

/// A delivery the guard refused: its address is not public, and will not
/// be on a retry. Its text names no address, so that a tenant does not
/// learn how the service's names resolve.
#[derive(Debug, Clone, Copy)]
pub struct Refused;

impl Refused {
    /// What a delivery's `last_error` says of it.
    pub const TEXT: &'static str =
        "refused: a private address (loopback, private, link-local or reserved); --webhook-allow-private lifts this";
}

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(Self::TEXT)
    }
}

impl std::error::Error for Refused {}

/// Whether the guard's refusal is among the causes of `e`.
pub fn refused_in(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut cause = Some(e);
    while let Some(c) = cause {
        if c.is::<Refused>() {
            return true;
        }
        cause = c.source();
    }
    false
}

/// The delivery client's resolver: the system's, keeping only public
/// addresses, and failing with [`Refused`] when none is left.
#[derive(Debug, Clone, Copy)]
pub struct PublicOnly;

impl Resolve for PublicOnly {
    fn resolve(&self, name: Name) -> Resolving {
        Box::pin(async move {
            let host = name.as_str().to_string();
            let all: Vec<SocketAddr> = tokio::net::lookup_host((host.as_str(), 0)).await?.collect();
            let public: Vec<SocketAddr> =
                all.iter().copied().filter(|a| is_public(a.ip())).collect();
            if public.is_empty() {
                if all.is_empty() {
                    return Err(format!("{host} resolves to no address").into());
                }
                return Err(Box::new(Refused) as Box<dyn std::error::Error + Send + Sync>);
            }
            let addrs: Addrs = Box::new(public.into_iter());
            Ok(addrs)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn public_and_non_public_addresses() {
        for ip in [
            "127.0.0.1",
            "10.1.2.3",
            "172.16.0.1",
            "172.31.255.255",
            "192.168.1.1",
            "169.254.169.254",
            "100.64.0.1",
            "0.0.0.0",
            "255.255.255.255",
            "224.0.0.1",
            "240.0.0.1",
            "192.0.0.8",
            "198.18.0.1",
            "192.0.2.1",
            "::1",
            "::",
            "fe80::1",
            "fd00:ec2::254",
            "fc00::1",
            "ff02::1",
            "::ffff:127.0.0.1",
            "::ffff:10.0.0.1",
            "64:ff9b::a9fe:a9fe",
            "2001:db8::1",
            // IPv4 loopback embedded in IPv6 forms other than the mapped one.
            "::ffff:0:127.0.0.1",
            "::127.0.0.1",
            "2002:7f00:1::",
            "64:ff9b:1::7f00:1",
            // Reserved or special-purpose IPv6 ranges.
            "2001::1",
            "2001:2::1",
            "2001:20::1",
            "100::1",
            "5f00::1",
            "3fff::1",
            "4000::1",
            "::2",
            "192.88.99.1",
            "192.31.196.1",
        ] {
            assert!(!is_public(ip.parse().unwrap()), "{ip} is not public");
        }
        for ip in [
            "8.8.8.8",
            "1.1.1.1",
            "172.32.0.1",
            "100.128.0.1",
            "198.20.0.1",
            "2606:4700::1111",
            "::ffff:8.8.8.8",
            "64:ff9b::808:808",
            "2a00:1450:4001::200e",
            "2001:4860:4860::8888",
        ] {
            assert!(is_public(ip.parse().unwrap()), "{ip} is public");
        }
    }

    #[test]
    fn urls_are_checked_for_their_form_and_their_address_literals() {
        assert!(check_url("https://example.com/hook", false).is_ok());
        assert!(check_url("http://8.8.8.8:8080/x", false).is_ok());
        for bad in [
            "ftp://example.com/",
            "example.com/hook",
            "http://user:pw@example.com/",
            "http://127.0.0.1/",
            "http://[::1]:80/",
            "http://169.254.169.254/latest/meta-data",
            "http://0x7f000001/",
            "http://2130706433/",
        ] {
            assert!(check_url(bad, false).is_err(), "{bad}");
        }
        assert!(check_url("http://127.0.0.1:9/", true).is_ok());
        assert!(check_url(&format!("https://e.com/{}", "a".repeat(MAX_URL)), true).is_err());
    }
}
