//! Analysis and synthesis keep one rule for the range of weights: an
//! analysis never returns weights that synthesis refuses (it stops at the
//! bound and says `weight_bound`), and a target that cannot be analysed is
//! refused the same way whatever the morph or method. For every morph of a
//! polygon space and every method that applies, on targets from a base to
//! that base times 1e300.

use serde_json::{json, Value};

use crate::common::spawn_app;

const MAX_WEIGHT: f64 = 1e6;

fn polygon(points: &[[f64; 2]]) -> Value {
    json!({ "points": points })
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_analysis_returns_only_weights_synthesis_accepts_for_every_morph_and_method() {
    let app = spawn_app(2).await;
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let kite = [[0.0, 0.0], [2.0, 0.0], [1.5, 1.5], [0.0, 0.5]];
    let bent = [[0.0, 0.0], [1.0, 0.5], [0.5, 1.5], [-0.5, 1.0]];
    let methods = [
        ("least_squares", json!({})),
        ("projection", json!({})),
        (
            "gauss_newton",
            json!({"restarts": 0, "max_evaluations": 3000}),
        ),
        ("cyclic", json!({"max_cycles": 5, "max_evaluations": 3000})),
        ("annealing", json!({"max_evaluations": 3000})),
    ];
    // Per scale, the (status, code, field) of each refusal, by morph and method.
    let mut refusals: std::collections::BTreeMap<String, Vec<(String, Value)>> = Default::default();
    for morph in ["linear", "arap", "intrinsic"] {
        let space = app
            .create_space(json!({"kind": "polygon", "morph": morph,
                "bases": [polygon(&square), polygon(&kite), polygon(&bent)]}))
            .await;
        let id = space["id"].as_str().unwrap();
        let linear = space["linear"].as_bool().unwrap();
        for scale in [1.0, 1e3, 1e6, 1e7, 1e10, 1e20, 1e100, 1e150, 1e300] {
            let target: Vec<[f64; 2]> = kite.iter().map(|p| [p[0] * scale, p[1] * scale]).collect();
            for (method, options) in &methods {
                // The linear methods apply to linear spaces only (a 422
                // method_not_applicable otherwise, tested elsewhere).
                if matches!(*method, "least_squares" | "projection") && !linear {
                    continue;
                }
                let at = format!("{morph} {method} x{scale:e}");
                let body =
                    json!({"object": polygon(&target), "method": method, "options": options});
                // The bounded methods answer at once; the iterative ones run as jobs.
                let at_once = matches!(*method, "least_squares" | "projection");
                let (template, path) = if at_once {
                    (
                        "/v1/spaces/{id}/analyze",
                        format!("/v1/spaces/{id}/analyze"),
                    )
                } else {
                    (
                        "/v1/spaces/{id}/analyses",
                        format!("/v1/spaces/{id}/analyses"),
                    )
                };
                let (s, answer) = app.post(template, &path, &body).await;
                assert!(s.is_success() || s == 422, "{at}: {s} {answer}");
                let refused = if s == 422 {
                    Some(json!([answer["code"], answer["field"]]))
                } else if at_once {
                    None
                } else {
                    let job = app.wait_job(answer["id"].as_str().unwrap()).await;
                    match job["status"].as_str() {
                        Some("succeeded") => None,
                        _ => Some(json!([job["error"]["code"], job["error"]["field"]])),
                    }
                };
                if let Some(r) = refused {
                    refusals
                        .entry(format!("{scale:e}"))
                        .or_default()
                        .push((at, r));
                    continue;
                }
                let got = if at_once {
                    answer
                } else {
                    app.wait_job(answer["id"].as_str().unwrap()).await["result"].clone()
                };
                let weights: Vec<f64> = got["weights"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|w| w.as_f64().unwrap())
                    .collect();
                let top = weights.iter().fold(0.0f64, |m, w| m.max(w.abs()));
                assert!(top <= MAX_WEIGHT, "{at}: weights {weights:?}");
                if got["stopped"] == "weight_bound" {
                    assert!(
                        top > 0.99 * MAX_WEIGHT,
                        "{at}: bounded short of the bound: {weights:?}"
                    );
                }
                // What analysis returns, synthesis takes.
                let (s, synth) = app
                    .post(
                        "/v1/spaces/{id}/synthesize",
                        &format!("/v1/spaces/{id}/synthesize"),
                        &json!({"weights": weights}),
                    )
                    .await;
                assert_eq!(s, 200, "{at}: synthesis of {weights:?}: {synth}");
                eprintln!("{at}: {} weights {weights:?}", got["stopped"]);
            }
        }
    }
    // A refusal at a scale is the same refusal for every morph and method.
    for (scale, seen) in &refusals {
        let first = &seen[0].1;
        for (at, r) in seen {
            assert_eq!(
                r, first,
                "x{scale}: {at} refused {r}, {} refused {first}",
                seen[0].0
            );
        }
        eprintln!("x{scale}: {} refusals, all {first}", seen.len());
    }
    // Within the largest accepted magnitude (1e150; the kite's 2 x 1e150 is
    // past it) every analysis answers, and past it every one is refused.
    for scale in ["1e150", "1e300"] {
        assert_eq!(refusals[scale].len(), 11, "x{scale}: {:?}", refusals[scale]);
    }
    for scale in ["1e0", "1e3", "1e6", "1e7", "1e10", "1e20", "1e100"] {
        assert!(
            !refusals.contains_key(scale),
            "x{scale}: {:?}",
            refusals[scale]
        );
    }
}
