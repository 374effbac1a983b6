//! A small validator of JSON responses against the committed openapi.yaml
//! (OpenAPI 3.1, JSON Schema 2020-12): `$ref`, `type` (a name or a list,
//! `"null"` among them), `const`, `required`, `properties` (no undocumented
//! fields), `items`, `enum`, `oneOf`, `anyOf`, `allOf`, `minimum`/`maximum`,
//! `exclusiveMinimum`/`exclusiveMaximum`, `minItems`/`maxItems`. Enough to
//! catch drift between code and spec.

use serde_json::Value;

/// The parsed spec.
pub struct Spec {
    doc: Value,
}

impl Spec {
    /// Loads the committed openapi.yaml.
    pub fn load() -> Spec {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../openapi.yaml"))
                .unwrap();
        Spec {
            doc: serde_yaml::from_str(&text).unwrap(),
        }
    }

    /// Asserts that a response of `method template` with `status` is
    /// documented and its body matches the documented schema.
    pub fn check(&self, method: &str, template: &str, status: u16, ctype: &str, body: &Value) {
        let op = &self.doc["paths"][template][method];
        assert!(op.is_object(), "{method} {template} is not in openapi.yaml");
        let mut resp = &op["responses"][status.to_string()];
        assert!(
            resp.is_object(),
            "{method} {template} {status} is not documented"
        );
        if let Some(r) = resp.get("$ref") {
            resp = self.resolve(r.as_str().unwrap());
        }
        if status == 204 {
            return;
        }
        let media = ctype.split(';').next().unwrap().trim();
        let schema = &resp["content"][media]["schema"];
        assert!(
            schema.is_object(),
            "{method} {template} {status}: media type {media} not documented"
        );
        if let Err(e) = self.validate(schema, body, "$") {
            panic!("{method} {template} {status}: {e}\nbody: {body}");
        }
    }

    /// The parsed document.
    pub fn doc(&self) -> &Value {
        &self.doc
    }

    fn resolve(&self, r: &str) -> &Value {
        let mut v = &self.doc;
        for part in r.trim_start_matches("#/").split('/') {
            v = &v[part];
        }
        assert!(!v.is_null(), "dangling $ref {r}");
        v
    }

    /// Validates `v` against `schema`.
    pub fn validate(&self, schema: &Value, v: &Value, at: &str) -> Result<(), String> {
        if let Some(r) = schema.get("$ref") {
            return self.validate(self.resolve(r.as_str().unwrap()), v, at);
        }
        assert!(
            schema.get("nullable").is_none(),
            "`nullable` is OpenAPI 3.0; 3.1 says type: [.., 'null']"
        );
        if let Some(all) = schema.get("allOf").and_then(Value::as_array) {
            for s in all {
                self.validate(s, v, at)?;
            }
        }
        if let Some(one) = schema.get("oneOf").and_then(Value::as_array) {
            let ok = one
                .iter()
                .filter(|s| self.validate(s, v, at).is_ok())
                .count();
            if ok != 1 {
                return Err(format!(
                    "{at}: matches {ok} of the oneOf schemas, expected exactly 1"
                ));
            }
        }
        if let Some(any) = schema.get("anyOf").and_then(Value::as_array) {
            if !any.iter().any(|s| self.validate(s, v, at).is_ok()) {
                return Err(format!("{at}: matches none of the anyOf schemas: {v}"));
            }
        }
        let types: Vec<&str> = match schema.get("type") {
            Some(Value::String(t)) => vec![t.as_str()],
            Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).collect(),
            _ => vec![],
        };
        if !types.is_empty() {
            let ok = types.iter().any(|t| match *t {
                "object" => v.is_object(),
                "array" => v.is_array(),
                "string" => v.is_string(),
                "integer" => v.is_i64() || v.is_u64(),
                "number" => v.is_number(),
                "boolean" => v.is_boolean(),
                "null" => v.is_null(),
                _ => false,
            });
            if !ok {
                return Err(format!("{at}: expected {}, got {v}", types.join(" or ")));
            }
        }
        if let Some(c) = schema.get("const") {
            if c != v {
                return Err(format!("{at}: {v} is not {c}"));
            }
        }
        if let Some(e) = schema.get("enum").and_then(Value::as_array) {
            if !e.contains(v) {
                return Err(format!("{at}: {v} is not one of {e:?}"));
            }
        }
        if let (Some(min), Some(x)) = (schema.get("minimum").and_then(Value::as_f64), v.as_f64()) {
            if x < min {
                return Err(format!("{at}: {x} < minimum {min}"));
            }
        }
        if let (Some(max), Some(x)) = (schema.get("maximum").and_then(Value::as_f64), v.as_f64()) {
            if x > max {
                return Err(format!("{at}: {x} > maximum {max}"));
            }
        }
        let bound = |k: &str| schema.get(k).and_then(Value::as_f64).zip(v.as_f64());
        if let Some((min, x)) = bound("exclusiveMinimum") {
            if x <= min {
                return Err(format!("{at}: {x} <= exclusiveMinimum {min}"));
            }
        }
        if let Some((max, x)) = bound("exclusiveMaximum") {
            if x >= max {
                return Err(format!("{at}: {x} >= exclusiveMaximum {max}"));
            }
        }
        if let Some(arr) = v.as_array() {
            if let Some(min) = schema.get("minItems").and_then(Value::as_u64) {
                if (arr.len() as u64) < min {
                    return Err(format!("{at}: fewer than {min} items"));
                }
            }
            if let Some(max) = schema.get("maxItems").and_then(Value::as_u64) {
                if (arr.len() as u64) > max {
                    return Err(format!("{at}: more than {max} items"));
                }
            }
            if let Some(items) = schema.get("items") {
                for (i, x) in arr.iter().enumerate() {
                    self.validate(items, x, &format!("{at}[{i}]"))?;
                }
            }
        }
        if let Some(obj) = v.as_object() {
            let props = schema.get("properties").and_then(Value::as_object);
            if let Some(req) = schema.get("required").and_then(Value::as_array) {
                for k in req {
                    let k = k.as_str().unwrap();
                    if !obj.contains_key(k) {
                        return Err(format!("{at}: required field `{k}` is missing"));
                    }
                }
            }
            if let Some(props) = props {
                for (k, x) in obj {
                    match props.get(k) {
                        Some(s) => self.validate(s, x, &format!("{at}.{k}"))?,
                        None => return Err(format!("{at}: field `{k}` is not documented")),
                    }
                }
            }
        }
        Ok(())
    }
}
