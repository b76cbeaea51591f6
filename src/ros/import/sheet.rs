//! The values of the robot being imported, with their sources: the caller's `--set` values,
//! what is missing, and the reconciling of a value both files give.

use super::{ImportError, Prefer};

/// A value of the TOML being built.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Val {
    Num(f64),
    Bool(bool),
}

impl Val {
    pub(super) fn toml(&self) -> String {
        match self {
            Val::Num(v) => format!("{v:?}"),
            Val::Bool(b) => b.to_string(),
        }
    }
}

/// The values collected so far, with their sources.
#[derive(Debug, Default)]
pub(super) struct Sheet {
    pub(super) entries: Vec<(String, Val, String, bool)>,
    pub(super) notes: Vec<String>,
    pub(super) set: Vec<(String, String)>,
    pub(super) missing: Vec<String>,
}

impl Sheet {
    /// Records `key`: the caller's `--set` value wins over `found` (a note records it).
    pub(super) fn put(
        &mut self,
        key: &str,
        found: Option<(Val, String, bool)>,
    ) -> Result<(), ImportError> {
        let given = self
            .set
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.clone());
        let entry = match (given, found) {
            (Some(text), found) => {
                let val = match found.as_ref().map(|f| &f.0) {
                    Some(Val::Bool(_)) => Val::Bool(parse_bool(key, &text)?),
                    _ if key.ends_with("reverse") => Val::Bool(parse_bool(key, &text)?),
                    _ => Val::Num(parse_num(key, &text)?),
                };
                if let Some((old, src, _)) = found
                    && old != val
                {
                    self.notes.push(format!(
                        "{key}: --set {} replaces {} from {src}",
                        val.toml(),
                        old.toml()
                    ));
                }
                Some((val, "--set".to_string(), false))
            }
            (None, found) => found,
        };
        match entry {
            Some((v, src, assumed)) => self.entries.push((key.to_string(), v, src, assumed)),
            None => self.missing.push(key.to_string()),
        }
        Ok(())
    }

    /// The number recorded for `key`.
    pub(super) fn num(&self, key: &str) -> Option<f64> {
        self.entries
            .iter()
            .find(|e| e.0 == key)
            .and_then(|e| match e.1 {
                Val::Num(v) => Some(v),
                Val::Bool(_) => None,
            })
    }
}

fn parse_num(key: &str, text: &str) -> Result<f64, ImportError> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| ImportError::new("--set", key, text, "expected a finite number"))
}

fn parse_bool(key: &str, text: &str) -> Result<bool, ImportError> {
    match text.trim() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(ImportError::new(
            "--set",
            key,
            text,
            "expected true or false",
        )),
    }
}

/// Reconciles a value given by the controller and by the URDF. `tol` is the agreement
/// tolerance; the result is the value, its source, and whether it was assumed.
pub(super) fn reconcile(
    key: &str,
    controller: Option<(f64, String)>,
    urdf: Option<(f64, String)>,
    tol: f64,
    prefer: Option<Prefer>,
    notes: &mut Vec<String>,
) -> Result<Option<(Val, String, bool)>, ImportError> {
    Ok(match (controller, urdf) {
        (None, None) => None,
        (Some((v, s)), None) | (None, Some((v, s))) => Some((Val::Num(v), s, false)),
        (Some((a, sa)), Some((b, sb))) => {
            if (a - b).abs() <= tol {
                Some((Val::Num(a), format!("{sa} (the URDF agrees: {b:?})"), false))
            } else {
                let both = format!("{sa} says {a:?}, {sb} says {b:?}");
                match prefer {
                    None => {
                        let file = sa.split_once(": ").map_or(sa.as_str(), |(f, _)| f);
                        return Err(ImportError::new(
                            file,
                            key,
                            &format!("{a:?}"),
                            &format!(
                                "the files disagree ({both}, by {:.6}); fix one, or choose with --prefer controller|urdf",
                                (a - b).abs()
                            ),
                        ));
                    }
                    Some(Prefer::Controller) => {
                        notes.push(format!(
                            "{key}: the files disagree ({both}); --prefer controller"
                        ));
                        Some((Val::Num(a), sa, false))
                    }
                    Some(Prefer::Urdf) => {
                        notes.push(format!("{key}: the files disagree ({both}); --prefer urdf"));
                        Some((Val::Num(b), sb, false))
                    }
                }
            }
        }
    })
}
