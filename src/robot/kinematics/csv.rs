//! The commands CSV read by `kinoplan rollout`: a header naming the platform's command columns,
//! then one timed command per row.

use super::{Command, TimedCommand};

pub(super) const WHEEL_COLUMNS: &str = "t_s,wheel_left_radps,wheel_right_radps";
pub(super) const STEER_COLUMNS: &str = "t_s,v_mps,steer_rad";

/// Parses a commands CSV: header `t_s,wheel_left_radps,wheel_right_radps` (diff-drive) or
/// `t_s,v_mps,steer_rad` (car), then one row per command. Blank lines and lines starting with
/// `#` are skipped. Errors name the line and column.
pub fn parse_commands_csv(text: &str) -> Result<Vec<TimedCommand>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines
        .next()
        .ok_or_else(|| "the file is empty: expected a header line".to_string())?;
    let columns: Vec<String> = header
        .split(',')
        .map(|c| c.trim().trim_start_matches('\u{feff}').to_string())
        .collect();
    let wheels = match columns.join(",").as_str() {
        WHEEL_COLUMNS => true,
        STEER_COLUMNS => false,
        other => {
            return Err(format!(
                "header `{}` is neither `{WHEEL_COLUMNS}` (diff-drive) nor `{STEER_COLUMNS}` (car)",
                crate::text::one_line(other)
            ));
        }
    };
    let mut out = Vec::new();
    for (idx, line) in lines {
        let line_no = idx + 1;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 3 {
            return Err(format!(
                "line {line_no}: expected 3 values, found {}",
                cells.len()
            ));
        }
        let mut values = [0.0; 3];
        for (k, cell) in cells.iter().enumerate() {
            values[k] = cell.parse::<f64>().map_err(|_| {
                format!(
                    "line {line_no}, column `{}`: `{}` is not a number",
                    columns[k],
                    crate::text::one_line(cell)
                )
            })?;
        }
        let command = if wheels {
            Command::Wheels {
                wheel_left_radps: values[1],
                wheel_right_radps: values[2],
            }
        } else {
            Command::Steer {
                v_mps: values[1],
                steer_rad: values[2],
            }
        };
        out.push(TimedCommand {
            t_s: values[0],
            command,
        });
    }
    Ok(out)
}
