//! Path files the checker reads: the formats of DESIGN §4 (a plan record's `path`, a JSON
//! array of `{"x_m","y_m","theta_rad"}` with optional `"t_s"`, CSV `x_m,y_m,theta_rad[,t_s]`,
//! see [`crate::path`]) and nav_msgs/Path-like JSON as navigation stacks write it:
//!
//! ```json
//! {"header": {"stamp": {"sec": 10, "nanosec": 0}, "frame_id": "map"},
//!  "poses": [{"header": {"stamp": {"sec": 10, "nanosec": 500000000}},
//!             "pose": {"position": {"x": 1.0, "y": 2.0, "z": 0.0},
//!                      "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}}]}
//! ```
//!
//! The heading is the yaw of the orientation quaternion (which must have unit norm within
//! 1e-3; `z` of the position is ignored). Stamps may be ROS 2 `{sec, nanosec}`, ROS 1
//! `{secs, nsecs}` or a number of seconds; when every pose has a stamp and the stamps are not
//! all equal, `t_s` is the stamp minus the first pose's stamp. Otherwise (no stamps, or the
//! all-equal stamps many planners write) the path is untimed.
//!
//! Entry points: [`parse_path_any_json`], [`parse_path_nav_msgs`], [`load_path_any`].

use serde_json::Value;

use crate::geom::Pose2;
use crate::path::{PathError, TimedPose, parse_path_json};

fn number(v: Option<&Value>, what: &str) -> Result<f64, PathError> {
    match v {
        Some(x) => x
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| PathError::Json(format!("{what} = {x} is not a finite number"))),
        None => Err(PathError::Json(format!("{what} is missing"))),
    }
}

fn stamp(v: Option<&Value>, what: &str) -> Result<Option<f64>, PathError> {
    let Some(v) = v else { return Ok(None) };
    match v {
        Value::Null => Ok(None),
        Value::Number(_) => number(Some(v), what).map(Some),
        Value::Object(o) => {
            let (sec, nsec) = if o.contains_key("sec") {
                ("sec", "nanosec")
            } else {
                ("secs", "nsecs")
            };
            let s = number(o.get(sec), &format!("{what}.{sec}"))?;
            let ns = match o.get(nsec) {
                None => 0.0,
                some => number(some, &format!("{what}.{nsec}"))?,
            };
            Ok(Some(s + ns * 1e-9))
        }
        other => Err(PathError::Json(format!(
            "{what} = {other} is neither a number nor a {{sec, nanosec}} object"
        ))),
    }
}

/// Parses nav_msgs/Path-like JSON (see the module docs).
pub fn parse_path_nav_msgs(value: &Value) -> Result<Vec<TimedPose>, PathError> {
    let poses = value
        .get("poses")
        .and_then(Value::as_array)
        .ok_or_else(|| PathError::Json("expected a `poses` array".to_string()))?;
    let mut out = Vec::with_capacity(poses.len());
    let mut stamps = Vec::with_capacity(poses.len());
    for (i, item) in poses.iter().enumerate() {
        let at = |field: &str| format!("poses[{i}].{field}");
        let pose = item
            .get("pose")
            .ok_or_else(|| PathError::Json(format!("{} is missing", at("pose"))))?;
        let position = pose
            .get("position")
            .ok_or_else(|| PathError::Json(format!("{} is missing", at("pose.position"))))?;
        let orientation = pose
            .get("orientation")
            .ok_or_else(|| PathError::Json(format!("{} is missing", at("pose.orientation"))))?;
        let x = number(position.get("x"), &at("pose.position.x"))?;
        let y = number(position.get("y"), &at("pose.position.y"))?;
        let q: Vec<f64> = ["x", "y", "z", "w"]
            .iter()
            .map(|k| number(orientation.get(*k), &at(&format!("pose.orientation.{k}"))))
            .collect::<Result<_, _>>()?;
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if (norm - 1.0).abs() > 1e-3 {
            return Err(PathError::Json(format!(
                "{} has norm {norm} (a unit quaternion is expected)",
                at("pose.orientation")
            )));
        }
        let (qx, qy, qz, qw) = (q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm);
        let yaw = (2.0 * (qw * qz + qx * qy)).atan2(1.0 - 2.0 * (qy * qy + qz * qz));
        stamps.push(stamp(
            item.get("header").and_then(|h| h.get("stamp")),
            &at("header.stamp"),
        )?);
        out.push(TimedPose {
            pose: Pose2::new(x, y, yaw),
            t_s: None,
        });
    }
    let all: Option<Vec<f64>> = stamps.iter().copied().collect();
    if let Some(all) = all
        && let Some(&t0) = all.first()
        && all.iter().any(|&t| t != t0)
    {
        for (p, t) in out.iter_mut().zip(&all) {
            p.t_s = Some(t - t0);
        }
    }
    Ok(out)
}

