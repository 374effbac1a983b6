//! Renditions of synthesis and animation: JSON is canonical; a space's PNG,
//! OBJ, SVG or glTF comes by `Accept`, by `?format=` or by the dedicated
//! route, the same bytes each way, each media type the one the spec names
//! for the operation; what no rendition satisfies is a 406 or a 422.

use crate::common::{spawn_app, TestApp};
use serde_json::{json, Value};

/// POSTs `body` to `path` with `accept` (none where `None`); status, media
/// type and bytes.
async fn post_accepting(
    app: &TestApp,
    path: &str,
    accept: Option<&str>,
    body: &Value,
) -> (u16, String, Vec<u8>) {
    let mut r = app.client.post(format!("{}{path}", app.url)).json(body);
    if let Some(a) = accept {
        r = r.header("accept", a);
    }
    let r = r.send().await.unwrap();
    let status = r.status().as_u16();
    let ctype = r.headers()["content-type"].to_str().unwrap().to_string();
    (status, ctype, r.bytes().await.unwrap().to_vec())
}

/// The media types the spec gives an operation's 200.
fn documented(app: &TestApp, template: &str) -> Vec<String> {
    app.spec.doc()["paths"][template]["post"]["responses"]["200"]["content"]
        .as_object()
        .unwrap_or_else(|| panic!("{template} has no 200 content"))
        .keys()
        .cloned()
        .collect()
}

/// A problem's code and field, its body checked against the spec.
fn problem(app: &TestApp, template: &str, status: u16, bytes: &[u8]) -> (String, String) {
    let p: Value = serde_json::from_slice(bytes).unwrap();
    app.spec
        .check("post", template, status, "application/problem+json", &p);
    (
        p["code"].as_str().unwrap().to_string(),
        p["field"].as_str().unwrap_or_default().to_string(),
    )
}

