//! A mode's overrides (`set = { "radio.medium" = "shared" }`): values of any type written into
//! the scenario's TOML at dotted paths (`robots[0].behaviour`), before it is parsed, so a mode
//! can change what `--vary` cannot (strings, booleans, tables). The scenario's own validation
//! then names a bad key or value.

use std::collections::BTreeMap;

/// One segment of a path: a key and, for `key[k]`, an array index.
fn segment(s: &str) -> Result<(&str, Option<usize>), String> {
    match s.split_once('[') {
        None if !s.is_empty() => Ok((s, None)),
        Some((key, rest)) if !key.is_empty() => {
            let k = rest
                .strip_suffix(']')
                .and_then(|i| i.parse::<usize>().ok())
                .ok_or_else(|| format!("{s:?}: write key[INDEX]"))?;
            Ok((key, Some(k)))
        }
        _ => Err(format!("{s:?}: an empty key")),
    }
}

/// `text` (a scenario's TOML) with every `path = value` of `set` written in.
pub(crate) fn apply(text: &str, set: &BTreeMap<String, toml::Value>) -> Result<String, String> {
    if set.is_empty() {
        return Ok(text.to_string());
    }
    let mut root: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    for (path, value) in set {
        let parts: Vec<&str> = path.split('.').collect();
        let mut table = &mut root;
        for (i, part) in parts.iter().enumerate() {
            let (key, index) = segment(part).map_err(|e| format!("{path}: {e}"))?;
            let last = i + 1 == parts.len();
            match index {
                None if last => {
                    table.insert(key.to_string(), value.clone());
                }
                None => {
                    let entry = table
                        .entry(key.to_string())
                        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                    table = entry
                        .as_table_mut()
                        .ok_or_else(|| format!("{path}: {key} is not a table"))?;
                }
                Some(k) => {
                    let items = table
                        .get_mut(key)
                        .and_then(toml::Value::as_array_mut)
                        .ok_or_else(|| format!("{path}: {key} is not an array"))?;
                    let n = items.len();
                    let item = items
                        .get_mut(k)
                        .ok_or_else(|| format!("{path}: {key} has {n} entries"))?;
                    if last {
                        *item = value.clone();
                        break;
                    }
                    table = item
                        .as_table_mut()
                        .ok_or_else(|| format!("{path}: {key}[{k}] is not a table"))?;
                }
            }
        }
    }
    toml::to_string(&root).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(pairs: &[(&str, toml::Value)]) -> BTreeMap<String, toml::Value> {
        pairs
            .iter()
            .map(|(k, v)| ((*k).to_string(), v.clone()))
            .collect()
    }

    #[test]
    fn overrides_write_keys_tables_and_array_entries() {
        let text = "a = 1\n[radio]\nrange = 2.0\n[[robots]]\ncount = 1\n[[robots]]\ncount = 2\n";
        let out = apply(
            text,
            &set(&[
                ("radio.medium", toml::Value::String("shared".into())),
                ("robots[1].count", toml::Value::Integer(5)),
                ("new.deep.key", toml::Value::Boolean(true)),
            ]),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let v: toml::Table = toml::from_str(&out).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(v["radio"]["medium"].as_str(), Some("shared"));
        assert_eq!(v["radio"]["range"].as_float(), Some(2.0));
        assert_eq!(v["robots"][0]["count"].as_integer(), Some(1));
        assert_eq!(v["robots"][1]["count"].as_integer(), Some(5));
        assert_eq!(v["new"]["deep"]["key"].as_bool(), Some(true));
        for bad in [
            "robots[7].count",
            "a.b",
            "radio[0]",
            "robots[x].count",
            ".x",
        ] {
            assert!(
                apply(text, &set(&[(bad, toml::Value::Integer(1))])).is_err(),
                "{bad}"
            );
        }
        assert_eq!(apply(text, &BTreeMap::new()).as_deref(), Ok(text));
    }
}
