//! A scenario given as a Python dict, written as the TOML text it stands for, so that it
//! is read exactly as a scenario file is (the same keys, defaults, checks and messages).
//!
//! dict -> table (keys are strings; a `None` value leaves the key out), list/tuple ->
//! array, bool, int, float, str; numpy arrays and scalars through `tolist()`, paths
//! through `os.fspath`.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The TOML text of the scenario `dict`, or the reason it has none (naming the key).
pub fn scenario_text(dict: &Bound<'_, PyDict>) -> Result<String, String> {
    let table = table(dict, "")?;
    toml::to_string(&table).map_err(|e| format!("cannot write the scenario as TOML: {e}"))
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn table(dict: &Bound<'_, PyDict>, path: &str) -> Result<toml::Table, String> {
    let mut t = toml::Table::new();
    for (k, v) in dict.iter() {
        let key = k
            .cast::<PyString>()
            .map_err(|_| format!("{}: keys must be strings", display(path)))?
            .to_string();
        if v.is_none() {
            continue;
        }
        let p = join(path, &key);
        t.insert(key, value(&v, &p)?);
    }
    Ok(t)
}

fn display(path: &str) -> &str {
    if path.is_empty() { "scenario" } else { path }
}

fn value(v: &Bound<'_, PyAny>, path: &str) -> Result<toml::Value, String> {
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if let Ok(i) = v.cast::<PyInt>() {
        return i
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| format!("{path}: integer {i} does not fit in 64 bits"));
    }
    if let Ok(f) = v.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_string()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(table(d, path)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (k, item) in v.try_iter().map_err(|e| e.to_string())?.enumerate() {
            let item = item.map_err(|e| e.to_string())?;
            let p = format!("{path}[{k}]");
            if item.is_none() {
                return Err(format!("{p}: None cannot stand in an array"));
            }
            out.push(value(&item, &p)?);
        }
        return Ok(toml::Value::Array(out));
    }
    if v.hasattr("tolist").unwrap_or(false) {
        let l = v
            .call_method0("tolist")
            .map_err(|e| format!("{path}: {e}"))?;
        return value(&l, path);
    }
    if v.hasattr("__fspath__").unwrap_or(false) {
        let os = v.py().import("os").map_err(|e| e.to_string())?;
        let s = os
            .call_method1("fspath", (v,))
            .map_err(|e| format!("{path}: {e}"))?;
        return value(&s, path);
    }
    let kind = v
        .get_type()
        .name()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "?".into());
    Err(format!(
        "{path}: a {kind} cannot be written in a scenario (numbers, strings, booleans, lists and dicts can)"
    ))
}
