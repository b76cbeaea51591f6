//! A path as samples: pose, travelled distance, curvature and motion kind (DESIGN §6), and
//! the path files of DESIGN §4.
//!
//! Entry points: [`Path`], [`PathSample`], [`Motion`], [`Path::from_poses`],
//! [`parse_path_json`], [`parse_path_csv`], [`load_path`].
//!
//! Sample convention: the `motion` and `kappa_per_m` of sample `i` describe the motion from
//! sample `i` to sample `i + 1` (the motion *leaving* the sample); the last sample repeats the
//! motion of the interval that arrives at it. Between two samples the reference point moves
//! along one exact constant-curvature arc (a straight line when `kappa_per_m` is zero) or
//! rotates in place. `s_m` is the distance travelled by the reference point (never
//! decreasing, unchanged through rotations).
//!
//! Curvature sign: `kappa_per_m = dtheta / d(signed displacement)`, so that the yaw rate is
//! `omega = kappa v` with the signed speed `v` (negative in reverse) and a car steers
//! `delta = atan(L kappa)` in either gear.

use serde::Serialize;

use crate::geom::{Pose2, angle_diff, normalize_angle};
pub use crate::motion::{Motion, PathSample};
use crate::motion::{ReadingOptions, StepReading, read_step};

/// A pose read from a path file, with its time stamp when the file gives one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimedPose {
    /// The pose.
    #[serde(flatten)]
    pub pose: Pose2,
    /// Time stamp, seconds, when given.
    pub t_s: Option<f64>,
}

/// Why a path could not be read or built. Every variant names the place and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// The text is not valid JSON, or has the wrong shape.
    #[error("{0}")]
    Json(String),
    /// A CSV line is malformed.
    #[error("line {line}: {message}")]
    Csv {
        /// 1-based line number.
        line: usize,
        /// What is wrong, naming the column and value.
        message: String,
    },
    /// A pose component is missing or not a finite number.
    #[error("sample {index}: `{field}` = {value} is not a finite number")]
    NotFinite {
        /// 0-based sample index.
        index: usize,
        /// The field name.
        field: &'static str,
        /// The value as written.
        value: String,
    },
    /// Too few poses to form a path.
    #[error("a path needs at least 2 poses, got {0}")]
    TooShort(usize),
    /// Samples that do not form a valid path.
    #[error("sample {index}: {message}")]
    InvalidSample {
        /// 0-based sample index.
        index: usize,
        /// What is wrong, with the values.
        message: String,
    },
    /// The file extension names no known format.
    #[error("{file}: unknown path format (expected a .json or .csv file)")]
    UnknownFormat {
        /// The file.
        file: String,
    },
    /// An error in a named file.
    #[error("{file}: {message}")]
    InFile {
        /// The file.
        file: String,
        /// The error inside it.
        message: String,
    },
    /// The file could not be read.
    #[error("cannot read path file {file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
}

/// A path: samples in travel order (see the module docs for the sample convention).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Path {
    /// The samples.
    pub samples: Vec<PathSample>,
}

impl Path {
    /// The path of a robot that is already where it should be: the single sample `pose`
    /// (`s_m` 0, `kappa_per_m` 0, `motion` forward). The only path with one sample.
    pub fn at_rest(pose: Pose2) -> Path {
        Path {
            samples: vec![PathSample {
                pose,
                s_m: 0.0,
                kappa_per_m: Some(0.0),
                motion: Motion::Forward,
            }],
        }
    }

    /// True for the one-sample path of [`Path::at_rest`].
    pub fn is_at_rest(&self) -> bool {
        self.samples.len() == 1 && self.samples[0].pose.is_finite()
    }

