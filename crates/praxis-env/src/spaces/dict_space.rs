//! [`DictSpace`]: named Box spaces (Gymnasium's `spaces.Dict` of Boxes), laid end to end
//! in one flat vector in the order given.

use super::box_space::BoxSpace;

/// Named Box spaces; a value of the space is the concatenation of one value of each, in
/// the order of the entries (an env's flat observation), and [`DictSpace::range`] says
/// where each entry lies in it.
#[derive(Debug, Clone, PartialEq)]
pub struct DictSpace {
    entries: Vec<(String, BoxSpace)>,
}

impl DictSpace {
    /// The space of these entries, in this order.
    pub fn new(entries: Vec<(String, BoxSpace)>) -> DictSpace {
        DictSpace { entries }
    }
    /// The entries, in order.
    pub fn entries(&self) -> &[(String, BoxSpace)] {
        &self.entries
    }
    /// The entry named `key`.
    pub fn get(&self, key: &str) -> Option<&BoxSpace> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, s)| s)
    }
    /// Where entry `key` lies in a flat value.
    pub fn range(&self, key: &str) -> Option<std::ops::Range<usize>> {
        let mut start = 0;
        for (k, s) in &self.entries {
            if k == key {
                return Some(start..start + s.dim());
            }
            start += s.dim();
        }
        None
    }
    /// The length of a flat value.
    pub fn flat_dim(&self) -> usize {
        self.entries.iter().map(|(_, s)| s.dim()).sum()
    }
    /// The flat Box space (the entries' bounds end to end).
    pub fn flat(&self) -> BoxSpace {
        let low = self
            .entries
            .iter()
            .flat_map(|(_, s)| s.low().to_vec())
            .collect();
        let high = self
            .entries
            .iter()
            .flat_map(|(_, s)| s.high().to_vec())
            .collect();
        BoxSpace::new(low, high)
    }
    /// Whether the flat value `x` lies in every entry's box.
    pub fn contains(&self, x: &[f64]) -> bool {
        if x.len() != self.flat_dim() {
            return false;
        }
        let mut start = 0;
        self.entries.iter().all(|(_, s)| {
            let inside = s.contains(&x[start..start + s.dim()]);
            start += s.dim();
            inside
        })
    }
}
