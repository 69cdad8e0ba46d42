//! Values of a vehicle file set from outside it: a [`KeyPath`] names one or more values of the
//! TOML document (`wheelset.flange_back_spacing_m`, `body[body].mass_kg`,
//! `element[*].at_m[1]`), and [`apply`] writes a value there before the file is read as a
//! [`super::Vehicle`], so every check of the file also checks the set value.
//!
//! Path syntax: keys joined by `.`; after a key, `[i]` picks element `i` (0-based) of an
//! array, `[name]` the table of an array of tables whose `name` is `name`, and `[*]` every
//! element. A missing key of a table is created (so an optional section such as
//! `[smoothing]` can be set); a missing array element or name is an error.

use std::fmt;
use std::str::FromStr;

/// One step of a [`KeyPath`].
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
    Named(String),
    All,
}

/// A path to values of a vehicle file (see the module doc).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyPath {
    text: String,
    steps: Vec<Step>,
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl FromStr for KeyPath {
    type Err = String;

    fn from_str(text: &str) -> Result<KeyPath, String> {
        let bad = |why: &str| format!("key path `{text}`: {why}");
        let mut steps = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            let key = key.trim();
            if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(bad(
                    "every part must start with a key of letters, digits and _",
                ));
            }
            steps.push(Step::Key(key.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(|| bad("unclosed ["))?;
                if !rest.starts_with('[') {
                    return Err(bad("expected [ after ]"));
                }
                let inner = rest[1..close].trim();
                steps.push(match inner {
                    "" => return Err(bad("empty []")),
                    "*" => Step::All,
                    _ => match inner.parse::<usize>() {
                        Ok(i) => Step::Index(i),
                        Err(_) => Step::Named(inner.to_string()),
                    },
                });
                rest = &rest[close + 1..];
            }
        }
        Ok(KeyPath {
            text: text.to_string(),
            steps,
        })
    }
}

/// Writes `value` at every place `path` names in `document`; how many values were set.
/// Errors name the path and what is missing or of the wrong kind.
pub fn apply(
    document: &mut toml::Value,
    path: &KeyPath,
    value: &toml::Value,
) -> Result<usize, String> {
    let set = set_at(document, &path.steps, value).map_err(|why| format!("{path}: {why}"))?;
    if set == 0 {
        return Err(format!("{path}: names no value of the file"));
    }
    Ok(set)
}

fn set_at(node: &mut toml::Value, steps: &[Step], value: &toml::Value) -> Result<usize, String> {
    let Some((step, rest)) = steps.split_first() else {
        if node.is_table() || (node.is_array() && !value.is_array()) {
            return Err("names a table or an array, not a value".into());
        }
        *node = value.clone();
        return Ok(1);
    };
    match step {
        Step::Key(key) => {
            let table = node
                .as_table_mut()
                .ok_or_else(|| format!("`{key}` is looked up in something that is not a table"))?;
            if !table.contains_key(key) {
                if rest.is_empty() {
                    table.insert(key.clone(), value.clone());
                    return Ok(1);
                }
                if !matches!(rest[0], Step::Key(_)) {
                    return Err(format!("the file has no `{key}`"));
                }
                table.insert(key.clone(), toml::Value::Table(toml::Table::new()));
            }
            set_at(table.get_mut(key).expect("present"), rest, value)
        }
        Step::Index(i) => {
            let array = as_array(node)?;
            let len = array.len();
            let item = array
                .get_mut(*i)
                .ok_or_else(|| format!("index {i} beyond the {len} elements"))?;
            set_at(item, rest, value)
        }
        Step::Named(name) => {
            let array = as_array(node)?;
            let item = array
                .iter_mut()
                .find(|t| t.get("name").and_then(|n| n.as_str()) == Some(name.as_str()))
                .ok_or_else(|| format!("no element named `{name}`"))?;
            set_at(item, rest, value)
        }
        Step::All => {
            let mut set = 0;
            for item in as_array(node)? {
                set += set_at(item, rest, value)?;
            }
            Ok(set)
        }
    }
}

fn as_array(node: &mut toml::Value) -> Result<&mut Vec<toml::Value>, String> {
    node.as_array_mut()
        .ok_or_else(|| "[..] selects from something that is not an array".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> toml::Value {
        toml::from_str(
            r#"
            name = "x"
            [wheelset]
            mass_kg = 1000.0
            [[element]]
            name = "primary lead"
            at_m = [3.0, 1.0, 0.0]
            [[element]]
            name = "primary trail"
            at_m = [-3.0, 1.0, 0.0]
            "#,
        )
        .unwrap()
    }

    fn set(d: &mut toml::Value, path: &str, v: f64) -> Result<usize, String> {
        apply(d, &path.parse()?, &toml::Value::Float(v))
    }

    #[test]
    fn sets_keys_indices_names_and_all() {
        let mut d = doc();
        assert_eq!(set(&mut d, "wheelset.mass_kg", 1200.0), Ok(1));
        assert_eq!(d["wheelset"]["mass_kg"].as_float(), Some(1200.0));
        assert_eq!(set(&mut d, "element[primary trail].at_m[1]", 0.9), Ok(1));
        assert_eq!(d["element"][1]["at_m"][1].as_float(), Some(0.9));
        assert_eq!(d["element"][0]["at_m"][1].as_float(), Some(1.0));
        assert_eq!(set(&mut d, "element[*].at_m[1]", 1.1), Ok(2));
        assert_eq!(d["element"][0]["at_m"][1].as_float(), Some(1.1));
        assert_eq!(set(&mut d, "element[0].at_m[0]", 2.5), Ok(1));
        assert_eq!(d["element"][0]["at_m"][0].as_float(), Some(2.5));
        // A missing section is created.
        assert_eq!(set(&mut d, "smoothing.wheel_length_m", 1e-3), Ok(1));
        assert_eq!(d["smoothing"]["wheel_length_m"].as_float(), Some(1e-3));
    }

    #[test]
    fn refuses_what_is_not_there_or_not_a_value() {
        let mut d = doc();
        for (path, needle) in [
            ("element[rear].at_m[1]", "no element named `rear`"),
            ("element[5].at_m", "index 5 beyond the 2"),
            ("wheelset", "names a table"),
            ("element[0].at_m", "names a table or an array"),
            ("name[0]", "not an array"),
        ] {
            let e = set(&mut d, path, 1.0).unwrap_err();
            assert!(e.contains(needle) && e.contains(path), "{path}: {e}");
        }
        for bad in ["", "a..b", "a[", "a[]", "a]x", "wheel set.m"] {
            assert!(bad.parse::<KeyPath>().is_err(), "{bad}");
        }
    }
}