    /// A path from samples, checked: at least two samples, finite values, `s_m` starting at
    /// any value and never decreasing, `kappa_per_m` present exactly when the motion is not a
    /// rotation, rotations keeping the position and translations keeping `s_m` increasing.
    pub fn from_samples(samples: Vec<PathSample>) -> Result<Path, PathError> {
        if samples.len() < 2 {
            return Err(PathError::TooShort(samples.len()));
        }
        for (i, p) in samples.iter().enumerate() {
            let bad = |message: String| PathError::InvalidSample { index: i, message };
            if !p.pose.is_finite() || !p.s_m.is_finite() {
                return Err(bad(format!(
                    "non-finite value in pose ({:?}, {:?}, {:?}) or s_m {:?}",
                    p.pose.x, p.pose.y, p.pose.theta, p.s_m
                )));
            }
            match (p.motion, p.kappa_per_m) {
                (Motion::Rotate, Some(k)) => {
                    return Err(bad(format!(
                        "kappa_per_m = {k} on a rotate sample (must be null)"
                    )));
                }
                (Motion::Forward | Motion::Reverse, None) => {
                    return Err(bad(format!("kappa_per_m is null on a {} sample", p.motion)));
                }
                (_, Some(k)) if !k.is_finite() => {
                    return Err(bad(format!("kappa_per_m = {k} is not finite")));
                }
                _ => {}
            }
            if i + 1 < samples.len() {
                let q = &samples[i + 1];
                let ds = q.s_m - p.s_m;
                if ds < 0.0 {
                    return Err(bad(format!(
                        "s_m decreases from {} m to {} m at the next sample",
                        p.s_m, q.s_m
                    )));
                }
                if p.motion == Motion::Rotate && p.pose.distance_m(&q.pose) > 1e-6 {
                    return Err(bad(format!(
                        "a rotation in place moves the position by {} m",
                        p.pose.distance_m(&q.pose)
                    )));
                }
                if p.motion != Motion::Rotate && ds <= 0.0 {
                    return Err(bad(format!(
                        "a {} motion to the next sample travels s_m {} m (must be > 0)",
                        p.motion, ds
                    )));
                }
            }
        }
        Ok(Path { samples })
    }

    /// Reconstructs the motion between consecutive poses with [`read_step`] and the default
    /// [`ReadingOptions`] (the reading the feasibility checker uses): rotations in place at
    /// the same position, arcs whose chord follows the mean heading otherwise; steps read as no
    /// motion are dropped. See [`Path::from_poses_with`] for a robot that must keep its gear.
    ///
    /// This does not check that the poses lie on the arcs (a lateral jump); the feasibility
    /// checker does that.
    pub fn from_poses(poses: &[Pose2]) -> Result<Path, PathError> {
        Self::from_poses_with(poses, &ReadingOptions::default())
    }

    /// [`Path::from_poses`] with the given reading options.
    pub fn from_poses_with(poses: &[Pose2], options: &ReadingOptions) -> Result<Path, PathError> {
        for (i, p) in poses.iter().enumerate() {
            for (field, v) in [("x_m", p.x), ("y_m", p.y), ("theta_rad", p.theta)] {
                if !v.is_finite() {
                    return Err(PathError::NotFinite {
                        index: i,
                        field,
                        value: v.to_string(),
                    });
                }
            }
        }
        let mut kept: Vec<Pose2> = Vec::with_capacity(poses.len());
        for p in poses {
            let p = p.normalized();
            match kept.last() {
                Some(q) if read_step(q, &p, options) == StepReading::Still => {}
                _ => kept.push(p),
            }
        }
        if kept.len() < 2 {
            return Err(PathError::TooShort(kept.len()));
        }
        let mut samples = Vec::with_capacity(kept.len());
        let mut s_m = 0.0;
        for pair in kept.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let step = read_step(&a, &b, options);
            let (motion, kappa) = match step {
                StepReading::Drive {
                    sigma, kappa_per_m, ..
                } => (
                    if sigma > 0.0 {
                        Motion::Forward
                    } else {
                        Motion::Reverse
                    },
                    Some(kappa_per_m),
                ),
                _ => (Motion::Rotate, None),
            };
            samples.push(PathSample {
                pose: a,
                s_m,
                kappa_per_m: kappa,
                motion,
            });
            s_m += step.length_m();
        }
        let last = samples[samples.len() - 1];
        samples.push(PathSample {
            pose: kept[kept.len() - 1],
            s_m,
            ..last
        });
        Ok(Path { samples })
    }

    /// The poses of the samples.
    pub fn poses(&self) -> Vec<Pose2> {
        self.samples.iter().map(|s| s.pose).collect()
    }

    /// Total distance travelled by the reference point, metres.
    pub fn length_m(&self) -> f64 {
        match (self.samples.first(), self.samples.last()) {
            (Some(a), Some(b)) => b.s_m - a.s_m,
            _ => 0.0,
        }
    }

    /// Number of gear changes (forward <-> reverse) between translations; rotations in
    /// between do not hide a gear change.
    pub fn cusps(&self) -> usize {
        let n = self.samples.len().saturating_sub(1);
        let mut gear = None;
        let mut count = 0;
        for s in &self.samples[..n] {
            if s.motion != Motion::Rotate {
                if gear.is_some_and(|g| g != s.motion) {
                    count += 1;
                }
                gear = Some(s.motion);
            }
        }
        count
    }

    /// Total rotation in place, radians (sum of absolute angles).
    pub fn rotation_rad(&self) -> f64 {
        self.samples
            .windows(2)
            .filter(|w| w[0].motion == Motion::Rotate)
            .map(|w| angle_diff(w[1].pose.theta, w[0].pose.theta).abs())
            // (not `sum()`: the sum of no f64 is -0.0, which a record would print)
            .fold(0.0, |a, b| a + b)
    }

    /// The largest absolute curvature of any translation, 1/m.
    pub fn max_abs_kappa_per_m(&self) -> f64 {
        self.samples
            .iter()
            .filter_map(|s| s.kappa_per_m)
            .fold(0.0, |m, k| m.max(k.abs()))
    }
}

