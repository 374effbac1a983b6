//! NUL in any text of a request: a path id, a query parameter, a string of
//! a JSON body. PostgreSQL's text cannot hold one, and its statements
//! failed with a 500; both backends now answer the same 404 or 422.

use reqwest::Method;
use serde_json::{json, Value};

use crate::common::{random_bases, spawn_app};

#[tokio::test]
async fn a_nul_anywhere_is_a_404_or_a_422_naming_it_on_both_backends() {
    let app = spawn_app(1).await;
    let bases = random_bases(3, 2, 4);
    let space = |name: &str| {
        json!({"kind": "vector", "name": name,
            "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()})
    };
    let sid = app.create_space(space("plain")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let call = |method: Method, path: String, body: Option<Value>| {
        let mut r = app.client.request(method, format!("{}{path}", app.url));
        if let Some(b) = body {
            r = r.json(&b);
        }
        r.send()
    };
    // Path ids: every route with one.
    for (method, path) in [
        (Method::GET, "/v1/spaces/%00".to_string()),
        (Method::GET, "/v1/spaces/a%00b/bases/0".into()),
        (Method::GET, "/v1/spaces/%00/properties".into()),
        (Method::DELETE, "/v1/spaces/%00".into()),
        (Method::GET, format!("/v1/spaces/{sid}%00")),
        (Method::GET, "/v1/jobs/%00".into()),
        (Method::POST, "/v1/jobs/%00/cancel".into()),
        (Method::GET, "/v1/webhooks/%00".into()),
        (Method::GET, "/v1/webhooks/%00/deliveries".into()),
    ] {
        let r = call(method.clone(), path.clone(), None).await.unwrap();
        let status = r.status().as_u16();
        let p: Value = r.json().await.unwrap();
        assert_eq!(
            (status, &p["code"]),
            (404, &json!("not_found")),
            "{method} {path}: {p}"
        );
    }
    // A query parameter.
    let r = call(Method::GET, "/v1/jobs?space_id=%00".into(), None)
        .await
        .unwrap();
    let status = r.status().as_u16();
    let p: Value = r.json().await.unwrap();
    assert_eq!((status, &p["field"]), (422, &json!("space_id")), "{p}");
    // JSON strings: a space's name, a webhook's URL, a job's method.
    for (path, body, field) in [
        ("/v1/spaces".to_string(), space("a\u{0}b"), "name"),
        (
            "/v1/webhooks".into(),
            json!({"url": "http://localhost:9/\u{0}"}),
            "url",
        ),
        (
            format!("/v1/spaces/{sid}/analyses"),
            json!({"object": {"values": bases[0]}, "method": "auto\u{0}"}),
            "method",
        ),
    ] {
        let r = call(Method::POST, path.clone(), Some(body)).await.unwrap();
        let status = r.status().as_u16();
        let p: Value = r.json().await.unwrap();
        assert_eq!((status, &p["field"]), (422, &json!(field)), "{path}: {p}");
    }
    // Nothing was written, and the service is well.
    let (_, list) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(list["total"], 1, "{list}");
    assert_eq!(
        app.client
            .get(format!("{}/healthz", app.url))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
}
