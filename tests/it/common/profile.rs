//! Shared helpers of the profile tests: test paths and an independent limit checker.
#![allow(dead_code)]

use kinoplan::Pose2;
use kinoplan::path::Path;
use kinoplan::profile::Trajectory;
use kinoplan::robot::{Platform, Robot};

#[allow(unused_imports)]
pub use super::path_pieces::{Piece, poses, robot};

/// A 20.4 m diff-drive test path: straight, left arc, S-bend, in-place turn, reverse stretch.
pub fn diff_drive_pieces() -> Vec<Piece> {
    vec![
        Piece::Arc(5.0, 0.0),
        Piece::Arc(std::f64::consts::PI, 0.5),
        Piece::Arc(2.0, 0.0),
        Piece::Arc(2.0, -0.8),
        Piece::Arc(2.0, 0.8),
        Piece::Turn(1.2),
        Piece::Arc(4.0, 0.0),
        Piece::Arc(-2.2, 0.3),
    ]
}

/// A 20 m car path: straight, left arc, cusp, reverse right arc, reverse straight, cusp,
/// forward straight.
pub fn car_pieces(kappa: f64) -> Vec<Piece> {
    vec![
        Piece::Arc(6.0, 0.0),
        Piece::Arc(4.0, kappa),
        Piece::Arc(-3.0, -kappa),
        Piece::Arc(-3.0, 0.0),
        Piece::Arc(4.0, 0.0),
    ]
}

/// The path through `poses`.
pub fn path_of(poses: &[Pose2]) -> Path {
    Path::from_poses(poses).expect("test path builds")
}

/// Relative tolerance of the limit checks.
pub const REL: f64 = 1e-6;

/// One broken limit: (what, sample index, value, limit).
pub type Broken = (String, usize, f64, f64);

fn over(value: f64, limit: f64) -> bool {
    value.abs() > limit * (1.0 + REL) + 1e-12
}

/// Checks every limit of `robot` on every sample and between consecutive samples with
/// this file's own arithmetic (not the solver's). Returns every broken limit.
pub fn broken_limits(robot: &Robot, traj: &Trajectory) -> Vec<Broken> {
    let mut out: Vec<Broken> = Vec::new();
    let s = &traj.samples;
    let mut flag = |what: &str, i: usize, value: f64, limit: f64| {
        if over(value, limit) {
            out.push((what.to_string(), i, value, limit));
        }
    };
    for i in 0..s.len() {
        let a = &s[i];
        // The leaving-interval curvature holds at both ends of the interval: speeds at the
        // next sample with this interval's curvature must also be within limits.
        let next_v = if i + 1 < s.len() { s[i + 1].v_mps } else { 0.0 };
        let next_w = if i + 1 < s.len() {
            s[i + 1].omega_radps
        } else {
            0.0
        };
        let ends: Vec<(f64, f64)> = match a.kappa_per_m {
            Some(k) => vec![(a.v_mps, k * a.v_mps), (next_v, k * next_v)],
            None => vec![(0.0, a.omega_radps), (0.0, next_w)],
        };
        match &robot.platform {
            Platform::DiffDrive(d) => {
                let (wl, wr) = (a.wheel_left_radps.unwrap(), a.wheel_right_radps.unwrap());
                // The reported commands must drive the reported twist.
                let r = d.wheel_radius_m;
                let v = 0.5 * r * (wl + wr);
                let w = r / d.track_width_m * (wr - wl);
                assert!(
                    (v - a.v_mps).abs() < 1e-9 && (w - a.omega_radps).abs() < 1e-9,
                    "sample {i}: wheels do not match twist"
                );
                for (v, w) in ends {
                    let half = 0.5 * d.track_width_m * w;
                    flag("wheel_speed", i, (v - half) / r, d.max_wheel_speed_radps);
                    flag("wheel_speed", i, (v + half) / r, d.max_wheel_speed_radps);
                    let l = &d.limits;
                    if v > 0.0
                        && let Some(m) = l.max_speed_mps
                    {
                        flag("speed", i, v, m);
                    }
                    if v < 0.0
                        && let Some(m) = l.max_reverse_speed_mps
                    {
                        flag("reverse_speed", i, v, m);
                    }
                    if v < 0.0 && !d.reverse {
                        flag("reverse_forbidden", i, v, 0.0);
                    }
                    if let Some(m) = l.max_yaw_rate_radps {
                        flag("yaw_rate", i, w, m);
                    }
                    if let Some(m) = l.max_lateral_accel_mps2 {
                        flag("lateral_accel", i, v * w, m);
                    }
                }
                if i + 1 < s.len() {
                    let b = &s[i + 1];
                    let dt = b.t_s - a.t_s;
                    assert!(dt > 0.0, "time does not increase at {i}");
                    let al = (b.wheel_left_radps.unwrap() - wl) / dt;
                    let ar = (b.wheel_right_radps.unwrap() - wr) / dt;
                    flag("wheel_accel", i, al, d.max_wheel_accel_radps2);
                    flag("wheel_accel", i, ar, d.max_wheel_accel_radps2);
                    let dv = (b.v_mps.abs() - a.v_mps.abs()) / dt;
                    if dv > 0.0
                        && let Some(m) = d.limits.max_accel_mps2
                    {
                        flag("accel", i, dv, m);
                    }
                    if dv < 0.0
                        && let Some(m) = d.limits.max_decel_mps2
                    {
                        flag("decel", i, dv, m);
                    }
                }
            }
            Platform::Car(c) => {
                let steer = a.steer_rad.unwrap();
                assert!(a.kappa_per_m.is_some(), "car sample {i} rotates in place");
                let k = a.kappa_per_m.unwrap();
                assert!(
                    (steer.tan() / c.wheelbase_m - k).abs() < 1e-9,
                    "sample {i}: steer does not match kappa"
                );
                assert!(
                    (a.v_mps * steer.tan() / c.wheelbase_m - a.omega_radps).abs() < 1e-9,
                    "sample {i}: yaw rate does not match steer"
                );
                flag("steer", i, steer, c.max_steer_rad);
                for (v, w) in ends {
                    if v > 0.0 {
                        flag("speed", i, v, c.max_speed_mps);
                    }
                    if v < 0.0 {
                        flag("reverse_speed", i, v, c.reverse_speed_limit_mps());
                    }
                    flag("lateral_accel", i, v * w, c.max_lateral_accel_mps2);
                }
                if i + 1 < s.len() {
                    let b = &s[i + 1];
                    let dt = b.t_s - a.t_s;
                    assert!(dt > 0.0, "time does not increase at {i}");
                    let dv = (b.v_mps.abs() - a.v_mps.abs()) / dt;
                    if dv > 0.0 {
                        flag("accel", i, dv, c.max_accel_mps2);
                    } else {
                        flag("decel", i, dv, c.max_decel_mps2);
                    }
                    if a.v_mps * b.v_mps < 0.0 {
                        flag("gear_change_in_motion", i, 1.0, 0.0);
                    }
                    if let Some(m) = c.max_steer_rate_radps {
                        let rate = (b.steer_rad.unwrap() - steer) / dt;
                        flag("steer_rate", i, rate, m);
                    }
                }
            }
        }
    }
    out
}
