//! Analysis options from a request's JSON: each method's known options, typed and
//! checked; anything else is a 422 naming the option.

use morphspace_core::analysis::Options;
use morphspace_core::Method;
use serde_json::{Map, Value};

use crate::error::{ApiError, ApiResult};

/// Options each method accepts.
pub fn allowed(method: Method) -> &'static [&'static str] {
    const CYCLIC: &[&str] = &[
        "tolerance",
        "max_evaluations",
        "max_seconds",
        "max_cycles",
        "refine",
    ];
    const ANNEALING: &[&str] = &[
        "tolerance",
        "max_evaluations",
        "max_seconds",
        "refine",
        "initial_temperature",
        "cooling",
        "seed",
        "range",
    ];
    const GAUSS_NEWTON: &[&str] = &["tolerance", "max_evaluations", "max_seconds", "restarts"];
    match method {
        Method::Cyclic => CYCLIC,
        Method::Annealing => ANNEALING,
        Method::GaussNewton => GAUSS_NEWTON,
        _ => &[],
    }
}

/// Parses and validates `options` for `method`.
pub fn parse(method: Method, options: Option<&Value>) -> ApiResult<Options> {
    let mut o = Options::default();
    let Some(v) = options else { return Ok(o) };
    let obj: &Map<String, Value> = v
        .as_object()
        .ok_or_else(|| ApiError::invalid("options", "expected an object"))?;
    let ok = allowed(method);
    for (k, v) in obj {
        let field = format!("options.{k}");
        if !ok.contains(&k.as_str()) {
            let takes = if ok.is_empty() {
                "it takes none".to_string()
            } else {
                format!("it takes {}", ok.join(", "))
            };
            return Err(ApiError::invalid(
                field,
                format!("unknown option for method `{method}` ({takes})"),
            ));
        }
        let num = || {
            v.as_f64()
                .ok_or_else(|| ApiError::invalid(&field, "expected a number"))
        };
        let int = || {
            v.as_u64()
                .ok_or_else(|| ApiError::invalid(&field, "expected a non-negative integer"))
        };
        match k.as_str() {
            "tolerance" => o.tolerance = num()?,
            "max_evaluations" => o.max_evaluations = int()?,
            "max_seconds" => o.max_seconds = num()?,
            "max_cycles" => o.max_cycles = int()?,
            "refine" => {
                o.refine = v
                    .as_bool()
                    .ok_or_else(|| ApiError::invalid(&field, "expected true or false"))?
            }
            "initial_temperature" => o.initial_temperature = Some(num()?),
            "cooling" => o.cooling = num()?,
            "seed" => o.seed = int()?,
            "restarts" => o.restarts = int()?,
            "range" => {
                let r = v
                    .as_array()
                    .filter(|a| a.len() == 2)
                    .and_then(|a| Some((a[0].as_f64()?, a[1].as_f64()?)))
                    .ok_or_else(|| ApiError::invalid(&field, "expected [lo, hi]"))?;
                o.range = r;
            }
            _ => unreachable!("checked against the allowed list"),
        }
    }
    o.validate()?;
    Ok(o)
}