#[tokio::test]
async fn each_rendition_by_accept_by_format_and_by_its_route_is_the_same_bytes() {
    let app = spawn_app(0).await;
    let image = app
        .create_space(json!({"kind": "image", "bases": [
            {"width": 2, "height": 1, "channels": 1, "pixels": [0.0, 1.0]},
            {"width": 2, "height": 1, "channels": 1, "pixels": [1.0, 0.5]}]}))
        .await;
    let mesh = app
        .create_space(json!({"kind": "mesh", "bases": [
            {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]},
            {"vertices": [[0, 0, 1], [2, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]}]}))
        .await;
    let polygon = app
        .create_space(json!({"kind": "polygon", "bases": [
            {"points": [[0, 0], [1, 0], [0, 1]]}, {"points": [[0, 0], [2, 0], [0, 2]]}]}))
        .await;
    let point = json!({"weights": [0.25, 0.75]});
    let keys = json!({"keyframes": [{"time": 0, "weights": [1, 0]}, {"time": 1, "weights": [0, 1]}], "frames": 3});
    for (op, space, format, media, body) in [
        ("synthesize", &image, "png", "image/png", &point),
        ("synthesize", &mesh, "obj", "model/obj", &point),
        ("synthesize", &polygon, "svg", "image/svg+xml", &point),
        ("animate", &image, "png", "image/apng", &keys),
        ("animate", &mesh, "glb", "model/gltf-binary", &keys),
        ("animate", &polygon, "svg", "image/svg+xml", &keys),
    ] {
        let id = space["id"].as_str().unwrap();
        let base = format!("/v1/spaces/{id}/{op}");
        let by_format = post_accepting(&app, &format!("{base}?format={format}"), None, body).await;
        assert_eq!(
            (by_format.0, by_format.1.as_str()),
            (200, media),
            "{op} {format}"
        );
        for accept in [
            media,
            &format!("{media}, */*;q=0.5"),
            &format!("{}/*", media.split('/').next().unwrap()),
        ] {
            let got = post_accepting(&app, &base, Some(accept), body).await;
            assert_eq!(got, by_format, "{op} Accept: {accept}");
        }
        let routed = post_accepting(&app, &format!("{base}/{format}"), None, body).await;
        assert_eq!(routed, by_format, "{op}/{format}");
        // An Accept of problem types alone (openapi-generator's clients
        // send it) says how errors come: the dedicated route answers its
        // rendition, the general one its canonical JSON.
        for accept in [
            "application/problem+json",
            "application/problem+json, application/problem+xml;q=0.5",
        ] {
            let got = post_accepting(&app, &format!("{base}/{format}"), Some(accept), body).await;
            assert_eq!(got, by_format, "{op}/{format} Accept: {accept}");
            let (s, ctype, _) = post_accepting(&app, &base, Some(accept), body).await;
            assert_eq!(
                (s, ctype.as_str()),
                (200, "application/json"),
                "{op} Accept: {accept}"
            );
        }
        // Each route's media types are the spec's, the dedicated one's only its own.
        let template = format!("/v1/spaces/{{id}}/{op}");
        assert!(documented(&app, &template).contains(&media.to_string()));
        assert_eq!(documented(&app, &format!("{template}/{format}")), [media]);

        // JSON without Accept, for */*, for a browser's Accept, and where
        // `?format=json` overrides an Accept of the rendition.
        for (path, accept) in [
            (base.clone(), None),
            (base.clone(), Some("*/*")),
            (
                base.clone(),
                Some("text/html,application/xhtml+xml,*/*;q=0.8"),
            ),
            (
                base.clone(),
                Some(&format!("{media};q=0.5, application/json")[..]),
            ),
            (format!("{base}?format=json"), Some(media)),
        ] {
            let (s, ctype, bytes) = post_accepting(&app, &path, accept, body).await;
            assert_eq!(
                (s, ctype.as_str()),
                (200, "application/json"),
                "{path} {accept:?}"
            );
            let v: Value = serde_json::from_slice(&bytes).unwrap();
            app.spec.check("post", &template, 200, &ctype, &v);
        }
        // Nothing acceptable: a 406 naming Accept, on either route.
        for (path, t, accept) in [
            (base.clone(), template.clone(), "text/csv"),
            (
                format!("{base}/{format}"),
                format!("{template}/{format}"),
                "application/json",
            ),
            (base.clone(), template.clone(), &format!("{media};q=0")[..]),
            (
                base.clone(),
                template.clone(),
                "application/problem+json, text/csv",
            ),
        ] {
            let (s, ctype, bytes) = post_accepting(&app, &path, Some(accept), body).await;
            assert_eq!(
                (s, ctype.as_str()),
                (406, "application/problem+json"),
                "{path} {accept}"
            );
            assert_eq!(
                problem(&app, &t, s, &bytes),
                ("not_acceptable".into(), "Accept".into())
            );
        }
        // The dedicated route takes no query.
        let (s, _, bytes) =
            post_accepting(&app, &format!("{base}/{format}?format=json"), None, body).await;
        assert_eq!(s, 422);
        assert_eq!(
            problem(&app, &format!("{template}/{format}"), s, &bytes).1,
            "format"
        );
    }
    // Another kind's rendition: 422 naming format on its route and by
    // `?format=`, 406 by Accept alone.
    let id = mesh["id"].as_str().unwrap();
    for path in ["synthesize/png", "synthesize?format=png"] {
        let (s, _, bytes) =
            post_accepting(&app, &format!("/v1/spaces/{id}/{path}"), None, &point).await;
        assert_eq!(s, 422, "{path}");
        let template = format!("/v1/spaces/{{id}}/{}", path.split('?').next().unwrap());
        assert_eq!(
            problem(&app, &template, s, &bytes),
            ("invalid_field".into(), "format".into())
        );
    }
    let (s, _, _) = post_accepting(
        &app,
        &format!("/v1/spaces/{id}/synthesize"),
        Some("image/png"),
        &point,
    )
    .await;
    assert_eq!(s, 406);
    // A batch of points has no rendition but JSON.
    let (s, _, bytes) = post_accepting(
        &app,
        &format!("/v1/spaces/{id}/synthesize/obj"),
        None,
        &json!({"points": [{"weights": [1, 0]}]}),
    )
    .await;
    assert_eq!(s, 422);
    assert_eq!(
        problem(&app, "/v1/spaces/{id}/synthesize/obj", s, &bytes).1,
        "format"
    );
    app.stop().await;
}
