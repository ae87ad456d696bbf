//! The `info` dictionary of `reset` and `step`.

use std::collections::BTreeMap;

/// One value of an [`Info`] map.
#[derive(Debug, Clone, PartialEq)]
pub enum InfoValue {
    /// A number.
    Number(f64),
    /// A flag.
    Flag(bool),
    /// A text (e.g. the colliding link pair).
    Text(String),
    /// A vector (e.g. the target position).
    Vector(Vec<f64>),
}

/// Named extra results of `reset` and `step`, as Gymnasium's `info` dict: reward terms by
/// name, distance, energy, collision, episode statistics.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Info(pub BTreeMap<String, InfoValue>);

impl Info {
    /// An empty map.
    pub fn new() -> Info {
        Info::default()
    }
    /// Insert a number.
    pub fn number(&mut self, key: &str, v: f64) -> &mut Self {
        self.0.insert(key.to_owned(), InfoValue::Number(v));
        self
    }
    /// Insert a flag.
    pub fn flag(&mut self, key: &str, v: bool) -> &mut Self {
        self.0.insert(key.to_owned(), InfoValue::Flag(v));
        self
    }
    /// Insert a text.
    pub fn text(&mut self, key: &str, v: impl Into<String>) -> &mut Self {
        self.0.insert(key.to_owned(), InfoValue::Text(v.into()));
        self
    }
    /// Insert a vector.
    pub fn vector(&mut self, key: &str, v: Vec<f64>) -> &mut Self {
        self.0.insert(key.to_owned(), InfoValue::Vector(v));
        self
    }
    /// A number by key.
    pub fn get_number(&self, key: &str) -> Option<f64> {
        match self.0.get(key) {
            Some(InfoValue::Number(v)) => Some(*v),
            _ => None,
        }
    }
    /// A flag by key.
    pub fn get_flag(&self, key: &str) -> Option<bool> {
        match self.0.get(key) {
            Some(InfoValue::Flag(v)) => Some(*v),
            _ => None,
        }
    }
    /// A text by key.
    pub fn get_text(&self, key: &str) -> Option<&str> {
        match self.0.get(key) {
            Some(InfoValue::Text(v)) => Some(v),
            _ => None,
        }
    }
    /// A vector by key.
    pub fn get_vector(&self, key: &str) -> Option<&[f64]> {
        match self.0.get(key) {
            Some(InfoValue::Vector(v)) => Some(v),
            _ => None,
        }
    }
    /// Whether a key is present.
    pub fn contains(&self, key: &str) -> bool {
        self.0.contains_key(key)
    }
}
