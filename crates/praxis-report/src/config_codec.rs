//! The one codec of every run's `config.txt`: TOML through serde.
//!
//! A learner's config struct derives `Serialize`/`Deserialize` with `#[serde(default,
//! deny_unknown_fields)]`; [`to_text`] writes it and [`from_text`] reads it back, missing
//! keys keeping their defaults and unknown keys refused. The command line's `--set
//! KEY=VALUE` settings are laid over a config by [`overlay_pairs`], each value read as a
//! TOML value (`0.5`, `true`, `[4, 4]`), a comma-separated list (`4,4`) or else a string.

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

/// Read a config written by [`to_text`] (TOML) over the defaults; `source` names the text
/// in errors (a path).
pub fn from_text<T>(text: &str, source: &str) -> Result<T, ReportError>
where
    T: Serialize + DeserializeOwned + Default,
{
    overlay(&T::default(), text, source)
}

/// `base` with the keys of `text` (TOML) replaced: what a config file does over the
/// defaults.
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
    let given = text
        .parse::<toml::Table>()
        .map_err(|e| bad(None, e.to_string()))?;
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

/// `base` with the `KEY=VALUE` settings of `pairs` laid over it (`--set`); each value is
/// a TOML value if it reads as one (`0.5`, `true`, `"x"`, `[4, 4]`), else a comma-separated
/// list of such values or strings (`4,4`, `SHOULDER,ELBOW`), else a string; nothing (`KEY=`)
/// is an empty list. `source` names them in errors.
pub fn overlay_pairs<T>(base: &T, pairs: &[String], source: &str) -> Result<T, ReportError>
where
    T: Serialize + DeserializeOwned,
{
    let mut text = String::new();
    for pair in pairs {
        let (k, v) = pair.split_once('=').ok_or_else(|| ReportError::BadConfig {
            file: source.to_owned(),
            line: None,
            why: format!("{pair}: expected KEY=VALUE"),
        })?;
        let (k, v) = (k.trim(), v.trim());
        let reads = |candidate: &str| format!("x = {candidate}").parse::<toml::Table>().is_ok();
        let scalar = |item: &str| {
            if reads(item) {
                item.to_owned()
            } else {
                toml::Value::String(item.to_owned()).to_string()
            }
        };
        let value = if v.is_empty() {
            // Nothing given: an empty list (`training_targets=`).
            "[]".to_owned()
        } else if reads(v) {
            v.to_owned()
        } else if v.contains(',') {
            let items: Vec<String> = v.split(',').map(|i| scalar(i.trim())).collect();
            format!("[{}]", items.join(", "))
        } else {
            scalar(v)
        };
        text.push_str(&format!("{k} = {value}\n"));
    }
    overlay(base, &text, source)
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
