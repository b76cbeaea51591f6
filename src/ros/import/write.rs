//! The robot TOML the importer writes: a header naming the files, each value with its
//! source in a comment, notes, and `ASSUMED` on the values a rule derived.

use super::{ControllerKind, ImportRequest, Sheet};
use crate::robot::Footprint;

fn toml_string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

pub(super) fn write_toml(
    request: &ImportRequest,
    name: &str,
    kind: ControllerKind,
    controller: &str,
    section: &str,
    footprint: &(Footprint, String),
    sheet: &Sheet,
) -> String {
    let mut out = String::new();
    let comment = |s: &str| crate::text::one_line(s);
    out.push_str("# Imported by `kinoplan robot import`; every value names its source.\n");
    out.push_str(&format!(
        "# ros2_control parameters: {} (controller `{}`, {})\n",
        comment(&request.params_origin),
        comment(controller),
        kind.package()
    ));
    if let Some((_, origin)) = &request.urdf {
        out.push_str(&format!("# URDF: {}\n", comment(origin)));
    }
    out.push_str("# ASSUMED marks a value derived by a rule, not read from a file.\n");
    for n in &sheet.notes {
        out.push_str(&format!("# note: {}\n", comment(n)));
    }
    out.push_str(&format!("name = {}\n", toml_string(name)));
    let model = if section == "car" {
        "car"
    } else {
        "diff-drive"
    };
    out.push_str(&format!("model = \"{model}\"\n"));
    match &footprint.0 {
        Footprint::Circle { radius_m } => out.push_str(&format!(
            "footprint_radius_m = {radius_m:?}  # {}\n",
            comment(&footprint.1)
        )),
        Footprint::Polygon { vertices_m } => {
            let v: Vec<String> = vertices_m
                .iter()
                .map(|p| format!("[{:?}, {:?}]", p[0], p[1]))
                .collect();
            out.push_str(&format!(
                "footprint_m = [{}]  # {}\n",
                v.join(", "),
                comment(&footprint.1)
            ));
        }
    }
    out.push_str(&format!("\n[{section}]\n"));
    for (key, val, source, assumed) in &sheet.entries {
        let short = key.rsplit('.').next().unwrap_or(key);
        out.push_str(&format!(
            "{short} = {}  # {}{}\n",
            val.toml(),
            if *assumed { "ASSUMED: " } else { "" },
            comment(source)
        ));
    }
    out
}
