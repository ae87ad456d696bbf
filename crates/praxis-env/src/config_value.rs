//! Env configs read from their settings through serde, as the learners' configs are: each
//! env's config is a struct deriving `Deserialize` with `#[serde(default,
//! deny_unknown_fields)]`, and its settings — `key=value` text from the CLI and config
//! files, or typed values from Python's keyword arguments — are deserialized into it by
//! [`read_config`]. A value is parsed by the type of its field (`"0.02"` or `0.02` into an
//! `f64`, `"SHOULDER,ELBOW"` or a list into a `Vec`), an unknown key is refused naming the
//! keys there are, and a bad value naming key, value and the rule it breaks.

use std::fmt;

use serde::de::{self, DeserializeOwned, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use crate::EnvError;

/// One setting's value as given: text (`key=value` pairs) or a typed value (Python).
#[derive(Debug, Clone, PartialEq)]
pub enum ConfigValue {
    /// Text, parsed by the field's type (a list: comma-separated).
    Text(String),
    /// A boolean.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A number.
    Float(f64),
    /// A list.
    List(Vec<ConfigValue>),
}

impl fmt::Display for ConfigValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigValue::Text(s) => f.write_str(s),
            ConfigValue::Bool(b) => write!(f, "{b}"),
            ConfigValue::Int(i) => write!(f, "{i}"),
            ConfigValue::Float(x) => write!(f, "{x}"),
            ConfigValue::List(items) => {
                let parts: Vec<String> = items.iter().map(ToString::to_string).collect();
                f.write_str(&parts.join(","))
            }
        }
    }
}

/// Settings: `(key, value)` in the order given.
pub type Settings = Vec<(String, ConfigValue)>;

/// `key=value` text pairs as settings.
pub fn text_settings(pairs: &[(String, String)]) -> Settings {
    pairs
        .iter()
        .map(|(k, v)| (k.clone(), ConfigValue::Text(v.clone())))
        .collect()
}

/// The config `T` of env `env` from its `settings` (over `T`'s defaults).
pub fn read_config<T: DeserializeOwned>(
    env: &str,
    settings: &[(String, ConfigValue)],
) -> Result<T, EnvError> {
    let map = SettingsMap {
        items: settings.iter(),
        value: None,
    };
    T::deserialize(map).map_err(|e| match e.unknown {
        Some((key, known)) => EnvError::UnknownConfigKey {
            env: env.to_owned(),
            key,
            known: known.join(", "),
        },
        None => {
            let key = e.key.unwrap_or_else(|| "config".into());
            // A key given twice: its values, all of them.
            let value = e.value.unwrap_or_else(|| {
                let given: Vec<String> = settings
                    .iter()
                    .filter(|(k, _)| *k == key)
                    .map(|(_, v)| v.to_string())
                    .collect();
                given.join("' and '")
            });
            EnvError::BadConfigValue {
                env: env.to_owned(),
                key,
                value,
                why: e.why,
            }
        }
    })
}

/// A deserialization error: what is wrong, and where (set by the map as it goes).
#[derive(Debug)]
pub struct ConfigError {
    why: String,
    key: Option<String>,
    value: Option<String>,
    unknown: Option<(String, &'static [&'static str])>,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.why)
    }
}

impl std::error::Error for ConfigError {}

impl de::Error for ConfigError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        ConfigError {
            why: msg.to_string(),
            key: None,
            value: None,
            unknown: None,
        }
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        ConfigError {
            unknown: Some((field.to_owned(), expected)),
            ..de::Error::custom(format!("unknown key {field}"))
        }
    }

    fn duplicate_field(field: &'static str) -> Self {
        ConfigError {
            key: Some(field.to_owned()),
            ..de::Error::custom("given more than once (give each key once)")
        }
    }
}

fn bad(why: &str) -> ConfigError {
    de::Error::custom(why)
}

/// The settings as a map of keys to values.
struct SettingsMap<'a> {
    items: std::slice::Iter<'a, (String, ConfigValue)>,
    value: Option<&'a (String, ConfigValue)>,
}

impl<'de> Deserializer<'de> for SettingsMap<'_> {
    type Error = ConfigError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        visitor.visit_map(self)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map struct enum
        identifier ignored_any
    }
}

impl<'de> MapAccess<'de> for SettingsMap<'_> {
    type Error = ConfigError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, ConfigError> {
        let Some(item) = self.items.next() else {
            return Ok(None);
        };
        self.value = Some(item);
        let key: de::value::StrDeserializer<'_, ConfigError> = item.0.as_str().into_deserializer();
        seed.deserialize(key).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, ConfigError> {
        let (key, value) = self
            .value
            .take()
            .ok_or_else(|| bad("a value without its key"))?;
        seed.deserialize(ValueDeserializer(value)).map_err(|mut e| {
            e.key.get_or_insert_with(|| key.clone());
            e.value.get_or_insert_with(|| value.to_string());
            e
        })
    }
}

