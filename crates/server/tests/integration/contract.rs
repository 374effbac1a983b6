//! The contract: the served openapi.yaml against the router's routes, the
//! table of error codes, and the validator the other tests lean on.

use morphspace_server::problem::ErrorCode;
use serde_json::{json, Value};

use crate::common::spawn_app;

/// The explorer's and the API reference's pages and assets: HTML and
/// scripts for browsers, outside the JSON API the spec describes.
fn is_explorer(path: &str) -> bool {
    path == "/" || path.starts_with("/ui/") || path == "/docs" || path.starts_with("/docs/")
}

#[tokio::test]
async fn every_route_is_in_the_served_spec_and_every_spec_path_is_routed() {
    let app = spawn_app(0).await;
    let r = app
        .client
        .get(format!("{}/openapi.yaml", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let served: serde_yaml::Value = serde_yaml::from_str(&r.text().await.unwrap()).unwrap();
    let served: Value = serde_json::to_value(served).unwrap();
    assert!(served["openapi"].as_str().unwrap().starts_with("3."));
    let methods = ["get", "post", "put", "patch", "delete"];
    let mut in_spec: Vec<(String, String)> = Vec::new();
    for (path, item) in served["paths"].as_object().unwrap() {
        for m in methods {
            if item.get(m).is_some() {
                in_spec.push((path.clone(), m.to_string()));
            }
        }
    }
    let routes = &app.server.as_ref().unwrap().routes;
    let mut routed: Vec<(String, String)> = routes
        .iter()
        .filter(|(p, _)| !is_explorer(p))
        .flat_map(|(p, ms)| ms.iter().map(move |m| (p.to_string(), m.to_string())))
        .collect();
    in_spec.sort();
    routed.sort();
    assert_eq!(routed, in_spec, "routes and spec paths differ");

    // The table of routes is what the router answers: each declared method
    // reaches a handler, any other is 405.
    for (path, declared) in routes {
        let concrete = path
            .replace("{id}", "00000000-0000-0000-0000-000000000000")
            .replace("{index}", "0");
        for m in methods {
            let method = reqwest::Method::from_bytes(m.to_uppercase().as_bytes()).unwrap();
            let r = app
                .client
                .request(method, format!("{}{concrete}", app.url))
                .header("content-type", "application/json")
                .body("{}")
                .send()
                .await
                .unwrap();
            let status = r.status().as_u16();
            let code = if status >= 400 {
                r.json::<Value>().await.ok().map(|p| p["code"].clone())
            } else {
                None
            };
            if declared.contains(&m) {
                assert!(
                    status != 405 && code != Some(json!("route_not_found")),
                    "{m} {path}: {status} {code:?}"
                );
            } else {
                assert_eq!(
                    (status, code),
                    (405, Some(json!("method_not_allowed"))),
                    "{m} {path}"
                );
            }
        }
    }
    let r = app.get_raw("/nowhere").await;
    assert_eq!(r.status(), 404);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["code"], "route_not_found");
    app.stop().await;
}

/// Each method's options in the spec are the ones the service takes, and
/// each default the spec gives is the one it applies (the spec once said
/// max_cycles 25 while it ran 5, and gave every method every option, so
/// generated clients sent options that the service refused).
#[test]
fn each_methods_options_in_the_spec_are_the_services_with_its_defaults() {
    use morphspace_core::Method;
    let spec = crate::common::spec::Spec::load();
    let schemas = &spec.doc()["components"]["schemas"];
    let o = morphspace_core::analysis::Options::default();
    let ours = json!({
        "tolerance": o.tolerance,
        "max_evaluations": o.max_evaluations,
        "max_cycles": o.max_cycles,
        "refine": o.refine,
        "cooling": o.cooling,
        "seed": o.seed,
        "range": [o.range.0, o.range.1],
        "restarts": o.restarts,
    });
    // The variants, by the `method` each holds as a const.
    let variants: Vec<&Value> = schemas["AnalysisRequest"]["oneOf"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| &schemas[r["$ref"].as_str().unwrap().rsplit('/').next().unwrap()])
        .collect();
    let mut defaults = 0;
    for method in [
        Method::LeastSquares,
        Method::Projection,
        Method::Cyclic,
        Method::Annealing,
        Method::GaussNewton,
    ] {
        let name = method.as_str();
        let variant = variants
            .iter()
            .find(|v| v["properties"]["method"]["const"] == json!(name))
            .unwrap_or_else(|| panic!("no AnalysisRequest variant for {name}"));
        let options = variant["properties"]["options"]["anyOf"][0]["$ref"]
            .as_str()
            .unwrap();
        let options = &schemas[options.rsplit('/').next().unwrap()];
        let props = options["properties"]
            .as_object()
            .cloned()
            .unwrap_or_default();
        let mut in_spec: Vec<&str> = props.keys().map(String::as_str).collect();
        let mut taken = morphspace_server::codec::options::allowed(method).to_vec();
        in_spec.sort();
        taken.sort();
        assert_eq!(
            in_spec, taken,
            "{name}: the spec's options and the service's"
        );
        for (option, schema) in &props {
            let Some(default) = schema.get("default") else {
                continue;
            };
            let want = &ours[option];
            assert!(
                !want.is_null(),
                "{name}.{option}: a spec default the service lacks"
            );
            let same = match (default.as_f64(), want.as_f64()) {
                (Some(a), Some(b)) => a == b,
                _ => {
                    serde_json::from_value::<Vec<f64>>(default.clone()).ok()
                        == serde_json::from_value::<Vec<f64>>(want.clone()).ok()
                        || default == want
                }
            };
            assert!(
                same,
                "{name}.{option}: the spec says {default}, the service {want}"
            );
            defaults += 1;
        }
    }
    // Cyclic 4, annealing 6, gauss_newton 3 (max_seconds and the initial
    // temperature depend on the service's cap and on the data).
    assert_eq!(defaults, 13);
}

/// Redocly's lint of the committed spec, by the committed ruleset
/// (redocly.yaml: recommended, warnings as errors), is clean.
#[test]
fn the_spec_passes_its_lint() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let redocly = format!("{root}/tests/web/node_modules/.bin/redocly");
    if !crate::common::tool_ready(
        std::path::Path::new(&redocly).exists(),
        "@redocly/cli (npm ci --prefix tests/web)",
    ) {
        return;
    }
    let out = std::process::Command::new(redocly)
        .args(["lint", "openapi.yaml", "--format", "stylish"])
        .current_dir(root)
        .env("REDOCLY_TELEMETRY", "off")
        .env("REDOCLY_SUPPRESS_UPDATE_NOTICE", "true")
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "redocly lint:\n{said}");
    assert!(said.contains("Your API description is valid"), "{said}");
}

