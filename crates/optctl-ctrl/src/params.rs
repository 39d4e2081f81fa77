//! Selection of the unknown parameters theta of eq (47) among a model's parameters.
//!
//! Each entry is a full parameter name (`panda_link7.m`) or a body name (`panda_link7`,
//! meaning all parameters of that body).

use crate::error::CtrlError;

/// Resolves `names` to indices into `param_names` (in the order given; a body expands to
/// its parameters in model order). Unknown names give an error with the closest
/// candidates; duplicates are an error.
pub fn select_parameters(
    names: &[impl AsRef<str>],
    param_names: &[String],
    body_names: &[String],
) -> Result<Vec<usize>, CtrlError> {
    let mut out: Vec<usize> = Vec::new();
    for name in names {
        let name = name.as_ref();
        let found: Vec<usize> = if body_names.iter().any(|b| b == name) {
            let prefix = format!("{name}.");
            param_names
                .iter()
                .enumerate()
                .filter(|(_, p)| p.starts_with(&prefix))
                .map(|(i, _)| i)
                .collect()
        } else {
            param_names
                .iter()
                .position(|p| p == name)
                .into_iter()
                .collect()
        };
        if found.is_empty() {
            return Err(CtrlError::UnknownParameter {
                name: name.to_owned(),
                hint: suggest(name, param_names, body_names),
            });
        }
        for i in found {
            if out.contains(&i) {
                return Err(CtrlError::DuplicateParameter {
                    name: param_names[i].clone(),
                });
            }
            out.push(i);
        }
    }
    Ok(out)
}

/// "; did you mean ...?" with up to three closest names by edit distance.
fn suggest(name: &str, param_names: &[String], body_names: &[String]) -> String {
    let mut scored: Vec<(usize, &String)> = param_names
        .iter()
        .chain(body_names.iter())
        .map(|c| (edit_distance(name, c), c))
        .collect();
    scored.sort();
    let best: Vec<&str> = scored.iter().take(3).map(|(_, c)| c.as_str()).collect();
    if best.is_empty() {
        String::new()
    } else {
        format!("; did you mean {}?", best.join(", "))
    }
}

/// Levenshtein distance (for "did you mean" suggestions).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
