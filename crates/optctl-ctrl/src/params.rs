//! Selection of the unknown parameters theta of eq (47) among a model's parameters.
//!
//! Each entry is a full parameter name (`panda_link7.m`), a body name (`panda_link7`,
//! meaning its ten inertial parameters) or, with [`select_parameters_with_armature`], a
//! rotor armature `<joint>.armature` (index `p + c` for coordinate `c`, see
//! [`optctl_dyn::LinearInParameters::armature_param_names`]).

use crate::error::CtrlError;
use optctl_dyn::LinearInParameters;

/// [`select_parameters_with_armature`] on a model's own names: the unknown parameters of
/// eq (47) as indices into its parameter vector extended by the armature.
pub fn select_model_parameters<D: LinearInParameters + ?Sized>(
    names: &[impl AsRef<str>],
    model: &D,
) -> Result<Vec<usize>, CtrlError> {
    select_parameters_with_armature(
        names,
        model.param_names(),
        model.armature_param_names(),
        model.body_names(),
    )
}

/// The name of index `i` of the parameter vector extended by the armature (`param_names`
/// then `armature_names`).
pub fn extended_param_name<'a>(
    i: usize,
    param_names: &'a [String],
    armature_names: &'a [String],
) -> &'a str {
    match i.checked_sub(param_names.len()) {
        None => &param_names[i],
        Some(c) => &armature_names[c],
    }
}

/// Like [`select_parameters`], for the parameter vector extended by the rotor armature
/// (`param_names`, then `armature_names` at indices `p + c`): a body name still means its
/// ten inertial parameters only; `<joint>.armature` names one armature parameter.
pub fn select_parameters_with_armature(
    names: &[impl AsRef<str>],
    param_names: &[String],
    armature_names: &[String],
    body_names: &[String],
) -> Result<Vec<usize>, CtrlError> {
    let p = param_names.len();
    let mut out: Vec<usize> = Vec::with_capacity(names.len());
    for name in names {
        let name = name.as_ref();
        let rigid = body_names.iter().any(|b| b == name) || param_names.iter().any(|n| n == name);
        match armature_names.iter().position(|a| a == name) {
            Some(c) if !rigid => {
                if out.contains(&(p + c)) {
                    return Err(CtrlError::DuplicateParameter {
                        name: name.to_owned(),
                    });
                }
                out.push(p + c);
            }
            _ => {
                let found =
                    select_parameters(&[name], param_names, body_names).map_err(|e| match e {
                        CtrlError::UnknownParameter { name, .. } => {
                            let all: Vec<String> =
                                param_names.iter().chain(armature_names).cloned().collect();
                            let hint = suggest(&name, &all, body_names);
                            CtrlError::UnknownParameter { name, hint }
                        }
                        e => e,
                    })?;
                for i in found {
                    if out.contains(&i) {
                        return Err(CtrlError::DuplicateParameter {
                            name: param_names[i].clone(),
                        });
                    }
                    out.push(i);
                }
            }
        }
    }
    Ok(out)
}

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
