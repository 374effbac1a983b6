//! An object's JSON form parsed straight into flat numbers.
//!
//! Parsing a body into a `serde_json::Value` tree first cost about 20 times
//! the text (a 64 MiB array of zeros peaked at 1.3 GB): every number became
//! a 32-byte enum in a growing vector. Here each field that is an array of
//! numbers, or an array of equal-length arrays of numbers (points, faces),
//! goes straight into one `Vec<f64>` as it streams in; anything else keeps
//! its small `Value`, and the first element that does not fit is remembered
//! so that the decoder can name it (`bases[1].values[3]`).

use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use serde_json::Value;

/// One field of an object's JSON form.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    /// An array, flattened: numbers (`dim` None) or points of `dim`
    /// coordinates each. `bad` is the first element that fits neither.
    Array {
        flat: Vec<f64>,
        dim: Option<usize>,
        len: usize,
        bad: Option<Bad>,
    },
    /// Anything that is not an array: a string, a number, an object.
    Other(Value),
}

/// Where an array stopped fitting the flat form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bad {
    /// The element.
    pub index: usize,
    /// Within it, the coordinate that is not a number, if it is an array.
    pub inner: Option<usize>,
    /// Its length, if it is an array of another length than the first.
    pub len: Option<usize>,
}

/// An object's JSON form: its fields in order, or, if it is not a JSON
/// object at all, nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjectJson {
    pub fields: Option<Vec<(String, Field)>>,
}

impl ObjectJson {
    /// The field `key`.
    pub fn get(&self, key: &str) -> Option<&Field> {
        self.fields
            .as_ref()?
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, f)| f)
    }

    /// Removes the field `key` and hands it over.
    pub fn take(&mut self, key: &str) -> Option<Field> {
        let fields = self.fields.as_mut()?;
        let i = fields.iter().position(|(k, _)| k == key)?;
        Some(fields.swap_remove(i).1)
    }

    /// The field names.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.fields.iter().flatten().map(|(k, _)| k.as_str())
    }
}

impl<'de> Deserialize<'de> for ObjectJson {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ObjectJson;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ObjectJson, A::Error> {
                let mut fields = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    let value = map.next_value_seed(FieldSeed)?;
                    fields.push((key, value));
                }
                Ok(ObjectJson {
                    fields: Some(fields),
                })
            }
            // Not an object: the decoder says so, naming the field.
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ObjectJson, A::Error> {
                while seq.next_element::<IgnoredAny>()?.is_some() {}
                Ok(ObjectJson::default())
            }
            fn visit_str<E: de::Error>(self, _: &str) -> Result<ObjectJson, E> {
                Ok(ObjectJson::default())
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<ObjectJson, E> {
                Ok(ObjectJson::default())
            }
            fn visit_i64<E: de::Error>(self, _: i64) -> Result<ObjectJson, E> {
                Ok(ObjectJson::default())
            }
            fn visit_u64<E: de::Error>(self, _: u64) -> Result<ObjectJson, E> {
                Ok(ObjectJson::default())
            }
            fn visit_f64<E: de::Error>(self, _: f64) -> Result<ObjectJson, E> {
                Ok(ObjectJson::default())
            }
            fn visit_unit<E: de::Error>(self) -> Result<ObjectJson, E> {
                Ok(ObjectJson::default())
            }
        }
        d.deserialize_any(V)
    }
}

struct FieldSeed;

