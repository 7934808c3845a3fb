//! [`Settings`] as a map of parameter names to values (behind the `serde` feature): the
//! keys of a sweep file, numbers or `"auto"`, as a configuration file or another language's
//! keyword arguments give them. An unknown key or a value of the wrong kind is refused,
//! naming the key.

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::settings::Settings;
use super::table::Param;
use super::value::Value;

impl Serialize for Settings {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        for p in Param::ALL {
            match self.given(p) {
                Some(v) if p.spec().name_of(v).is_some() => {
                    map.serialize_entry(p.name(), &p.spec().name_of(v))?
                }
                Some(Value::Int(n)) => map.serialize_entry(p.name(), &n)?,
                Some(Value::Float(x)) => map.serialize_entry(p.name(), &x)?,
                Some(Value::Auto) => map.serialize_entry(p.name(), "auto")?,
                None => {}
            }
        }
        map.end()
    }
}

/// A value as a map gives it, before its parameter's kind is known.
#[derive(Deserialize)]
#[serde(untagged)]
enum Raw {
    Int(u64),
    Float(f64),
    Text(String),
}

fn value_of<E: de::Error>(p: Param, raw: Raw) -> Result<Value, E> {
    let kind = if p.takes_auto() { "or \"auto\"" } else { "" };
    if !p.spec().names.is_empty() {
        return match raw {
            Raw::Text(t) => p
                .spec()
                .code_of(&t)
                .map(Value::Int)
                .ok_or_else(|| E::custom(format!("`{p}` = {t:?} is not {}", p.spec().text))),
            _ => Err(E::custom(format!(
                "`{p}` must be a name, {}",
                p.spec().text
            ))),
        };
    }
    match raw {
        Raw::Text(t) if t == "auto" && p.takes_auto() => Ok(Value::Auto),
        Raw::Int(n) if p.is_integer() => Ok(Value::Int(n)),
        Raw::Int(n) => Ok(Value::Float(n as f64)),
        Raw::Float(x) if !p.is_integer() => Ok(Value::Float(x)),
        Raw::Float(x) => Err(E::custom(format!(
            "`{p}` = {x} is not an integer: it must be {} {kind}",
            p.spec().text
        ))),
        Raw::Text(t) => Err(E::custom(format!(
            "`{p}` = {t:?} is not a number: it must be {} {kind}",
            p.spec().text
        ))),
    }
}

struct SettingsVisitor;

impl<'de> Visitor<'de> for SettingsVisitor {
    type Value = Settings;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a map of parameter names to numbers or \"auto\"")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Settings, A::Error> {
        let mut s = Settings::new();
        while let Some(key) = map.next_key::<String>()? {
            let Some(p) = Param::from_name(&key) else {
                let known: Vec<&str> = Param::SETTABLE.iter().map(|p| p.name()).collect();
                return Err(de::Error::custom(format!(
                    "unknown parameter `{key}` (known: {})",
                    known.join(", ")
                )));
            };
            let v = value_of(p, map.next_value::<Raw>()?)?;
            s.set(p, v);
        }
        Ok(s)
    }
}

impl<'de> Deserialize<'de> for Settings {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Settings, D::Error> {
        deserializer.deserialize_map(SettingsVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_read_and_write_as_a_map_of_names() {
        let s: Settings =
            serde_json::from_str(r#"{"n": "auto", "gamma1": 0.4, "seed": 3, "n_tau": 1000}"#)
                .unwrap();
        assert_eq!(s.given(Param::N), Some(Value::Auto));
        assert_eq!(s.given(Param::NTau), Some(Value::Float(1000.0)));
        assert_eq!(s.given(Param::Seed), Some(Value::Int(3)));
        assert_eq!(s.resolve().unwrap().n, 2000);
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(text, r#"{"n":"auto","gamma1":0.4,"n_tau":1000.0,"seed":3}"#);
        let back: Settings = serde_json::from_str(&text).unwrap();
        assert_eq!(back.resolve().unwrap(), s.resolve().unwrap());
    }

    #[test]
    fn a_categorical_row_reads_and_writes_by_name() {
        let s: Settings =
            serde_json::from_str(r#"{"size_dist": "lognormal", "size_sd": 0.2}"#).unwrap();
        assert_eq!(s.given(Param::SizeDist), Some(Value::Int(1)));
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(text, r#"{"size_dist":"lognormal","size_sd":0.2}"#);
        for (text, want) in [
            (
                r#"{"size_dist": "gauss"}"#,
                "`size_dist` = \"gauss\" is not one of",
            ),
            (r#"{"size_dist": 1}"#, "`size_dist` must be a name"),
        ] {
            let e = serde_json::from_str::<Settings>(text)
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{text}: {e}");
        }
    }

    #[test]
    fn a_bad_key_or_value_is_named() {
        for (text, want) in [
            (r#"{"gama1": 0.4}"#, "unknown parameter `gama1`"),
            (r#"{"seed": "auto"}"#, "`seed` = \"auto\" is not a number"),
            (r#"{"n": 2.5}"#, "`n` = 2.5 is not an integer"),
            (
                r#"{"history_stride": 10}"#,
                "unknown parameter `history_stride`",
            ),
        ] {
            let e = serde_json::from_str::<Settings>(text)
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{text}: {e}");
        }
    }
}
