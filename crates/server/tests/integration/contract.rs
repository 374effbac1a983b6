//! The contract: the served openapi.yaml against the router's routes, the
//! table of error codes, and the validator the other tests lean on.

use morphspace_server::problem::ErrorCode;
use serde_json::{json, Value};

use crate::common::spawn_app;

/// The explorer's page and assets: HTML and scripts for browsers, outside
/// the JSON API the spec describes.
fn is_explorer(path: &str) -> bool {
    path == "/" || path.starts_with("/ui/")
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

/// Each default the spec gives for an analysis option is the one the
/// service applies (the spec once said max_cycles 25 while it ran 5).
#[test]
fn the_specs_option_defaults_are_the_services() {
    let spec = crate::common::spec::Spec::load();
    let props = &spec.doc()["components"]["schemas"]["AnalysisOptions"]["properties"];
    let o = morphspace_core::analysis::Options::default();
    let ours = json!({
        "tolerance": o.tolerance,
        "max_evaluations": o.max_evaluations,
        "max_seconds": o.max_seconds,
        "max_cycles": o.max_cycles,
        "refine": o.refine,
        "cooling": o.cooling,
        "seed": o.seed,
        "restarts": o.restarts,
    });
    let mut checked = 0;
    for (name, schema) in props.as_object().unwrap() {
        let Some(default) = schema.get("default") else {
            continue;
        };
        let want = &ours[name];
        assert!(
            !want.is_null(),
            "options.{name}: a spec default with no service default"
        );
        let same = match (default.as_f64(), want.as_f64()) {
            (Some(a), Some(b)) => a == b,
            _ => default == want,
        };
        assert!(
            same,
            "options.{name}: the spec says {default}, the service {want}"
        );
        checked += 1;
    }
    assert_eq!(checked, ours.as_object().unwrap().len(), "{props}");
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
