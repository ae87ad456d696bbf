//! The one codec of every run's `config.txt`: TOML through serde.
//!
//! A learner's config struct derives `Serialize`/`Deserialize` with `#[serde(default,
//! deny_unknown_fields)]`; [`to_text`] writes it and [`from_text`] reads it back, missing
//! keys keeping their defaults and unknown keys refused. Files written by praxis before
//! the configs were TOML (`key = value` lines with bare strings and comma-separated
//! lists, e.g. `hidden = 256,128`) are read too: each bare value is typed by the field's
//! type in the default config.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::ReportError;

/// Why an unsigned integer setting cannot be saved, if it cannot: `config.txt` is TOML,
/// whose integers are signed 64-bit, so values from 2⁶³ up are refused.
pub fn integer_problem(value: u64) -> Option<&'static str> {
    (value > i64::MAX as u64)
        .then_some("must be below 2^63 (config.txt stores it as a TOML integer)")
}

/// A setting outside its range: the field, its value as written, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingProblem {
    /// The config field.
    pub field: &'static str,
    /// Its value.
    pub value: String,
    /// The rule it breaks.
    pub why: &'static str,
}

fn first_breaking<T: Copy + ToString>(
    fields: &[(&'static str, T)],
    ok: impl Fn(T) -> bool,
    why: &'static str,
) -> Result<(), SettingProblem> {
    match fields.iter().find(|(_, v)| !ok(*v)) {
        Some(&(field, v)) => Err(SettingProblem {
            field,
            value: v.to_string(),
            why,
        }),
        None => Ok(()),
    }
}

/// Every one of `fields` a finite number above zero; else the first that is not.
pub fn check_positive(fields: &[(&'static str, f64)]) -> Result<(), SettingProblem> {
    first_breaking(
        fields,
        |v| v.is_finite() && v > 0.0,
        "must be a positive number",
    )
}

/// Every one of `fields` a finite number at or above zero; else the first that is not.
pub fn check_non_negative(fields: &[(&'static str, f64)]) -> Result<(), SettingProblem> {
    first_breaking(
        fields,
        |v| v.is_finite() && v >= 0.0,
        "must be a number ≥ 0",
    )
}

/// Every one of the counts `fields` at least 1; else the first that is not.
pub fn check_at_least_one(fields: &[(&'static str, usize)]) -> Result<(), SettingProblem> {
    first_breaking(fields, |v| v >= 1, "must be at least 1")
}

/// The config as TOML text.
pub fn to_text<T: Serialize>(config: &T) -> Result<String, ReportError> {
    toml::to_string(config).map_err(|e| ReportError::BadConfig {
        file: "config".into(),
        line: None,
        why: e.to_string(),
    })
}

/// Read the config file at `path` (see [`from_text`]).
pub fn read_file<T>(path: &std::path::Path) -> Result<T, ReportError>
where
    T: Serialize + DeserializeOwned + Default,
{
    let text = std::fs::read_to_string(path).map_err(|source| ReportError::Io {
        path: path.to_owned(),
        source,
    })?;
    from_text(&text, &path.display().to_string())
}

/// Read a config written by [`to_text`] (or an older `key = value` file) over the defaults;
/// `source` names the text in errors (a path, or `--set`).
pub fn from_text<T>(text: &str, source: &str) -> Result<T, ReportError>
where
    T: Serialize + DeserializeOwned + Default,
{
    overlay(&T::default(), text, source)
}

/// `base` with the keys of `text` (TOML, or `key = value` lines typed by `base`'s values)
/// replaced: what a config file or `--set key=value` does over the defaults.
pub fn overlay<T>(base: &T, text: &str, source: &str) -> Result<T, ReportError>
where
    T: Serialize + DeserializeOwned,
{
    let bad = |line: Option<usize>, why: String| ReportError::BadConfig {
        file: source.to_owned(),
        line,
        why: why.trim().to_owned(),
    };
    let mut table = toml::Table::try_from(base).map_err(|e| bad(None, e.to_string()))?;
    let given = match text.parse::<toml::Table>() {
        Ok(t) => t,
        // Not TOML: the older bare `key = value` form.
        Err(toml_error) => legacy_table(&table, text).map_err(|e| match e {
            // Neither form: report the TOML error, which names line and column.
            LegacyError::NotKeyValue => bad(None, toml_error.to_string()),
            LegacyError::Value { line, why } => bad(Some(line), why),
        })?,
    };
    for (k, v) in given {
        // A nested table (a section) replaces the keys it names, not the whole section.
        match (table.get_mut(&k), v) {
            (Some(toml::Value::Table(old)), toml::Value::Table(new)) if !is_pairs(old) => {
                old.extend(new);
            }
            (_, v) => {
                table.insert(k, v);
            }
        }
    }
    T::deserialize(table).map_err(|e| {
        let why = e.to_string();
        bad(line_of_key(text, &why), why)
    })
}

/// Whether a table holds `key = "value"` pairs (an env config), replaced as a whole.
fn is_pairs(t: &toml::Table) -> bool {
    t.values().all(toml::Value::is_str)
}

/// The line of the key a serde message quotes (`unknown field `x``, `… in `x``): the first
/// backticked word that is a key of `text`.
fn line_of_key(text: &str, why: &str) -> Option<usize> {
    let quoted: Vec<&str> = why.split('`').skip(1).step_by(2).collect();
    quoted.iter().find_map(|key| {
        let key = key.rsplit('.').next().unwrap_or(key);
        text.lines()
            .position(|l| {
                l.split('=')
                    .next()
                    .is_some_and(|k| k.trim().trim_matches('"') == key)
            })
            .map(|i| i + 1)
    })
}

enum LegacyError {
    NotKeyValue,
    Value { line: usize, why: String },
}

/// Convert `key = value` lines into a TOML table, typing each value by the default
/// config's value for that key: numbers, booleans, strings, comma-separated lists (the
/// element type from the default's list), whitespace-separated `k=v` pairs for tables.
/// A key the default leaves out (an optional value that is unset) takes `none`/`default`
/// as unset, a number as a number, anything else as a string.
fn legacy_table(defaults: &toml::Table, text: &str) -> Result<toml::Table, LegacyError> {
    let mut table = toml::Table::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let (key, value) = line.split_once('=').ok_or(LegacyError::NotKeyValue)?;
        let (key, value) = (key.trim(), value.trim());
        let bad = |why: String| LegacyError::Value {
            line: i + 1,
            why: format!("{key}: {why}"),
        };
        let typed = match defaults.get(key) {
            Some(like) => legacy_value(value, like).map_err(bad)?,
            None if value == "none" || value == "default" => continue,
            None => scalar_guess(value),
        };
        table.insert(key.to_owned(), typed);
    }
    Ok(table)
}

fn legacy_value(value: &str, like: &toml::Value) -> Result<toml::Value, String> {
    use toml::Value;
    let num_err = |kind: &str| format!("'{value}' is not {kind}");
    Ok(match like {
        Value::String(_) => Value::String(value.to_owned()),
        Value::Integer(_) => Value::Integer(
            value
                .parse::<i64>()
                .map_err(|_| num_err("a whole number"))?,
        ),
        Value::Float(_) => Value::Float(value.parse::<f64>().map_err(|_| num_err("a number"))?),
        Value::Boolean(_) => Value::Boolean(
            value
                .parse::<bool>()
                .map_err(|_| num_err("true or false"))?,
        ),
        Value::Array(items) => {
            let element = items
                .first()
                .cloned()
                .unwrap_or(Value::String(String::new()));
            Value::Array(
                value
                    .split(',')
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(|s| legacy_value(s, &element))
                    .collect::<Result<_, _>>()?,
            )
        }
        Value::Table(_) => Value::Table(
            value
                .split_whitespace()
                .map(|pair| {
                    pair.split_once('=')
                        .map(|(k, v)| (k.to_owned(), Value::String(v.to_owned())))
                        .ok_or_else(|| format!("'{pair}' is not key=value"))
                })
                .collect::<Result<_, _>>()?,
        ),
        Value::Datetime(_) => Value::String(value.to_owned()),
    })
}

fn scalar_guess(value: &str) -> toml::Value {
    if let Ok(i) = value.parse::<i64>() {
        toml::Value::Integer(i)
    } else if let Ok(x) = value.parse::<f64>() {
        toml::Value::Float(x)
    } else if let Ok(b) = value.parse::<bool>() {
        toml::Value::Boolean(b)
    } else {
        toml::Value::String(value.to_owned())
    }
}

/// Serialise and deserialise `Vec<(String, String)>` (ordered `key=value` pairs, e.g. an
/// env config) as a TOML table: `#[serde(with = "praxis_report::config_codec::pairs")]`.
pub mod pairs {
    use serde::de::{MapAccess, Visitor};
    use serde::ser::SerializeMap;
    use serde::{Deserializer, Serializer};

    /// Serialise as a map.
    pub fn serialize<S: Serializer>(v: &[(String, String)], s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(v.len()))?;
        for (k, val) in v {
            m.serialize_entry(k, val)?;
        }
        m.end()
    }

    /// Deserialise from a map, in the file's order.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(String, String)>, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Vec<(String, String)>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of key = \"value\" pairs")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, toml::Value>()? {
                    let v = match v {
                        toml::Value::String(s) => s,
                        other => other.to_string(),
                    };
                    out.push((k, v));
                }
                Ok(out)
            }
        }
        d.deserialize_map(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The range checks pass good settings and name the first bad one, with its value.
    #[test]
    fn range_checks_name_the_first_setting_out_of_range() {
        assert_eq!(check_positive(&[("a", 1.0), ("b", 1e-9)]), Ok(()));
        let p = check_positive(&[("a", 1.0), ("b", 0.0), ("c", -1.0)]).unwrap_err();
        assert_eq!(
            (p.field, p.value.as_str(), p.why),
            ("b", "0", "must be a positive number")
        );
        assert_eq!(
            check_positive(&[("nan", f64::NAN)]).unwrap_err().field,
            "nan"
        );
        assert_eq!(check_non_negative(&[("a", 0.0)]), Ok(()));
        let p = check_non_negative(&[("a", 0.0), ("inf", f64::INFINITY)]).unwrap_err();
        assert_eq!((p.field, p.why), ("inf", "must be a number ≥ 0"));
        assert_eq!(check_at_least_one(&[("n", 1)]), Ok(()));
        let p = check_at_least_one(&[("n", 1), ("m", 0)]).unwrap_err();
        assert_eq!((p.field, p.value.as_str()), ("m", "0"));
    }
}
