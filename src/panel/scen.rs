//! MovingAI scenario files (`.scen`) as panels.

use super::{PANEL_SCHEMA, Panel, PanelError, PanelHeader, PanelProblem};

/// The most problems [`Panel::from_movingai_scen`] reads from one file.
pub const MAX_SCEN_PROBLEMS: usize = 1_000_000;

impl Panel {
    /// A MovingAI scenario file (`.scen`, Sturtevant 2012) as a panel for `robot` (a robot
    /// file, written into every problem) on maps of `map_resolution_m` metres per cell.
    /// `file` names the text in errors.
    ///
    /// The format: a first line `version 1`, then one problem a line, nine fields separated
    /// by tabs (or blanks): bucket, map file (relative to the `.scen` file, as panel paths
    /// are), map width and height in cells, start column and row, goal column and row, and
    /// the optimal 8-connected grid length. MovingAI counts rows from the top of the map (its
    /// first text row); kinoplan's y axis points up, so cell `(x, y)` has its centre at
    /// `((x + 0.5) h, (height - y - 0.5) h)`, `h` the resolution (a `.map` grid's origin is
    /// (0, 0)). The format has no headings: start and goal both face from the start to the
    /// goal (heading 0 when they coincide), so a car drives the problem forwards in the
    /// grid's sense and a differential drive needs no rotation at either end. A problem's
    /// `id` is `b<bucket>-<n>` (`n` its 0-based line among the problems); the optimal length
    /// is checked to be a number, not used.
    pub fn from_movingai_scen(
        text: &str,
        file: &str,
        robot: &str,
        map_resolution_m: f64,
    ) -> Result<Panel, PanelError> {
        let line_err = |line: usize, message: String| PanelError::Line {
            file: file.to_string(),
            line,
            message,
        };
        if !(map_resolution_m.is_finite() && map_resolution_m > 0.0) {
            return Err(PanelError::Setting {
                field: "map_resolution_m",
                value: map_resolution_m.to_string(),
                reason: "must be a positive number of metres per cell",
            });
        }
        let mut lines = text.lines().enumerate();
        match lines.next() {
            Some((_, l)) if l.split_whitespace().collect::<Vec<_>>() == ["version", "1"] => {}
            Some((_, l)) => {
                return Err(line_err(
                    1,
                    format!(
                        "a MovingAI scenario starts with `version 1`, got {:?}",
                        crate::text::one_line(&l.chars().take(60).collect::<String>())
                    ),
                ));
            }
            None => {
                return Err(PanelError::Empty {
                    file: file.to_string(),
                });
            }
        }
        let mut problems = Vec::new();
        for (no, line) in lines {
            let n = no + 1;
            if line.trim().is_empty() {
                continue;
            }
            if problems.len() == MAX_SCEN_PROBLEMS {
                return Err(line_err(
                    n,
                    format!("more than {MAX_SCEN_PROBLEMS} problems; split the file"),
                ));
            }
            let fields: Vec<&str> = if line.contains('\t') {
                line.split('\t').map(str::trim).collect()
            } else {
                line.split_whitespace().collect()
            };
            if fields.len() != 9 {
                return Err(line_err(
                    n,
                    format!(
                        "{} fields; a problem line has 9: bucket, map, width, height, start x, start y, goal x, goal y, optimal length",
                        fields.len()
                    ),
                ));
            }
            let int = |i: usize, name: &str| -> Result<u64, PanelError> {
                fields[i].parse::<u64>().map_err(|_| {
                    line_err(
                        n,
                        format!(
                            "{name} {:?} is not a whole number >= 0",
                            crate::text::one_line(fields[i])
                        ),
                    )
                })
            };
            let bucket = int(0, "bucket")?;
            let (width, height) = (int(2, "width")?, int(3, "height")?);
            let (sx, sy, gx, gy) = (
                int(4, "start x")?,
                int(5, "start y")?,
                int(6, "goal x")?,
                int(7, "goal y")?,
            );
            for (name, v, side) in [
                ("start x", sx, width),
                ("start y", sy, height),
                ("goal x", gx, width),
                ("goal y", gy, height),
            ] {
                if v >= side {
                    return Err(line_err(
                        n,
                        format!("{name} {v} lies outside the {width} x {height}-cell map"),
                    ));
                }
            }
            if !fields[8]
                .parse::<f64>()
                .is_ok_and(|v| v.is_finite() && v >= 0.0)
            {
                return Err(line_err(
                    n,
                    format!(
                        "optimal length {:?} is not a number >= 0",
                        crate::text::one_line(fields[8])
                    ),
                ));
            }
            let h = map_resolution_m;
            let centre =
                |x: u64, y: u64| [(x as f64 + 0.5) * h, (height as f64 - y as f64 - 0.5) * h];
            let (a, b) = (centre(sx, sy), centre(gx, gy));
            let theta = if a == b {
                0.0
            } else {
                (b[1] - a[1]).atan2(b[0] - a[0])
            };
            problems.push(PanelProblem {
                id: Some(format!("b{bucket}-{}", problems.len())),
                map: Some(fields[1].to_string()),
                map_resolution_m: Some(h),
                robot: Some(robot.to_string()),
                start: Some([a[0], a[1], theta]),
                goal: Some([b[0], b[1], theta]),
                ..PanelProblem::default()
            });
        }
        if problems.is_empty() {
            return Err(PanelError::Empty {
                file: file.to_string(),
            });
        }
        Ok(Panel {
            header: PanelHeader {
                schema: PANEL_SCHEMA.to_string(),
                description: Some(format!("MovingAI scenario {}", crate::text::one_line(file))),
                generator: None,
            },
            problems,
        })
    }
}