const KNOWN_KEYS: [&str; 7] = [
    "x_m",
    "y_m",
    "theta_rad",
    "t_s",
    "s_m",
    "kappa_per_m",
    "motion",
];

/// Parses a JSON path: a plan record (an object with a `path` array) or an array of
/// `{"x_m","y_m","theta_rad"}` objects with optional `"t_s"`. Plan-record sample keys
/// (`s_m`, `kappa_per_m`, `motion`) are accepted and ignored; other keys are errors.
pub fn parse_path_json(text: &str) -> Result<Vec<TimedPose>, PathError> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| PathError::Json(format!("invalid JSON: {e}")))?;
    let array = match &value {
        serde_json::Value::Array(a) => a,
        serde_json::Value::Object(o) => match o.get("path") {
            Some(serde_json::Value::Array(a)) => a,
            Some(_) => return Err(PathError::Json("`path` is not an array".to_string())),
            None => {
                return Err(PathError::Json(
                    "expected an array of poses or an object with a `path` array".to_string(),
                ));
            }
        },
        _ => {
            return Err(PathError::Json(
                "expected an array of poses or an object with a `path` array".to_string(),
            ));
        }
    };
    let mut out = Vec::with_capacity(array.len());
    for (index, item) in array.iter().enumerate() {
        let obj = item.as_object().ok_or_else(|| {
            PathError::Json(format!("sample {index}: expected an object, found {item}"))
        })?;
        if let Some(key) = obj.keys().find(|k| !KNOWN_KEYS.contains(&k.as_str())) {
            return Err(PathError::Json(format!(
                "sample {index}: unknown key `{}` (expected x_m, y_m, theta_rad, optional t_s)",
                crate::text::one_line(key)
            )));
        }
        let field = |name: &'static str| -> Result<Option<f64>, PathError> {
            match obj.get(name) {
                None | Some(serde_json::Value::Null) => Ok(None),
                Some(v) => match v.as_f64() {
                    Some(x) if x.is_finite() => Ok(Some(x)),
                    _ => Err(PathError::NotFinite {
                        index,
                        field: name,
                        value: v.to_string(),
                    }),
                },
            }
        };
        let required = |name: &'static str| -> Result<f64, PathError> {
            field(name)?.ok_or_else(|| PathError::NotFinite {
                index,
                field: name,
                value: "(missing)".to_string(),
            })
        };
        out.push(TimedPose {
            pose: Pose2::new(required("x_m")?, required("y_m")?, required("theta_rad")?),
            t_s: field("t_s")?,
        });
    }
    Ok(out)
}