/// One value, deserialized by the type asked for.
struct ValueDeserializer<'a>(&'a ConfigValue);

impl ValueDeserializer<'_> {
    fn integer(&self) -> Result<i128, ConfigError> {
        match self.0 {
            ConfigValue::Text(s) => s
                .trim()
                .parse::<i128>()
                .map_err(|_| bad("expected an integer")),
            ConfigValue::Int(i) => Ok(i128::from(*i)),
            _ => Err(bad("expected an integer")),
        }
    }

    fn number(&self) -> Result<f64, ConfigError> {
        match self.0 {
            ConfigValue::Text(s) => s
                .trim()
                .parse::<f64>()
                .map_err(|_| bad("expected a number")),
            ConfigValue::Int(i) => Ok(*i as f64),
            ConfigValue::Float(x) => Ok(*x),
            _ => Err(bad("expected a number")),
        }
    }

    fn items(&self) -> Vec<ConfigValue> {
        match self.0 {
            ConfigValue::Text(s) => s
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(|s| ConfigValue::Text(s.to_owned()))
                .collect(),
            ConfigValue::List(items) => items.clone(),
            other => vec![other.clone()],
        }
    }
}

macro_rules! integer_methods {
    ($($method:ident => $visit:ident: $ty:ty),* $(,)?) => {
        $(fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
            let i = self.integer()?;
            let v = <$ty>::try_from(i).map_err(|_| bad(concat!("out of range for ", stringify!($ty))))?;
            visitor.$visit(v)
        })*
    };
}