/// Parses any JSON path the checker accepts: nav_msgs/Path-like (an object with `poses`), or
/// the formats of [`parse_path_json`].
pub fn parse_path_any_json(text: &str) -> Result<Vec<TimedPose>, PathError> {
    let value: Value =
        serde_json::from_str(text).map_err(|e| PathError::Json(format!("invalid JSON: {e}")))?;
    if value.get("poses").is_some() && value.get("path").is_none() {
        return parse_path_nav_msgs(&value);
    }
    parse_path_json(text)
}

/// Reads a path file by extension (`.json`: any JSON form above; `.csv`). Errors name the
/// file.
pub fn load_path_any(file: &std::path::Path) -> Result<Vec<TimedPose>, PathError> {
    crate::path::load_path_with(file, parse_path_any_json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nav_msgs_yaw_and_stamps() {
        let (s, c) = (0.3f64).sin_cos();
        let text = format!(
            r#"{{"header": {{"frame_id": "map"}}, "poses": [
              {{"header": {{"stamp": {{"sec": 100, "nanosec": 0}}}},
                "pose": {{"position": {{"x": 1, "y": 2, "z": 0}},
                         "orientation": {{"x": 0, "y": 0, "z": {}, "w": {}}}}}}},
              {{"header": {{"stamp": {{"sec": 100, "nanosec": 250000000}}}},
                "pose": {{"position": {{"x": 1.5, "y": 2, "z": 0}},
                         "orientation": {{"x": 0, "y": 0, "z": 0, "w": 1}}}}}}]}}"#,
            (0.5 * 0.6f64).sin(),
            (0.5 * 0.6f64).cos()
        );
        let _ = (s, c);
        let p = parse_path_any_json(&text).unwrap();
        assert_eq!(p.len(), 2);
        assert!((p[0].pose.theta - 0.6).abs() < 1e-12);
        assert_eq!(p[0].pose.x, 1.0);
        assert_eq!(p[0].t_s, Some(0.0));
        assert!((p[1].t_s.unwrap() - 0.25).abs() < 1e-12);
    }

    #[test]
    fn equal_stamps_mean_untimed_and_bad_quaternions_are_errors() {
        let pose = |w: f64| {
            format!(
                r#"{{"header": {{"stamp": {{"secs": 5, "nsecs": 0}}}}, "pose": {{"position": {{"x": 0, "y": 0}}, "orientation": {{"x": 0, "y": 0, "z": 0, "w": {w}}}}}}}"#
            )
        };
        let text = format!(r#"{{"poses": [{}, {}]}}"#, pose(1.0), pose(1.0));
        let p = parse_path_any_json(&text).unwrap();
        assert!(p.iter().all(|p| p.t_s.is_none()));
        let text = format!(r#"{{"poses": [{}, {}]}}"#, pose(1.0), pose(0.5));
        let e = parse_path_any_json(&text).unwrap_err().to_string();
        assert!(e.contains("poses[1].pose.orientation has norm 0.5"), "{e}");
    }
}
