//! MovingAI benchmark grids (`.map`): header `type octile` (optional), `height H`, `width W`,
//! `map`, then H rows of W characters, row 0 at the top (Sturtevant, "Benchmarks for
//! Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012). `.` `G` `S` are passable; `@` `O` `T` `W`
//! are blocked. The format has no metric scale: the caller gives the resolution; the origin
//! is (0, 0).

use std::path::Path;

use super::{Cell, MapError, MapLimits, OccupancyGrid};

/// Loads a MovingAI `.map` file with `resolution_m` metres per cell.
pub fn load_movingai(path: &Path, resolution_m: f64) -> Result<OccupancyGrid, MapError> {
    load_movingai_with(path, resolution_m, &MapLimits::default())
}

/// [`load_movingai`] with other size limits: a header giving more cells than `limits` allow
/// is refused before the grid is allocated (and a file too long for any allowed grid before
/// it is read).
pub fn load_movingai_with(
    path: &Path,
    resolution_m: f64,
    limits: &MapLimits,
) -> Result<OccupancyGrid, MapError> {
    // One byte per cell, CR LF line ends on the longest allowed rows, a header.
    let max_bytes = (limits.max_cells as u64)
        .saturating_mul(2)
        .saturating_add(2 * super::MAX_MAP_SIDE_CELLS as u64)
        .saturating_add(1 << 16);
    let text = super::read_map_text(path, max_bytes)?;
    parse_movingai_with(&text, resolution_m, &path.display().to_string(), limits)
}

/// Parses the text of a MovingAI `.map`; `file` names it in errors.
pub fn parse_movingai(
    text: &str,
    resolution_m: f64,
    file: &str,
) -> Result<OccupancyGrid, MapError> {
    parse_movingai_with(text, resolution_m, file, &MapLimits::default())
}

/// [`parse_movingai`] with other size limits.
pub fn parse_movingai_with(
    text: &str,
    resolution_m: f64,
    file: &str,
    limits: &MapLimits,
) -> Result<OccupancyGrid, MapError> {
    OccupancyGrid::check_resolution(file, "map_resolution_m", resolution_m)?;
    let mut lines = text.lines().enumerate();
    let mut height = None;
    let mut width = None;
    loop {
        let Some((no, line)) = lines.next() else {
            return Err(MapError::invalid(
                file,
                "header",
                "(end of file)",
                "missing `map` line",
            ));
        };
        let mut it = line.split_whitespace();
        match (it.next(), it.next(), it.next()) {
            (Some("type"), Some(_), None) => {}
            (Some("map"), None, None) => break,
            (Some(key @ ("height" | "width")), Some(v), None) => {
                let n: usize = v.parse().map_err(|_| {
                    MapError::invalid(
                        file,
                        &format!("line {}: {key}", no + 1),
                        v,
                        "expected a cell count",
                    )
                })?;
                if key == "height" {
                    height = Some(n)
                } else {
                    width = Some(n)
                }
            }
            (None, _, _) => {}
            _ => {
                return Err(MapError::invalid(
                    file,
                    &format!("line {}", no + 1),
                    line.trim(),
                    "unexpected header line (expected type, height, width or map)",
                ));
            }
        }
    }
    let height = height
        .ok_or_else(|| MapError::invalid(file, "height", "(missing)", "required header line"))?;
    let width = width
        .ok_or_else(|| MapError::invalid(file, "width", "(missing)", "required header line"))?;
    limits.check(file, width, height)?;
    // Rows in file order (top first), allocated as they are read: a header claiming a huge
    // grid costs nothing until its rows are there.
    let mut cells = Vec::with_capacity((width * height).min(text.len()));
    let mut img_row = 0;
    for (no, line) in lines {
        let line = line.trim_end_matches('\r');
        if img_row == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(MapError::invalid(
                file,
                &format!("line {}", no + 1),
                line,
                &format!("more rows than the header's height {height}"),
            ));
        }
        if line.len() != width {
            return Err(MapError::invalid(
                file,
                &format!("line {}", no + 1),
                format!("{} characters", line.len()),
                &format!("row length disagrees with the header's width {width}"),
            ));
        }
        for (col, ch) in line.chars().enumerate() {
            cells.push(match ch {
                '.' | 'G' | 'S' => Cell::Free,
                '@' | 'O' | 'T' | 'W' => Cell::Occupied,
                other => {
                    return Err(MapError::invalid(
                        file,
                        &format!("line {} column {}", no + 1, col + 1),
                        format!("{other:?}"),
                        "unknown terrain character (expected . G S @ O T W)",
                    ));
                }
            });
        }
        img_row += 1;
    }
    if img_row < height {
        return Err(MapError::invalid(
            file,
            "map",
            format!("{img_row} rows"),
            &format!("truncated: the header's height is {height}"),
        ));
    }
    // Grid row 0 is the bottom row: the last row of the file.
    let cells: Vec<Cell> = cells.chunks(width).rev().flatten().copied().collect();
    OccupancyGrid::from_checked_cells(width, height, resolution_m, [0.0, 0.0], cells)
}