impl<'de> Deserializer<'de> for ValueDeserializer<'_> {
    type Error = ConfigError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        match self.0 {
            ConfigValue::Text(s) => visitor.visit_str(s),
            ConfigValue::Bool(b) => visitor.visit_bool(*b),
            ConfigValue::Int(i) => visitor.visit_i64(*i),
            ConfigValue::Float(x) => visitor.visit_f64(*x),
            ConfigValue::List(items) => visitor.visit_seq(de::value::SeqDeserializer::new(
                items.iter().map(ValueDeserializer),
            )),
        }
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        match self.0 {
            ConfigValue::Bool(b) => visitor.visit_bool(*b),
            ConfigValue::Text(s) => match s.trim() {
                "true" => visitor.visit_bool(true),
                "false" => visitor.visit_bool(false),
                _ => Err(bad("expected true or false")),
            },
            _ => Err(bad("expected true or false")),
        }
    }

    integer_methods! {
        deserialize_i8 => visit_i8: i8,
        deserialize_i16 => visit_i16: i16,
        deserialize_i32 => visit_i32: i32,
        deserialize_i64 => visit_i64: i64,
        deserialize_u8 => visit_u8: u8,
        deserialize_u16 => visit_u16: u16,
        deserialize_u32 => visit_u32: u32,
        deserialize_u64 => visit_u64: u64,
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        visitor.visit_f32(self.number()? as f32)
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        visitor.visit_f64(self.number()?)
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        visitor.visit_string(self.0.to_string())
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        visitor.visit_string(self.0.to_string())
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        match self.0 {
            ConfigValue::Text(s) if s.trim() == "none" => visitor.visit_none(),
            _ => visitor.visit_some(self),
        }
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        let items = self.items();
        visitor.visit_seq(de::value::SeqDeserializer::new(
            items.iter().map(ValueDeserializer),
        ))
    }

    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        _len: usize,
        visitor: V,
    ) -> Result<V::Value, ConfigError> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, ConfigError> {
        match self.0 {
            ConfigValue::Text(s) => {
                let s: de::value::StrDeserializer<'_, ConfigError> = s.trim().into_deserializer();
                visitor.visit_enum(s)
            }
            _ => Err(bad("expected one of the names")),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, ConfigError> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, ConfigError> {
        visitor.visit_unit()
    }

    serde::forward_to_deserialize_any! {
        i128 u128 char bytes byte_buf unit unit_struct tuple_struct map struct
    }
}

impl<'de> IntoDeserializer<'de, ConfigError> for ValueDeserializer<'_> {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

/// Range checks and special forms, for `#[serde(deserialize_with = …)]`.
pub(crate) mod field {
    use super::*;

    /// A finite number > 0.
    pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(de::Error::custom("expected a positive number"))
        }
    }

    /// A finite number > 0, if given.
    pub fn positive_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        positive(d).map(Some)
    }

    /// A finite number ≥ 0.
    pub fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(de::Error::custom("expected a number ≥ 0"))
        }
    }

    /// An integer > 0.
    pub fn count<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
        let v =
            u64::deserialize(d).map_err(|_| de::Error::custom("expected a positive integer"))?;
        match usize::try_from(v) {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(de::Error::custom("expected a positive integer")),
        }
    }

    /// An integer > 0, if given.
    pub fn count_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
        count(d).map(Some)
    }

    /// An image side in pixels: 1 to 4096.
    pub fn image_size<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
        let n = count(d)?;
        if n > 4096 {
            return Err(de::Error::custom("at most 4096 pixels"));
        }
        Ok(n)
    }

    /// A point `x,y,z` of finite numbers.
    pub fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
        let v = Vec::<f64>::deserialize(d).map_err(|_| de::Error::custom("expected x,y,z"))?;
        let p: [f64; 3] = v
            .try_into()
            .map_err(|_| de::Error::custom("expected x,y,z"))?;
        if p.iter().any(|x| !x.is_finite()) {
            return Err(de::Error::custom("expected finite x,y,z"));
        }
        Ok(p)
    }

    /// Enabled joints: `all` (`None`: the env's default set) or names and aliases,
    /// comma-separated or a list.
    pub fn dof<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<String>>, D::Error> {
        struct Dof;
        impl<'de> Visitor<'de> for Dof {
            type Value = Option<Vec<String>>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("all, or joint names")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Self::Value, E> {
                Ok(match s.trim() {
                    "all" => None,
                    s => Some(
                        s.split(',')
                            .map(str::trim)
                            .filter(|s| !s.is_empty())
                            .map(str::to_owned)
                            .collect(),
                    ),
                })
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut names = Vec::new();
                while let Some(n) = seq.next_element::<String>()? {
                    names.push(n.trim().to_owned());
                }
                Ok(Some(names))
            }
        }
        d.deserialize_any(Dof)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Default, PartialEq, Deserialize)]
    #[serde(default, deny_unknown_fields)]
    struct Probe {
        #[serde(deserialize_with = "field::positive")]
        timestep: f64,
        #[serde(deserialize_with = "field::count")]
        frame_skip: usize,
        flag: bool,
        #[serde(deserialize_with = "field::dof")]
        dof: Option<Vec<String>>,
        #[serde(deserialize_with = "field::point")]
        eye: [f64; 3],
        mode: Option<Mode>,
    }

    #[derive(Debug, PartialEq, Deserialize)]
    #[serde(rename_all = "kebab-case")]
    enum Mode {
        #[serde(alias = "rbs")]
        ResetBased,
        Dynamic,
    }

    fn text(pairs: &[(&str, &str)]) -> Settings {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), ConfigValue::Text(v.to_string())))
            .collect()
    }

    #[test]
    fn text_and_typed_settings_read_alike() {
        let a: Probe = read_config(
            "E",
            &text(&[
                ("timestep", "0.02"),
                ("frame_skip", "4"),
                ("flag", "true"),
                ("dof", "SHOULDER, ELBOW"),
                ("eye", "1,2,3"),
                ("mode", "rbs"),
            ]),
        )
        .unwrap();
        let b: Probe = read_config(
            "E",
            &[
                ("timestep".into(), ConfigValue::Float(0.02)),
                ("frame_skip".into(), ConfigValue::Int(4)),
                ("flag".into(), ConfigValue::Bool(true)),
                (
                    "dof".into(),
                    ConfigValue::List(vec![
                        ConfigValue::Text("SHOULDER".into()),
                        ConfigValue::Text("ELBOW".into()),
                    ]),
                ),
                (
                    "eye".into(),
                    ConfigValue::List(vec![
                        ConfigValue::Int(1),
                        ConfigValue::Float(2.0),
                        ConfigValue::Int(3),
                    ]),
                ),
                ("mode".into(), ConfigValue::Text("reset-based".into())),
            ],
        )
        .unwrap();
        assert_eq!(a, b);
        assert_eq!(a.dof, Some(vec!["SHOULDER".to_owned(), "ELBOW".to_owned()]));
        assert_eq!(a.mode, Some(Mode::ResetBased));
        let all: Probe = read_config("E", &text(&[("dof", "all")])).unwrap();
        assert_eq!(all.dof, None);
    }

    #[test]
    fn bad_settings_name_the_key_the_value_and_the_rule() {
        let e = read_config::<Probe>("E", &text(&[("frame_skip", "0")])).unwrap_err();
        assert!(
            matches!(&e, EnvError::BadConfigValue { key, value, why, .. }
                if key == "frame_skip" && value == "0" && why.contains("positive integer")),
            "{e}"
        );
        let e = read_config::<Probe>("E", &text(&[("timestep", "fast")])).unwrap_err();
        assert!(
            e.to_string().contains("timestep") && e.to_string().contains("fast"),
            "{e}"
        );
        let e = read_config::<Probe>("E", &text(&[("eye", "1,2")])).unwrap_err();
        assert!(e.to_string().contains("x,y,z"), "{e}");
        let e = read_config::<Probe>("E", &text(&[("mode", "warp")])).unwrap_err();
        assert!(e.to_string().contains("reset-based"), "{e}");
        let e = read_config::<Probe>("E", &text(&[("timestepp", "1")])).unwrap_err();
        assert!(
            matches!(&e, EnvError::UnknownConfigKey { key, known, .. }
                if key == "timestepp" && known.contains("timestep, frame_skip")),
            "{e}"
        );
    }
}
