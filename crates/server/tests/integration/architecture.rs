//! The layout the README draws, checked: no import circles in either
//! crate, `sqlx` named only under `store/`, and nothing in `jobs/` speaks
//! HTTP.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path (`store::sqlite`) to its file, for every `.rs` of the
/// library under `src`.
fn modules(src: &Path) -> BTreeMap<String, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(src).unwrap().with_extension("");
                let mut parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                // `main.rs` is the binary, a crate of its own over the library.
                if parts == ["main"] || parts.first().is_some_and(|p| p == "bin") {
                    continue;
                }
                if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
                    parts.pop();
                }
                out.insert(parts.join("::"), p);
            }
        }
    }
    out
}

/// The source without its `#[cfg(test)] mod tests` (tests may import
/// anything) and without comments.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let text = match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => &text[..i],
        None => &text[..],
    };
    text.lines()
        .map(|l| l.split("//").next().unwrap())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Module -> modules it names through `crate::` or `super::` paths,
/// including `use crate::{a, b::c}` groups, and through the names such a
/// `use` brings in: after `use crate::routes;`, `routes::spaces::create`
/// names `routes::spaces`. A module naming its own parent or child is the
/// module tree, not an import.
fn imports(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mods = modules(src);
    let mut graph = BTreeMap::new();
    for (m, path) in &mods {
        let text = code(path);
        let here: Vec<&str> = if m.is_empty() {
            vec![]
        } else {
            m.split("::").collect()
        };
        let mut targets = BTreeSet::new();
        // Names a `use` binds to a module: the name, the module.
        let mut aliases: Vec<(String, String)> = vec![];
        // Records the module `rest` (from `base`) names; returns it with
        // the name `alias` binds if the path is that module itself.
        let mut resolve =
            |base: Vec<&str>, rest: &str, alias: Option<&str>| -> Option<(String, String)> {
                let mut full: Vec<String> = base.iter().map(|s| s.to_string()).collect();
                full.extend(
                    rest.split("::")
                        .map(|s| s.trim().to_string())
                        .filter(|s| !s.is_empty()),
                );
                for k in (1..=full.len()).rev() {
                    let cand = full[..k].join("::");
                    if mods.contains_key(&cand) {
                        let bound = alias.filter(|_| k == full.len()).map(|name| {
                            let name = name.trim();
                            let name = if name.is_empty() { &full[k - 1] } else { name };
                            (name.to_string(), cand.clone())
                        });
                        let related = cand == *m
                            || m.starts_with(&format!("{cand}::"))
                            || cand.starts_with(&format!("{m}::"));
                        if !related && !cand.is_empty() {
                            targets.insert(cand);
                        }
                        return bound;
                    }
                }
                None
            };
        let parent = here[..here.len().saturating_sub(1)].to_vec();
        for (kw, base) in [("crate::", vec![]), ("super::", parent)] {
            let mut at = 0;
            while let Some(i) = text[at..].find(kw) {
                let start = at + i;
                at = start + kw.len();
                let prev = text[..start].chars().last();
                if prev.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                    continue;
                }
                let rest = &text[at..];
                let used = text[..start].trim_end().ends_with("use");
                // `a as b` binds `b`; a plain `a::b` binds `b` (the empty
                // name stands for the path's last segment).
                let bound = |item: &str| -> Option<String> {
                    used.then(|| item.split(" as ").nth(1).unwrap_or("").to_string())
                };
                let end = rest
                    .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                    .unwrap_or(rest.len());
                // A group, at the root (`crate::{a, b}`) or under a path
                // (`crate::http::{auth, routes}`).
                if let Some(group) = rest[end..].strip_prefix('{') {
                    let prefix = rest[..end].trim_end_matches("::");
                    let inner = &group[..group.find('}').unwrap_or(group.len())];
                    for item in inner.split(',') {
                        let path = item.split(" as ").next().unwrap();
                        // `a::{self}` is `a`.
                        let path = format!("{prefix}::{}", path.trim());
                        let path = path.trim_end_matches("::self");
                        aliases.extend(resolve(base.clone(), path, bound(item).as_deref()));
                    }
                } else {
                    let item = rest[..rest.find(';').unwrap_or(rest.len())].to_string();
                    aliases.extend(resolve(base.clone(), &rest[..end], bound(&item).as_deref()));
                }
            }
        }
        // Paths through the names the `use`s bound.
        for (name, module) in aliases {
            let kw = format!("{name}::");
            let mut at = 0;
            while let Some(i) = text[at..].find(&kw) {
                let start = at + i;
                at = start + kw.len();
                let prev = text[..start].chars().last();
                if prev.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                    continue;
                }
                let rest = &text[at..];
                let end = rest
                    .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                    .unwrap_or(rest.len());
                resolve(module.split("::").collect(), &rest[..end], None);
            }
        }
        graph.insert(m.clone(), targets);
    }
    graph
}

/// Strongly connected components of more than one module (Tarjan).
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Walk<'g> {
        graph: &'g BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'g str, usize>,
        low: BTreeMap<&'g str, usize>,
        stack: Vec<&'g str>,
        on: BTreeSet<&'g str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'g>(w: &mut Walk<'g>, v: &'g str) {
        let i = w.index.len();
        w.index.insert(v, i);
        w.low.insert(v, i);
        w.stack.push(v);
        w.on.insert(v);
        for t in &w.graph[v] {
            if !w.index.contains_key(t.as_str()) {
                visit(w, t);
                let l = w.low[t.as_str()].min(w.low[v]);
                w.low.insert(v, l);
            } else if w.on.contains(t.as_str()) {
                let l = w.index[t.as_str()].min(w.low[v]);
                w.low.insert(v, l);
            }
        }
        if w.low[v] == w.index[v] {
            let mut comp = vec![];
            loop {
                let x = w.stack.pop().unwrap();
                w.on.remove(x);
                comp.push(x.to_string());
                if x == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                w.out.push(comp);
            }
        }
    }
    let mut w = Walk {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: vec![],
        on: BTreeSet::new(),
        out: vec![],
    };
    for v in graph.keys() {
        if !w.index.contains_key(v.as_str()) {
            visit(&mut w, v);
        }
    }
    w.out
}

