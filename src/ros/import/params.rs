//! ROS 2 parameter files as flat key-value tables.
//!
//! Two layouts are read:
//! - the ROS 2 layout, `<node>: { ros__parameters: { ... } }`, where the node name may carry a
//!   namespace (`/robot1/diff_drive_controller`: the last component names the node);
//! - the older flat layout, `<controller>: { type: ..., <params> }` (ROS 1 `controllers.yaml`),
//!   or the parameters alone at the top level (the node is then called `(top level)`).
//!
//! Nested maps become dotted keys, as ROS 2 itself flattens them: `linear: { x: { max_velocity:
//! 0.5 } }` and `linear.x.max_velocity: 0.5` are the same parameter. The wildcard node `/**`
//! is not merged into other nodes (a file that relies on it must name the controller's node).

use std::collections::BTreeMap;

use serde_yaml_ng::Value;

use super::ImportError;

/// The name given to parameters found at the top level of a file that has no node layer.
pub(super) const TOP_LEVEL: &str = "(top level)";

/// One node's parameters, flattened.
#[derive(Debug, Clone, Default)]
pub(super) struct Node {
    /// The node's name (the last component of a namespaced name).
    pub(super) name: String,
    /// Parameters by dotted key.
    pub(super) params: BTreeMap<String, Value>,
}

/// A parameter file: its nodes in file order.
#[derive(Debug, Clone)]
pub(super) struct ParamFile {
    /// The file's name as given (for messages).
    pub(super) origin: String,
    /// Every node, in file order.
    pub(super) nodes: Vec<Node>,
}

/// Keys that mark a map as a controller's parameter set rather than a node layer.
const CONTROLLER_KEYS: [&str; 6] = [
    "wheel_separation",
    "wheel_radius",
    "wheelbase",
    "left_wheel_names",
    "left_wheel",
    "type",
];

impl ParamFile {
    /// Reads `text` (the contents of `origin`).
    pub(super) fn parse(text: &str, origin: &str) -> Result<ParamFile, ImportError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let root: Value = serde_yaml_ng::from_str(text).map_err(|e| {
            ImportError::new(
                origin,
                "(file)",
                "",
                &format!("not a YAML parameter file: {e}"),
            )
        })?;
        let Value::Mapping(top) = root else {
            return Err(ImportError::new(
                origin,
                "(file)",
                "",
                "expected a map of nodes (`<node>: { ros__parameters: ... }`) at the top level",
            ));
        };
        let mut nodes = Vec::new();
        let flat_top = top
            .keys()
            .filter_map(Value::as_str)
            .any(|k| CONTROLLER_KEYS.contains(&k) && k != "type");
        if flat_top {
            let mut node = Node {
                name: TOP_LEVEL.to_string(),
                ..Node::default()
            };
            flatten("", &Value::Mapping(top), &mut node.params, origin)?;
            nodes.push(node);
        } else {
            for (key, value) in &top {
                let Some(full) = key.as_str() else {
                    return Err(ImportError::new(
                        origin,
                        &format!("{key:?}"),
                        "",
                        "node names must be strings",
                    ));
                };
                let name = full.rsplit('/').next().unwrap_or(full).to_string();
                let params = match value {
                    Value::Mapping(m) => match m.get("ros__parameters") {
                        Some(inner) => inner.clone(),
                        None => value.clone(),
                    },
                    // A top-level scalar (e.g. a stray key): not a node.
                    _ => continue,
                };
                let mut node = Node {
                    name,
                    ..Node::default()
                };
                flatten("", &params, &mut node.params, origin)?;
                nodes.push(node);
            }
        }
        Ok(ParamFile {
            origin: origin.to_string(),
            nodes,
        })
    }

    /// The node called `name`.
    pub(super) fn node(&self, name: &str) -> Option<&Node> {
        self.nodes.iter().find(|n| n.name == name)
    }

    /// The node names, comma-separated (for messages).
    pub(super) fn names(&self) -> String {
        let names: Vec<&str> = self.nodes.iter().map(|n| n.name.as_str()).collect();
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    }

    /// The controller type declared for `controller` in a `controller_manager` node
    /// (`controller_manager: ros__parameters: <controller>: { type: ... }`).
    pub(super) fn declared_type(&self, controller: &str) -> Option<String> {
        let cm = self.node("controller_manager")?;
        cm.params
            .get(&format!("{controller}.type"))
            .and_then(Value::as_str)
            .map(str::to_string)
    }
}

