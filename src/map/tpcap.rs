//! TPCAP parking cases (`CaseN.csv`, Tian-Pin Cup Autonomous Parking, as distributed with the
//! AutomatedValetParking repository): one CSV line
//! `x0, y0, th0, xf, yf, thf, N, n_1..n_N, x, y, x, y, ...` — start and goal poses of the
//! rear-axle centre, the number of obstacle polygons, their vertex counts, then all vertices.

use std::path::Path;

use super::{MapError, PolygonObstacle, World};
use crate::geom::Pose2;

/// Margin added around the start, goal and obstacles to make the bounds of a TPCAP world,
/// metres. The benchmark itself has no map boundary.
pub const TPCAP_BOUNDS_MARGIN_M: f64 = 10.0;

/// One parsed TPCAP case.
#[derive(Debug, Clone, PartialEq)]
pub struct TpcapCase {
    /// Start pose (rear-axle centre).
    pub start: Pose2,
    /// Goal pose (rear-axle centre).
    pub goal: Pose2,
    /// Obstacle polygons in file order.
    pub obstacles: Vec<PolygonObstacle>,
}

impl TpcapCase {
    /// The bounds `[min_x, min_y, max_x, max_y]` of start, goal and obstacle vertices, widened
    /// by [`TPCAP_BOUNDS_MARGIN_M`].
    pub fn bounds_m(&self) -> [f64; 4] {
        let mut b = [
            self.start.x.min(self.goal.x),
            self.start.y.min(self.goal.y),
            self.start.x.max(self.goal.x),
            self.start.y.max(self.goal.y),
        ];
        for o in &self.obstacles {
            let ob = o.bounds_m();
            b = [
                b[0].min(ob[0]),
                b[1].min(ob[1]),
                b[2].max(ob[2]),
                b[3].max(ob[3]),
            ];
        }
        let m = TPCAP_BOUNDS_MARGIN_M;
        [b[0] - m, b[1] - m, b[2] + m, b[3] + m]
    }

    /// The polygon-only world of this case.
    pub fn world(&self) -> Result<World, MapError> {
        World::from_polygons(self.bounds_m(), self.obstacles.clone())
    }
}

/// Reads a TPCAP case file.
pub fn load_tpcap_case(path: &Path) -> Result<TpcapCase, MapError> {
    // A case is a few kilobytes; 64 MB is far beyond any real one.
    let text = super::read_map_text(path, 64 << 20)?;
    parse_tpcap_case_in(&text, &path.display().to_string())
}

/// Parses the text of a TPCAP case (file name `<input>` in errors).
pub fn parse_tpcap_case(text: &str) -> Result<TpcapCase, MapError> {
    parse_tpcap_case_in(text, "<input>")
}

pub(crate) fn parse_tpcap_case_in(text: &str, file: &str) -> Result<TpcapCase, MapError> {
    let mut values = Vec::new();
    for (i, tok) in text
        .split([',', '\n', '\r'])
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .enumerate()
    {
        let v: f64 = tok.parse().map_err(|_| {
            MapError::invalid(file, &format!("value {}", i + 1), tok, "not a number")
        })?;
        if !v.is_finite() {
            return Err(MapError::invalid(
                file,
                &format!("value {}", i + 1),
                tok,
                "must be finite",
            ));
        }
        values.push(v);
    }
    if values.len() < 7 {
        return Err(MapError::invalid(
            file,
            "line",
            format!("{} values", values.len()),
            "expected x0, y0, th0, xf, yf, thf, N, ...",
        ));
    }
    let count = |v: f64, field: &str| -> Result<usize, MapError> {
        if v < 0.0 || v.fract() != 0.0 || v > 1e6 {
            return Err(MapError::invalid(
                file,
                field,
                v,
                "expected a non-negative integer count",
            ));
        }
        Ok(v as usize)
    };
    let start = Pose2::new(values[0], values[1], values[2]).normalized();
    let goal = Pose2::new(values[3], values[4], values[5]).normalized();
    let n = count(values[6], "N (number of obstacles)")?;
    if values.len() < 7 + n {
        return Err(MapError::invalid(
            file,
            "vertex counts",
            format!("{} values", values.len() - 7),
            &format!("N = {n} vertex counts expected"),
        ));
    }
    let mut counts = Vec::with_capacity(n);
    for k in 0..n {
        counts.push(count(values[7 + k], &format!("n_{}", k + 1))?);
    }
    let need: usize = 7 + n + 2 * counts.iter().sum::<usize>();
    if values.len() != need {
        return Err(MapError::invalid(
            file,
            "vertices",
            format!("{} values", values.len()),
            &format!("the vertex counts require exactly {need} values"),
        ));
    }
    let mut pos = 7 + n;
    let mut obstacles = Vec::with_capacity(n);
    for (k, &m) in counts.iter().enumerate() {
        let verts: Vec<[f64; 2]> = (0..m)
            .map(|j| [values[pos + 2 * j], values[pos + 2 * j + 1]])
            .collect();
        pos += 2 * m;
        obstacles.push(PolygonObstacle::new(
            verts,
            file,
            &format!("obstacle {}", k + 1),
        )?);
    }
    Ok(TpcapCase {
        start,
        goal,
        obstacles,
    })
}
