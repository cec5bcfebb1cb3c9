//! Valid PDDL identifiers for landmark and task names, and the map back.
//!
//! PDDL names are case-insensitive (LPG-td and Metric-FF print them upper-case, ENHSP lower-case), start with
//! a letter and hold letters, digits, `-` and `_`. A name becomes: a kind prefix (`l-` for landmarks, `t-` for
//! tasks, so no object can be a keyword or start with a digit), then the name lower-cased with every other
//! character replaced by `_`; a clash (`"A"` and `"a"`, `"a b"` and `"a_b"`) gets a `-2`, `-3`, ... suffix.

use std::collections::BTreeMap;

/// A two-way map between original names and the PDDL identifiers given to them.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct NameMap<K> {
    to_pddl: BTreeMap<K, String>,
    from_pddl: BTreeMap<String, K>,
}

impl<K: Ord + Copy> NameMap<K> {
    /// An empty map.
    pub fn new() -> Self {
        Self {
            to_pddl: BTreeMap::new(),
            from_pddl: BTreeMap::new(),
        }
    }

    /// Gives `key` (named `name`) an identifier starting with `prefix` and returns it. Keys are added once.
    pub fn insert(&mut self, key: K, prefix: &str, name: &str) -> &str {
        if !self.to_pddl.contains_key(&key) {
            let base = format!("{prefix}{}", sanitize(name));
            let mut id = base.clone();
            let mut k = 2;
            while self.from_pddl.contains_key(&id) {
                id = format!("{base}-{k}");
                k += 1;
            }
            self.from_pddl.insert(id.clone(), key);
            self.to_pddl.insert(key, id);
        }
        &self.to_pddl[&key]
    }

    /// The identifier of `key`.
    pub fn pddl(&self, key: K) -> Option<&str> {
        self.to_pddl.get(&key).map(String::as_str)
    }

    /// The key behind an identifier, in any case.
    pub fn key(&self, pddl: &str) -> Option<K> {
        self.from_pddl.get(&pddl.to_ascii_lowercase()).copied()
    }

    /// Identifiers and keys, in identifier order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, K)> + '_ {
        self.from_pddl.iter().map(|(s, &k)| (s.as_str(), k))
    }
}

/// Lower-cases `name` and replaces every character PDDL does not allow in a name by `_` (an empty name
/// becomes `_`).
pub fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| match c.to_ascii_lowercase() {
            c @ ('a'..='z' | '0'..='9' | '-' | '_') => c,
            _ => '_',
        })
        .collect();
    if s.is_empty() {
        "_".to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitizes_and_dedups() {
        assert_eq!(sanitize("Shelf A/3"), "shelf_a_3");
        assert_eq!(sanitize("é"), "_");
        assert_eq!(sanitize(""), "_");
        let mut m = NameMap::new();
        assert_eq!(m.insert(0u32, "l-", "A"), "l-a");
        assert_eq!(m.insert(1, "l-", "a"), "l-a-2");
        assert_eq!(m.insert(2, "l-", "a-2"), "l-a-2-2");
        assert_eq!(m.insert(0, "l-", "ignored"), "l-a");
        assert_eq!(m.key("L-A-2"), Some(1));
        assert_eq!(m.key("l-b"), None);
        assert_eq!(m.pddl(2), Some("l-a-2-2"));
        assert_eq!(m.iter().count(), 3);
    }
}