/// The committed spec validates against the OAS 3.1 meta-schema as
/// openapi-spec-validator (0.9.0, python-openapi) checks it: what
/// openapi-core loads by default and what orval and other generators
/// check before they generate. Redocly's lint does not catch everything it
/// does (a link parameter given as a number, once).
#[test]
fn the_spec_is_valid_openapi_3_1() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let ready = std::process::Command::new("python3")
        .args(["-c", "import openapi_spec_validator"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !crate::common::tool_ready(
        ready,
        "openapi-spec-validator (pip install -r clients/python/requirements.txt)",
    ) {
        return;
    }
    let out = std::process::Command::new("python3")
        .args([
            "-c",
            "import sys, yaml; from openapi_spec_validator import validate, OpenAPIV31SpecValidator; \
             validate(yaml.safe_load(open(sys.argv[1])), cls=OpenAPIV31SpecValidator); print('valid')",
            "openapi.yaml",
        ])
        .current_dir(root)
        .output()
        .unwrap();
    assert!(
        out.status.success() && String::from_utf8_lossy(&out.stdout).contains("valid"),
        "openapi-spec-validator:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_error_codes_are_the_specs_enum() {
    let spec = crate::common::spec::Spec::load();
    let code = &spec.doc()["components"]["schemas"]["Problem"]["properties"]["code"];
    let mut in_spec: Vec<&str> = code["enum"]
        .as_array()
        .expect("Problem.code has an enum")
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let mut table: Vec<&str> = ErrorCode::ALL.iter().map(|c| c.as_str()).collect();
    in_spec.sort();
    table.sort();
    assert_eq!(table, in_spec);
    // Each code's status is named beside it in the description.
    let described = code["description"].as_str().unwrap();
    for c in ErrorCode::ALL {
        let named = format!("{} {}", c.as_str(), c.status());
        assert!(described.contains(&named), "{named} is not described");
    }
}

#[test]
fn the_validator_rejects_bodies_that_break_the_spec() {
    let spec = crate::common::spec::Spec::load();
    let problem = json!({ "$ref": "#/components/schemas/Problem" });
    let good = json!({
        "type": "urn:morphspace:problem:not_found", "title": "Not Found",
        "status": 404, "detail": "no space", "code": "not_found"
    });
    assert_eq!(spec.validate(&problem, &good, "$"), Ok(()));
    let mut missing = good.clone();
    missing.as_object_mut().unwrap().remove("detail");
    let mut mistyped = good.clone();
    mistyped["status"] = json!("404");
    let mut undocumented = good.clone();
    undocumented["extra"] = json!(1);
    let mut unknown_code = good.clone();
    unknown_code["code"] = json!("no_such_code");
    for (bad, why) in [
        (missing, "required field `detail`"),
        (mistyped, "expected integer"),
        (undocumented, "field `extra` is not documented"),
        (unknown_code, "is not one of"),
    ] {
        let e = spec.validate(&problem, &bad, "$").unwrap_err();
        assert!(e.contains(why), "{e}");
    }
    // 3.1's forms: a null only where the type lists it, const, anyOf with
    // null, and exclusive bounds as numbers.
    let options = json!({ "$ref": "#/components/schemas/CyclicOptions" });
    let cyclic = json!({ "$ref": "#/components/schemas/CyclicAnalysis" });
    let progress = &spec.doc()["components"]["schemas"]["Job"]["properties"]["progress"];
    assert!(spec.validate(progress, &json!(null), "$").is_ok());
    assert!(spec
        .validate(progress, &json!(3), "$")
        .unwrap_err()
        .contains("anyOf"));
    let name = &spec.doc()["components"]["schemas"]["Space"]["properties"]["name"];
    assert!(spec.validate(name, &json!(null), "$").is_ok());
    assert!(spec.validate(name, &json!(3), "$").is_err());
    let id = &spec.doc()["components"]["schemas"]["Job"]["properties"]["id"];
    assert!(spec
        .validate(id, &json!(null), "$")
        .unwrap_err()
        .contains("expected string"));
    assert!(spec
        .validate(&cyclic, &json!({ "method": "annealing" }), "$")
        .unwrap_err()
        .contains("is not \"cyclic\""));
    assert!(spec
        .validate(&options, &json!({ "max_seconds": 0 }), "$")
        .unwrap_err()
        .contains("exclusiveMinimum"));
    // oneOf: an object of no kind, and one of two at once, are refused.
    let object = json!({ "$ref": "#/components/schemas/Object" });
    assert!(spec
        .validate(&object, &json!({ "values": [1, 2] }), "$")
        .is_ok());
    assert!(spec
        .validate(&object, &json!({ "nothing": 1 }), "$")
        .is_err());
    assert!(spec
        .validate(&object, &json!({ "values": [] }), "$")
        .is_err());
}

#[tokio::test]
async fn health_and_readiness_answer_ok() {
    let app = spawn_app(0).await;
    let (s, h) = app.get("/healthz", "/healthz").await;
    assert_eq!((s, h), (reqwest::StatusCode::OK, json!({"status": "ok"})));
    let (s, h) = app.get("/readyz", "/readyz").await;
    assert_eq!((s, h), (reqwest::StatusCode::OK, json!({"status": "ok"})));
}

/// Whether `got` is `want` up to rounding in numbers, both JSON; fields in
/// `volatile` (ids, timestamps) only have to be there.
fn same_as_example(got: &Value, want: &Value, volatile: &[&str], at: &str) -> Result<(), String> {
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            let mut gk: Vec<&String> = g.keys().collect();
            let mut wk: Vec<&String> = w.keys().collect();
            gk.sort();
            wk.sort();
            if gk != wk {
                return Err(format!("{at}: fields {gk:?}, the example's {wk:?}"));
            }
            for (k, wv) in w {
                if !volatile.contains(&k.as_str()) {
                    same_as_example(&g[k], wv, volatile, &format!("{at}.{k}"))?;
                }
            }
            Ok(())
        }
        (Value::Array(g), Value::Array(w)) if g.len() == w.len() => g
            .iter()
            .zip(w)
            .enumerate()
            .try_for_each(|(i, (g, w))| same_as_example(g, w, volatile, &format!("{at}[{i}]"))),
        (Value::Number(g), Value::Number(w)) => {
            let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            if (g - w).abs() <= 1e-12 * (1.0 + w.abs()) {
                Ok(())
            } else {
                Err(format!("{at}: {g}, the example's {w}"))
            }
        }
        _ if got == want => Ok(()),
        _ => Err(format!("{at}: {got}, the example's {want}")),
    }
}

