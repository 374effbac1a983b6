//! Content negotiation (RFC 9110, 12.5.1) for the operations with several
//! renditions: synthesis and animation answer JSON, their canonical form,
//! or the one media type of the space's kind. `?format=` and the dedicated
//! routes (`.../synthesize/png`) name a rendition outright; `Accept` chooses
//! one otherwise.

/// One range of an `Accept` header: `type/subtype` (either may be `*`) and
/// its weight.
struct Range<'a> {
    kind: &'a str,
    sub: &'a str,
    q: f64,
}

/// The ranges of an `Accept` value; a range whose `q` does not parse is
/// dropped, as one that cannot be honoured.
fn ranges(accept: &str) -> Vec<Range<'_>> {
    accept
        .split(',')
        .filter_map(|part| {
            let mut params = part.split(';');
            let (kind, sub) = params.next()?.trim().split_once('/')?;
            let mut q = 1.0;
            for p in params {
                if let Some((k, v)) = p.split_once('=') {
                    if k.trim().eq_ignore_ascii_case("q") {
                        q = v
                            .trim()
                            .parse::<f64>()
                            .ok()
                            .filter(|q| (0.0..=1.0).contains(q))?;
                    }
                }
            }
            Some(Range {
                kind: kind.trim(),
                sub: sub.trim(),
                q,
            })
        })
        .collect()
}

/// The weight `accept` gives `media` and how specific the range that gave
/// it is (2 exact, 1 `type/*`, 0 `*/*`): the most specific matching range
/// decides, as RFC 9110 says; `None` where no range matches.
fn weight(ranges: &[Range<'_>], media: &str) -> Option<(f64, u8)> {
    let (kind, sub) = media.split_once('/')?;
    ranges
        .iter()
        .filter_map(|r| {
            let specific = if r.kind == "*" && r.sub == "*" {
                0
            } else if r.kind.eq_ignore_ascii_case(kind) && r.sub == "*" {
                1
            } else if r.kind.eq_ignore_ascii_case(kind) && r.sub.eq_ignore_ascii_case(sub) {
                2
            } else {
                return None;
            };
            Some((r.q, specific))
        })
        .max_by_key(|&(_, s)| s)
}

/// True for a problem details type (RFC 9457: `application/problem+json`,
/// `+xml`): it says how errors may come, not which success is wanted.
fn is_problem(r: &Range<'_>) -> bool {
    r.kind.eq_ignore_ascii_case("application")
        && r.sub
            .get(..8)
            .is_some_and(|p| p.eq_ignore_ascii_case("problem+"))
}

/// The offer `accept` prefers, by weight, then by the specificity of the
/// range that matched it (a client naming `image/png` beside `*/*` means
/// PNG), then by order (the canonical rendition first). No header, or one
/// whose acceptable ranges are all problem types (openapi-generator's
/// clients send `Accept: application/problem+json` where an operation's
/// errors are problems), takes the first offer, as RFC 9110 lets a server
/// disregard an `Accept` it cannot satisfy. `None` means an `Accept` that
/// names other types and none of the offers (a 406).
pub fn choose<'a>(accept: Option<&str>, offers: &[(&'a str, &str)]) -> Option<&'a str> {
    let Some(accept) = accept.filter(|a| !a.trim().is_empty()) else {
        return offers.first().map(|o| o.0);
    };
    let ranges = ranges(accept);
    let named: Vec<&Range<'_>> = ranges.iter().filter(|r| r.q > 0.0).collect();
    let problems_only = !named.is_empty() && named.iter().all(|r| is_problem(r));
    let mut best: Option<(&'a str, f64, u8)> = None;
    for &(name, media) in offers {
        let Some((q, specific)) = weight(&ranges, media) else {
            continue;
        };
        let better = match best {
            None => true,
            Some((_, bq, bs)) => q > bq || (q == bq && specific > bs),
        };
        if q > 0.0 && better {
            best = Some((name, q, specific));
        }
    }
    match best {
        Some(b) => Some(b.0),
        None if problems_only => offers.first().map(|o| o.0),
        None => None,
    }
}

#[cfg(test)]
mod tests {
    use super::choose;

    const OFFERS: &[(&str, &str)] = &[("json", "application/json"), ("png", "image/png")];

    #[test]
    fn accept_chooses_by_weight_then_specificity_then_order() {
        let cases = [
            (None, Some("json")),
            (Some(""), Some("json")),
            (Some("*/*"), Some("json")),
            (Some("image/png"), Some("png")),
            (Some("IMAGE/PNG"), Some("png")),
            (Some("image/*"), Some("png")),
            (Some("image/png, */*"), Some("png")),
            (Some("image/png;q=0.5, application/json"), Some("json")),
            (Some("application/json;q=0.2, image/*;q=0.4"), Some("png")),
            (
                Some("text/html,application/xhtml+xml,*/*;q=0.8"),
                Some("json"),
            ),
            (Some("image/png;q=0, */*"), Some("json")),
            (Some("model/obj"), None),
            (Some("image/png;q=0"), None),
            (Some("image/png;q=x"), None),
            (Some("nonsense"), None),
            (Some("application/problem+json"), Some("json")),
            (Some("Application/Problem+XML;q=0.5"), Some("json")),
            (
                Some("application/problem+json, image/png;q=0"),
                Some("json"),
            ),
            (Some("application/problem+json;q=0"), None),
            (Some("application/problem+json, model/obj"), None),
            (Some("image/png, application/problem+json"), Some("png")),
        ];
        for (accept, want) in cases {
            assert_eq!(choose(accept, OFFERS), want, "Accept: {accept:?}");
        }
    }

    #[test]
    fn a_dedicated_route_answers_its_one_type_to_a_problem_accept() {
        let png = &[("png", "image/png")];
        assert_eq!(choose(Some("application/problem+json"), png), Some("png"));
        assert_eq!(choose(Some("application/json"), png), None);
    }
}