/// Parses a CSV path with header `x_m,y_m,theta_rad` or `x_m,y_m,theta_rad,t_s`. Blank lines
/// and lines starting with `#` are skipped. Errors name the line, the column and the value.
pub fn parse_path_csv(text: &str) -> Result<Vec<TimedPose>, PathError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (header_idx, header) = lines.next().ok_or(PathError::Csv {
        line: 1,
        message: "the file is empty: expected the header `x_m,y_m,theta_rad`".to_string(),
    })?;
    let columns: Vec<&str> = header
        .split(',')
        .map(|c| c.trim().trim_start_matches('\u{feff}'))
        .collect();
    let timed = match columns.as_slice() {
        ["x_m", "y_m", "theta_rad"] => false,
        ["x_m", "y_m", "theta_rad", "t_s"] => true,
        _ => {
            return Err(PathError::Csv {
                line: header_idx + 1,
                message: format!(
                    "header `{}` is not `x_m,y_m,theta_rad` (optionally `,t_s`)",
                    crate::text::one_line(header.trim())
                ),
            });
        }
    };
    let mut out = Vec::new();
    for (idx, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != columns.len() {
            return Err(PathError::Csv {
                line: idx + 1,
                message: format!("expected {} values, found {}", columns.len(), cells.len()),
            });
        }
        let mut v = [0.0; 4];
        for (k, cell) in cells.iter().enumerate() {
            v[k] = cell
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| PathError::Csv {
                    line: idx + 1,
                    message: format!(
                        "column `{}`: `{}` is not a finite number",
                        columns[k],
                        crate::text::one_line(cell)
                    ),
                })?;
        }
        out.push(TimedPose {
            pose: Pose2::new(v[0], v[1], normalize_angle(v[2])),
            t_s: timed.then_some(v[3]),
        });
    }
    Ok(out)
}

/// Reads a path file, choosing the format by extension (`.json` or `.csv`). Errors name the
/// file.
pub fn load_path(file: &std::path::Path) -> Result<Vec<TimedPose>, PathError> {
    load_path_with(file, parse_path_json)
}

/// [`load_path`] with another parser for `.json` files (the checker adds nav_msgs/Path).
pub(crate) fn load_path_with(
    file: &std::path::Path,
    parse_json: fn(&str) -> Result<Vec<TimedPose>, PathError>,
) -> Result<Vec<TimedPose>, PathError> {
    let name = file.display().to_string();
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let parse: fn(&str) -> Result<Vec<TimedPose>, PathError> = match ext.as_deref() {
        Some("json") => parse_json,
        Some("csv") => parse_path_csv,
        _ => return Err(PathError::UnknownFormat { file: name }),
    };
    let bytes =
        crate::text::read_input_file(file, crate::text::MAX_INPUT_FILE_BYTES).map_err(|e| {
            PathError::Io {
                file: name.clone(),
                message: e.to_string(),
            }
        })?;
    let text = String::from_utf8(bytes).map_err(|e| PathError::Io {
        file: name.clone(),
        message: format!(
            "not valid UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ),
    })?;
    parse(&text).map_err(|e| PathError::InFile {
        file: name,
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_reconstruction_matches_circle() {
        // Quarter circle of radius 2 to the left, forward.
        let a = Pose2::new(0.0, 0.0, 0.0);
        let b = Pose2::new(2.0, 2.0, std::f64::consts::FRAC_PI_2);
        let o = ReadingOptions::default();
        let StepReading::Drive {
            sigma,
            kappa_per_m,
            length_m,
            lateral_m,
            ..
        } = read_step(&a, &b, &o)
        else {
            panic!("a drive")
        };
        assert_eq!(sigma, 1.0);
        assert!((kappa_per_m - 0.5).abs() < 1e-12);
        assert!((length_m - std::f64::consts::PI).abs() < 1e-12);
        assert!(lateral_m.abs() < 1e-12);
        // The same arc driven backwards from b to a: reverse, steering still to the left.
        let StepReading::Drive {
            sigma, kappa_per_m, ..
        } = read_step(&b, &a, &o)
        else {
            panic!("a drive")
        };
        assert_eq!(sigma, -1.0);
        assert!((kappa_per_m - 0.5).abs() < 1e-12);
        // A forward-only robot reads it as the other three quarters, forward.
        let forward = ReadingOptions {
            gear: Some(Motion::Forward),
            loop_radius_m: 10.0,
            ..o
        };
        let StepReading::Drive {
            sigma,
            length_m,
            kappa_per_m,
            ..
        } = read_step(&b, &a, &forward)
        else {
            panic!("a drive")
        };
        assert_eq!(sigma, 1.0);
        assert!((length_m - 3.0 * std::f64::consts::PI).abs() < 1e-9);
        assert!((kappa_per_m - 0.5).abs() < 1e-12);
    }
}