/// The examples the spec gives (and /docs shows) are what the service
/// answers to them: each example request is sent, and the answer is the
/// example response but for ids and timestamps.
#[tokio::test]
async fn the_specs_examples_are_what_the_service_answers() {
    let app = spawn_app(0).await;
    let paths = &app.spec.doc()["paths"];
    let example = |template: &str, method: &str, status: &str, media: &str| {
        let op = &paths[template][method];
        let request = op["requestBody"]["content"]["application/json"]["example"].clone();
        let mut response = &op["responses"][status];
        if let Some(r) = response.get("$ref") {
            let name = r.as_str().unwrap().rsplit('/').next().unwrap();
            response = &app.spec.doc()["components"]["responses"][name];
        }
        let response = response["content"][media]["example"].clone();
        assert!(
            !response.is_null(),
            "{method} {template} {status}: no example"
        );
        (request, response)
    };
    let volatile = ["id", "space_id", "created_at", "enqueued_at"];
    let (body, want) = example("/v1/spaces", "post", "201", "application/json");
    let (status, space) = app.post("/v1/spaces", "/v1/spaces", &body).await;
    assert_eq!(status, 201);
    same_as_example(&space, &want, &volatile, "createSpace").unwrap();
    let id = space["id"].as_str().unwrap();
    let mut checked = 1;
    for (template, status, media) in [
        ("/v1/spaces/{id}/synthesize", 200, "application/json"),
        ("/v1/spaces/{id}/analyze", 200, "application/json"),
        ("/v1/morph", 200, "application/json"),
        ("/v1/spaces/{id}/analyses", 202, "application/json"),
    ] {
        let (body, want) = example(template, "post", &status.to_string(), media);
        let (got_status, got) = app
            .post(template, &template.replace("{id}", id), &body)
            .await;
        assert_eq!(got_status, status, "{template}: {got}");
        if let Err(e) = same_as_example(&got, &want, &volatile, template) {
            panic!("{template}: {e}\n{got}");
        }
        checked += 1;
    }
    // The Problem example: an object of the wrong size.
    let (_, want) = example(
        "/v1/spaces/{id}/analyze",
        "post",
        "422",
        "application/problem+json",
    );
    let (status, got) = app
        .post(
            "/v1/spaces/{id}/analyze",
            &format!("/v1/spaces/{id}/analyze"),
            &json!({ "object": { "values": [0.5, 0.3] } }),
        )
        .await;
    assert_eq!(status, 422);
    same_as_example(&got, &want, &[], "problem").unwrap();
    assert_eq!(checked, 5);
    app.stop().await;
}