impl<'de> DeserializeSeed<'de> for FieldSeed {
    type Value = Field;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Field, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Field;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a JSON value")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Field, A::Error> {
                let mut flat = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 16));
                let mut dim: Option<Option<usize>> = None;
                let mut bad = None;
                let mut len = 0;
                loop {
                    if bad.is_some() {
                        if seq.next_element::<IgnoredAny>()?.is_none() {
                            break;
                        }
                        len += 1;
                        continue;
                    }
                    let Some(elem) = seq.next_element_seed(Elem { flat: &mut flat })? else {
                        break;
                    };
                    let index = len;
                    len += 1;
                    match (elem, dim) {
                        (Shape::Number, None | Some(None)) => dim = Some(None),
                        (Shape::Point(n), None) => dim = Some(Some(n)),
                        (Shape::Point(n), Some(Some(d))) if n == d => {}
                        (Shape::Point(n), Some(Some(_))) => {
                            bad = Some(Bad {
                                index,
                                inner: None,
                                len: Some(n),
                            })
                        }
                        (Shape::BadCoordinate(j), _) => {
                            bad = Some(Bad {
                                index,
                                inner: Some(j),
                                len: None,
                            })
                        }
                        _ => {
                            bad = Some(Bad {
                                index,
                                inner: None,
                                len: None,
                            })
                        }
                    }
                }
                Ok(Field::Array {
                    flat,
                    dim: dim.flatten(),
                    len,
                    bad,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Field, A::Error> {
                Value::deserialize(de::value::MapAccessDeserializer::new(map)).map(Field::Other)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Field, E> {
                Ok(Field::Other(Value::String(v.to_string())))
            }
            fn visit_string<E: de::Error>(self, v: String) -> Result<Field, E> {
                Ok(Field::Other(Value::String(v)))
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<Field, E> {
                Ok(Field::Other(Value::Bool(v)))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Field, E> {
                Ok(Field::Other(Value::from(v)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Field, E> {
                Ok(Field::Other(Value::from(v)))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Field, E> {
                Ok(Field::Other(Value::from(v)))
            }
            fn visit_unit<E: de::Error>(self) -> Result<Field, E> {
                Ok(Field::Other(Value::Null))
            }
        }
        d.deserialize_any(V)
    }
}

/// What one array element was.
enum Shape {
    Number,
    Point(usize),
    /// An array whose coordinate `j` is not a number.
    BadCoordinate(usize),
    Other,
}

/// One array element, its numbers appended to `flat`.
struct Elem<'a> {
    flat: &'a mut Vec<f64>,
}

impl<'de> DeserializeSeed<'de> for Elem<'_> {
    type Value = Shape;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Shape, D::Error> {
        struct V<'a>(&'a mut Vec<f64>);
        impl<'de> Visitor<'de> for V<'_> {
            type Value = Shape;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or an array of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Shape, E> {
                self.0.push(v);
                Ok(Shape::Number)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Shape, E> {
                self.0.push(v as f64);
                Ok(Shape::Number)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Shape, E> {
                self.0.push(v as f64);
                Ok(Shape::Number)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Shape, A::Error> {
                let mut n = 0;
                let mut bad = None;
                while let Some(x) = seq.next_element::<Coordinate>()? {
                    match x.0 {
                        Some(v) if bad.is_none() => self.0.push(v),
                        None if bad.is_none() => bad = Some(n),
                        _ => {}
                    }
                    n += 1;
                }
                Ok(match bad {
                    Some(j) => Shape::BadCoordinate(j),
                    None => Shape::Point(n),
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Shape, A::Error> {
                while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
                Ok(Shape::Other)
            }
            fn visit_str<E: de::Error>(self, _: &str) -> Result<Shape, E> {
                Ok(Shape::Other)
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<Shape, E> {
                Ok(Shape::Other)
            }
            fn visit_unit<E: de::Error>(self) -> Result<Shape, E> {
                Ok(Shape::Other)
            }
        }
        d.deserialize_any(V(self.flat))
    }
}

/// A coordinate: a number, or `None` for anything else (skipped).
struct Coordinate(Option<f64>);

impl<'de> Deserialize<'de> for Coordinate {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Coordinate;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Coordinate, E> {
                Ok(Coordinate(Some(v)))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Coordinate, E> {
                Ok(Coordinate(Some(v as f64)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Coordinate, E> {
                Ok(Coordinate(Some(v as f64)))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Coordinate, A::Error> {
                while seq.next_element::<IgnoredAny>()?.is_some() {}
                Ok(Coordinate(None))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Coordinate, A::Error> {
                while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
                Ok(Coordinate(None))
            }
            fn visit_str<E: de::Error>(self, _: &str) -> Result<Coordinate, E> {
                Ok(Coordinate(None))
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<Coordinate, E> {
                Ok(Coordinate(None))
            }
            fn visit_unit<E: de::Error>(self) -> Result<Coordinate, E> {
                Ok(Coordinate(None))
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> ObjectJson {
        serde_json::from_str(s).unwrap()
    }

    #[test]
    fn arrays_flatten_and_remember_the_first_misfit() {
        let o =
            parse(r#"{"values": [1, 2.5, -3], "points": [[0, 1], [2, 3]], "png": "x", "w": 4}"#);
        assert_eq!(
            o.get("values"),
            Some(&Field::Array {
                flat: vec![1.0, 2.5, -3.0],
                dim: None,
                len: 3,
                bad: None
            })
        );
        assert_eq!(
            o.get("points"),
            Some(&Field::Array {
                flat: vec![0.0, 1.0, 2.0, 3.0],
                dim: Some(2),
                len: 2,
                bad: None
            })
        );
        assert_eq!(o.get("png"), Some(&Field::Other(Value::from("x"))));
        assert_eq!(o.get("w"), Some(&Field::Other(Value::from(4))));
        let bad = |s: &str| match parse(s).get("f") {
            Some(Field::Array { bad, .. }) => *bad,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            bad(r#"{"f": [1, "x", 3]}"#),
            Some(Bad {
                index: 1,
                inner: None,
                len: None
            })
        );
        assert_eq!(
            bad(r#"{"f": [[1, 2], [1, "y"]]}"#),
            Some(Bad {
                index: 1,
                inner: Some(1),
                len: None
            })
        );
        assert_eq!(
            bad(r#"{"f": [[1, 2], [1, 2, 3]]}"#),
            Some(Bad {
                index: 1,
                inner: None,
                len: Some(3)
            })
        );
        assert_eq!(
            bad(r#"{"f": [[1, 2], 3]}"#),
            Some(Bad {
                index: 1,
                inner: None,
                len: None
            })
        );
        assert_eq!(parse("[1]"), ObjectJson::default());
        assert!(serde_json::from_str::<ObjectJson>(r#"{"f": [1,"#).is_err());
    }
}