fn flatten(
    prefix: &str,
    value: &Value,
    out: &mut BTreeMap<String, Value>,
    origin: &str,
) -> Result<(), ImportError> {
    match value {
        Value::Mapping(m) => {
            for (k, v) in m {
                let key = match k {
                    Value::String(s) => s.clone(),
                    Value::Number(n) => n.to_string(),
                    Value::Bool(b) => b.to_string(),
                    other => {
                        return Err(ImportError::new(
                            origin,
                            &format!("{prefix}{other:?}"),
                            "",
                            "parameter names must be strings",
                        ));
                    }
                };
                let full = if prefix.is_empty() {
                    key
                } else {
                    format!("{prefix}.{key}")
                };
                flatten(&full, v, out, origin)?;
            }
            Ok(())
        }
        Value::Tagged(t) => flatten(prefix, &t.value, out, origin),
        other => {
            if out.insert(prefix.to_string(), other.clone()).is_some() {
                return Err(ImportError::new(
                    origin,
                    prefix,
                    "",
                    "the parameter is given twice (nested and dotted)",
                ));
            }
            Ok(())
        }
    }
}

impl Node {
    /// The number at `key`, if present. YAML `.nan` (ROS 2's "no limit") reads as absent;
    /// a value that is not a number is an error naming the key.
    pub(super) fn number(&self, key: &str, origin: &str) -> Result<Option<f64>, ImportError> {
        match self.params.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::Number(n)) => {
                let v = n.as_f64().unwrap_or(f64::NAN);
                if v.is_nan() {
                    Ok(None)
                } else if v.is_finite() {
                    Ok(Some(v))
                } else {
                    Err(self.error(origin, key, &n.to_string(), "must be a finite number"))
                }
            }
            Some(other) => Err(self.error(origin, key, &show(other), "must be a number")),
        }
    }

    /// The boolean at `key`, if present.
    pub(super) fn boolean(&self, key: &str, origin: &str) -> Result<Option<bool>, ImportError> {
        match self.params.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::Bool(b)) => Ok(Some(*b)),
            Some(other) => Err(self.error(origin, key, &show(other), "must be true or false")),
        }
    }

    /// The string list at `key` (a single string reads as a list of one), if present.
    pub(super) fn strings(
        &self,
        key: &str,
        origin: &str,
    ) -> Result<Option<Vec<String>>, ImportError> {
        match self.params.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::String(s)) => Ok(Some(vec![s.clone()])),
            Some(Value::Sequence(items)) => items
                .iter()
                .map(|v| {
                    v.as_str().map(str::to_string).ok_or_else(|| {
                        self.error(origin, key, &show(v), "must be a list of joint names")
                    })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Some),
            Some(other) => Err(self.error(origin, key, &show(other), "must be a list of names")),
        }
    }

    /// The string at `key`, if present.
    pub(super) fn string(&self, key: &str) -> Option<&str> {
        self.params.get(key).and_then(Value::as_str)
    }

    /// The qualified name of `key` in this node, as messages and provenance write it.
    pub(super) fn qualified(&self, key: &str) -> String {
        format!("{}.{key}", self.name)
    }

    fn error(&self, origin: &str, key: &str, value: &str, reason: &str) -> ImportError {
        ImportError::new(origin, &self.qualified(key), value, reason)
    }
}

/// A YAML value in one line, for messages.
fn show(v: &Value) -> String {
    serde_yaml_ng::to_string(v)
        .map(|s| s.trim().replace('\n', " "))
        .unwrap_or_else(|_| format!("{v:?}"))
}
