//! Internally tagged sections whose tag may be left out (`[reference]` without `type`,
//! `[controller]` without `law`): the table is read whole, the default tag inserted, and
//! the tagged enum deserialized from it.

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
    T::deserialize(toml::Value::Table(table)).map_err(|e| D::Error::custom(e.message()))
}
