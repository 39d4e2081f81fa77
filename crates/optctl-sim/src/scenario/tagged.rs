//! Internally tagged sections whose tag may be left out (`[reference]` without `type`,
//! `[controller]` without `law`): the table is read whole, the default tag inserted, and
//! the tagged enum deserialized from it. A key that the chosen kind does not take is an
//! error naming the key, the kind and the keys it takes, and the kinds the key belongs to:
//! found by reading the key alone under every other kind (their names from the error of
//! an unknown kind), so the lists cannot drift from the enum.

use serde::de::{DeserializeOwned, Error};
use serde::{Deserialize, Deserializer};

/// Deserializes the internally tagged `T` from a table whose `tag` defaults to `default`.
pub(crate) fn with_default_tag<'de, D, T>(d: D, tag: &str, default: &str) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: DeserializeOwned,
{
    let mut table = toml::Table::deserialize(d)?;
    table
        .entry(tag)
        .or_insert_with(|| toml::Value::String(default.into()));
    T::deserialize(toml::Value::Table(table.clone()))
        .map_err(|e| D::Error::custom(explain::<T>(&table, tag, e.message())))
}

/// The backquoted names of `text`, in order.
fn quoted(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// `msg` with, for an unknown key, the kind it was given under and the other kinds that
/// take it.
fn explain<T: DeserializeOwned>(table: &toml::Table, tag: &str, msg: &str) -> String {
    let Some(rest) = msg.strip_prefix("unknown field `") else {
        return msg.to_string();
    };
    let Some(key) = rest.split('`').next() else {
        return msg.to_string();
    };
    let (Some(kind), Some(value)) = (table.get(tag).and_then(|v| v.as_str()), table.get(key))
    else {
        return msg.to_string();
    };
    let probe = |k: &str, with_key: bool| {
        let mut t = toml::Table::new();
        t.insert(tag.into(), toml::Value::String(k.into()));
        if with_key {
            t.insert(key.into(), value.clone());
        }
        T::deserialize(toml::Value::Table(t))
            .err()
            .map(|e| e.message().to_string())
    };
    let kinds = probe("\u{1}", false).unwrap_or_default();
    let owners: Vec<String> = quoted(&kinds)
        .into_iter()
        .skip(1)
        .filter(|k| *k != kind)
        .filter(|k| {
            probe(k, true).is_none_or(|m| !m.starts_with(&format!("unknown field `{key}`")))
        })
        .map(|k| format!("{tag} = \"{k}\""))
        .collect();
    let belongs = if owners.is_empty() {
        String::new()
    } else {
        format!("; {key} is a key of {}", owners.join(", "))
    };
    let takes = msg
        .split_once(", expected ")
        .map_or(String::new(), |(_, e)| e.replace("one of ", ""));
    format!(
        "unknown field `{key}` for {tag} = \"{kind}\", which takes {takes}{belongs}",
        takes = if takes.is_empty() {
            "no other key".into()
        } else {
            takes
        }
    )
}