fn src(krate: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(krate)
        .join("src")
}

#[test]
fn neither_crate_has_an_import_circle() {
    for krate in ["core", "server"] {
        let graph = imports(&src(krate));
        assert!(graph.len() > 10, "{krate}: the scan found its modules");
        assert_eq!(circles(&graph), Vec::<Vec<String>>::new(), "{krate}");
    }
}

#[test]
fn the_circle_finder_finds_a_circle() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let edge = |g: &mut BTreeMap<String, BTreeSet<String>>, a: &str, b: &str| {
        g.entry(a.into()).or_default().insert(b.into());
        g.entry(b.into()).or_default();
    };
    edge(&mut g, "a", "b");
    edge(&mut g, "b", "c");
    edge(&mut g, "c", "a");
    edge(&mut g, "c", "d");
    assert_eq!(circles(&g), vec![vec!["a", "b", "c"]]);
    // And the scan sees real imports: the router imports the state.
    let server = imports(&src("server"));
    assert!(
        server["http::router"].contains("state"),
        "{:?}",
        server["http::router"]
    );
    assert!(server["http::routes::jobs"].contains("jobs::view"));
    // A path through a name a `use` bound: `use crate::routes;` and then
    // `routes::spaces::create` in the router.
    assert!(
        server["http::router"].contains("http::routes::spaces"),
        "{:?}",
        server["http::router"]
    );
}

#[test]
fn sqlx_lives_in_the_store_and_jobs_do_not_speak_http() {
    for (m, path) in modules(&src("server")) {
        let text = code(&path);
        if !m.starts_with("store") {
            assert!(!text.contains("sqlx"), "{m} names sqlx");
        }
        if m.starts_with("jobs") {
            assert!(!text.contains("axum"), "{m} names axum");
        }
    }
    let main = code(&src("server").join("main.rs"));
    assert!(!main.contains("sqlx"), "the binary names sqlx");
}

/// Most lines a source file of either crate (its library, tests, benches
/// and examples) may have: past it a file holds several ideas.
const MOST_LINES: usize = 600;

#[test]
fn no_source_file_is_over_600_lines() {
    let mut long = vec![];
    let mut files = 0;
    for krate in ["core", "server"] {
        let root = src(krate).parent().unwrap().to_path_buf();
        let mut stack: Vec<PathBuf> = ["src", "tests", "benches", "examples"]
            .iter()
            .map(|d| root.join(d))
            .filter(|d| d.is_dir())
            .collect();
        while let Some(dir) = stack.pop() {
            for e in std::fs::read_dir(&dir).unwrap() {
                let path = e.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|x| x == "rs") {
                    files += 1;
                    let lines = std::fs::read_to_string(&path).unwrap().lines().count();
                    if lines > MOST_LINES {
                        long.push(format!("{} ({lines})", path.display()));
                    }
                }
            }
        }
    }
    assert!(files > 100, "the scan found the sources ({files})");
    assert!(long.is_empty(), "over {MOST_LINES} lines: {long:?}");
}

/// Most lines a handler may have: a handler decodes, calls a use case in
/// `service`, and encodes; more is business logic in the transport.
const HANDLER_LINES: usize = 40;

#[test]
fn handlers_only_decode_call_and_encode() {
    let dir = src("server").join("http").join("routes");
    let mut long = vec![];
    let mut handlers = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            if let Some(rest) = l.strip_prefix("pub async fn ") {
                handlers += 1;
                let end = lines[i..].iter().position(|l| *l == "}").unwrap();
                if end + 1 > HANDLER_LINES {
                    let name = rest.split('(').next().unwrap();
                    long.push(format!("{}::{name} ({})", path.display(), end + 1));
                }
            }
        }
    }
    assert!(handlers > 20, "the scan found the handlers ({handlers})");
    assert!(long.is_empty(), "over {HANDLER_LINES} lines: {long:?}");
}

#[test]
fn the_state_reaches_into_no_layer_above_it() {
    let server = imports(&src("server"));
    let above = ["jobs", "service", "http::routes", "http::router", "demo"];
    let reached: Vec<&String> = server["state"]
        .iter()
        .filter(|m| {
            above
                .iter()
                .any(|a| *m == a || m.starts_with(&format!("{a}::")))
        })
        .collect();
    assert!(reached.is_empty(), "state imports {reached:?}");
    // The scan sees what the state does import.
    assert!(server["state"].contains("running"), "{:?}", server["state"]);
}

#[test]
fn the_use_cases_do_not_name_the_transport() {
    let server = imports(&src("server"));
    let named: Vec<(&String, &String)> = server
        .iter()
        .filter(|(m, _)| m.starts_with("service"))
        .flat_map(|(m, ts)| ts.iter().map(move |t| (m, t)))
        .filter(|(_, t)| t.starts_with("http"))
        .collect();
    assert!(named.is_empty(), "{named:?}");
    assert!(server["service::spaces"].contains("tenant"));
}
