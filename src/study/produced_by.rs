//! What the user typed for a study, echoed in its outputs' `produced_by`
//! and kept in its manifest: one record for every study.

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

/// What the user typed for a study: the robot as named and each setting
/// as typed, in the order given; not used to compute anything. It
/// serialises as one JSON object, `config` first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProducedBy {
    /// The robot, as named: a path as given or `NAME (shipped)`; `None`
    /// for the default robot.
    pub config: Option<String>,
    /// Each setting as typed, by name, in order.
    pub typed: Vec<(String, Value)>,
}

impl ProducedBy {
    /// The record of the robot named `config`, nothing typed yet.
    pub fn new(config: Option<String>) -> ProducedBy {
        ProducedBy {
            config,
            typed: Vec::new(),
        }
    }

    /// The record with the setting `name` typed as `value`.
    pub fn with(mut self, name: &str, value: impl Serialize) -> ProducedBy {
        let value = serde_json::to_value(value).expect("a setting serialises");
        self.typed.push((name.to_string(), value));
        self
    }

    /// The setting `name` as typed, or JSON `null`.
    pub fn get(&self, name: &str) -> &Value {
        self.typed
            .iter()
            .find(|(n, _)| n == name)
            .map_or(&Value::Null, |(_, v)| v)
    }

    /// The `produced_by` object of an output: the program, the crate's
    /// version, the robot, every typed setting and `extra` (an object of
    /// what the study adds, such as its model's name).
    pub fn json(&self, program: &str, extra: Value) -> Value {
        let mut doc = json!({
            "program": program,
            "version": env!("CARGO_PKG_VERSION"),
            "config": self.config,
        });
        let map = doc.as_object_mut().expect("an object");
        for (name, value) in &self.typed {
            map.insert(name.clone(), value.clone());
        }
        if let Value::Object(more) = extra {
            map.extend(more);
        }
        doc
    }
}

impl Serialize for ProducedBy {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(1 + self.typed.len()))?;
        map.serialize_entry("config", &self.config)?;
        for (name, value) in &self.typed {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ProducedBy {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Entries;
        impl<'de> Visitor<'de> for Entries {
            type Value = ProducedBy;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of what the user typed")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut a: A,
            ) -> std::result::Result<ProducedBy, A::Error> {
                let mut record = ProducedBy::default();
                while let Some(name) = a.next_key::<String>()? {
                    if name == "config" {
                        record.config = a.next_value()?;
                    } else {
                        record.typed.push((name, a.next_value()?));
                    }
                }
                Ok(record)
            }
        }
        d.deserialize_map(Entries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_keeps_its_order_through_json_and_back() {
        let r = ProducedBy::new(Some("a.json".into()))
            .with("vary", ["radius_um=2:0.1"])
            .with("groups", None::<String>);
        let text = serde_json::to_string(&r).unwrap();
        assert_eq!(
            text,
            r#"{"config":"a.json","vary":["radius_um=2:0.1"],"groups":null}"#
        );
        assert_eq!(serde_json::from_str::<ProducedBy>(&text).unwrap(), r);
        assert_eq!(r.get("groups"), &Value::Null);
        let doc = r.json("twotail x", json!({"model": "steady"}));
        assert_eq!(doc["model"], "steady");
        assert_eq!(doc["vary"][0], "radius_um=2:0.1");
        assert_eq!(doc["program"], "twotail x");
    }
}
