//! `[controller.model]` starts from `[plant]` as written and overrides only the keys it
//! gives. Algorithm: when the controller's section names no `model` kind, or the plant's,
//! every key of the plant section it does not give is copied into it (`urdf`, `gravity`,
//! `mimic`, `strict`, `scale`, `payload`, `friction`, `armature`, the two-link constants,
//! ...: whole values (`coulomb_velocity` only with the plant's `friction`), a
//! table such as `scale` is replaced, not merged); a section of another kind is written
//! whole and inherits nothing. The merge is done once, on the file's tables, before the
//! sections are read, so it never sees a perturbed plant: a sweep merges the base
//! scenario's plant before it sets its `plant.` keys.

use std::borrow::Borrow;
use std::hash::Hash;

use toml::de::{DeTable, DeValue};
use toml::map::Map;

/// Copies into `model` every entry of `plant` it lacks, when `model`'s kind (`model` key,
/// read by `kind`) is absent or the plant's.
fn merge<K, V>(plant: &Map<K, V>, model: &mut Map<K, V>, kind: impl Fn(&V) -> Option<&str>)
where
    K: Ord + Hash + Borrow<str> + Clone,
    V: Clone,
{
    let plant_kind = plant.get("model").and_then(&kind);
    let model_kind = model.get("model").and_then(&kind);
    if model_kind.is_some() && model_kind != plant_kind {
        return;
    }
    // `coulomb_velocity` belongs to the plant's friction: a section that sets its own
    // `friction` (e.g. "none", for an uncompensated loop) does not inherit it.
    let own_friction = model.contains_key("friction");
    for (k, v) in plant.iter() {
        if own_friction && k.borrow() == "coulomb_velocity" {
            continue;
        }
        if !model.contains_key(k.borrow()) {
            model.insert(k.clone(), v.clone());
        }
    }
}

/// The merge on a scenario document as parsed (spans kept, so an error in an inherited
/// key points at the plant's text).
pub(crate) fn inherit_document(doc: &mut DeTable<'_>) {
    let Some(DeValue::Table(plant)) = doc.get("plant").map(|v| v.get_ref().clone()) else {
        return;
    };
    let Some(DeValue::Table(controller)) = doc.get_mut("controller").map(|v| v.get_mut()) else {
        return;
    };
    if let Some(DeValue::Table(model)) = controller.get_mut("model").map(|v| v.get_mut()) {
        merge(&plant, model, |v| v.get_ref().as_str());
    }
}

/// The merge on a scenario table (the sweep's base scenario): `controller.model` takes
/// the keys of `table`'s own `plant` it lacks.
pub fn inherit_table(table: &mut toml::Table) {
    let Some(toml::Value::Table(plant)) = table.get("plant").cloned() else {
        return;
    };
    if let Some(toml::Value::Table(model)) =
        table.get_mut("controller").and_then(|c| c.get_mut("model"))
    {
        merge(&plant, model, |v| v.as_str());
    }
}
