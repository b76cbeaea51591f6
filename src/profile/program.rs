//! The stop-to-stop programs: checks of the options and the path, the split into segments,
//! their resampling, and the rows of each segment's program.

use super::*;

/// A bound with the limit it comes from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bound {
    pub value: f64,
    pub limit: Limit,
}

impl Bound {
    fn tighten(&mut self, value: f64, limit: Limit) {
        if value < self.value {
            *self = Bound { value, limit };
        }
    }
}

/// `coef_a a_i + coef_b0 b_i + coef_b1 b_{i+1} <= limit`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinearRow {
    pub interval: usize,
    pub coef_a: f64,
    pub coef_b0: f64,
    pub coef_b1: f64,
    pub limit: f64,
    pub kind: Limit,
}

/// One stop-to-stop program.
#[derive(Debug, Clone)]
pub(crate) struct SegmentProblem {
    /// Parameter length of each interval (metres of path, or of wheel-rim travel through a
    /// rotation).
    pub ds: Vec<f64>,
    /// Cap on b at each sample.
    pub cap: Vec<Bound>,
    /// Bounds on a per interval.
    pub a_lo: Vec<Bound>,
    /// Bounds on a per interval.
    pub a_hi: Vec<Bound>,
    /// Extra linear rows.
    pub rows: Vec<LinearRow>,
    /// Scale of the surrogate objective: 1 / (b_ref * segment length).
    pub objective_scale: f64,
    /// Scale of the time objective: sqrt(b_ref) / segment length.
    pub time_scale: f64,
    /// The largest b the segment can reach (forward/backward envelope).
    pub b_ref: f64,
}

/// A resampled node of a segment.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub(super) pose: Pose2,
    pub(super) s_m: f64,
    /// Original path sample index of the interval this node starts (or ends, for the last).
    pub(super) source: usize,
    /// Curvature of the interval leaving the node (arriving, for the last node).
    pub(super) kappa: f64,
    /// Rotation direction (+1 left, -1 right) of the interval leaving (arriving) the node.
    pub(super) turn: f64,
}

#[derive(Debug, Clone)]
pub(super) struct Segment {
    pub(super) motion: Motion,
    pub(super) nodes: Vec<Node>,
    pub(super) first_index: usize,
    pub(super) last_index: usize,
}

pub(super) fn check_options(o: &ProfileOptions) -> Result<(), ProfileError> {
    let bad = |field, value: f64, reason| {
        Err(ProfileError::InvalidOption {
            field,
            value: value.to_string(),
            reason,
        })
    };
    if !(o.jerk_weight.is_finite() && o.jerk_weight >= 0.0) {
        return bad("jerk_weight", o.jerk_weight, "must be a finite number >= 0");
    }
    if !(o.max_spacing_m.is_finite() && o.max_spacing_m > 0.0) {
        return bad(
            "max_spacing_m",
            o.max_spacing_m,
            "must be a positive length",
        );
    }
    if !(o.max_rotation_step_rad.is_finite() && o.max_rotation_step_rad > 0.0) {
        return bad(
            "max_rotation_step_rad",
            o.max_rotation_step_rad,
            "must be a positive angle",
        );
    }
    if o.min_segment_intervals < 2 {
        return bad(
            "min_segment_intervals",
            o.min_segment_intervals as f64,
            "must be at least 2",
        );
    }
    if !(o.steer_jump_rad.is_finite() && o.steer_jump_rad >= 0.0) {
        return bad("steer_jump_rad", o.steer_jump_rad, "must be >= 0");
    }
    if !(o.speed_floor_mps.is_finite() && o.speed_floor_mps >= 0.0) {
        return bad("speed_floor_mps", o.speed_floor_mps, "must be >= 0");
    }
    if !(o.limit_margin.is_finite() && (0.0..1e-3).contains(&o.limit_margin)) {
        return bad("limit_margin", o.limit_margin, "must lie in [0, 1e-3)");
    }
    if !(o.max_time_loss.is_finite() && o.max_time_loss >= 0.0) {
        return bad(
            "max_time_loss",
            o.max_time_loss,
            "must be a finite number >= 0",
        );
    }
    if o.max_iterations == 0 {
        return bad("max_iterations", 0.0, "must be at least 1");
    }
    Ok(())
}

/// Checks the robot, the size of the resampled path, and the path against what the platform
/// can drive at all.
pub(super) fn check_path(
    robot: &Robot,
    path: &Path,
    o: &ProfileOptions,
) -> Result<(), ProfileError> {
    robot.validate()?;
    if !path.is_at_rest() {
        Path::from_samples(path.samples.clone())?;
    }
    let needed: f64 = path.length_m() / o.max_spacing_m
        + path.rotation_rad() / o.max_rotation_step_rad
        + path.samples.len() as f64;
    if needed.is_nan() || needed > o.max_samples as f64 {
        return Err(ProfileError::TooManySamples {
            count: needed.ceil(),
            limit: o.max_samples,
        });
    }
    let n = path.samples.len();
    for (index, s) in path.samples[..n - 1].iter().enumerate() {
        let s_m = s.s_m;
        if s.motion == Motion::Rotate && !robot.platform.can_rotate_in_place() {
            return Err(ProfileError::RotationInPlaceForbidden { index, s_m });
        }
        if s.motion == Motion::Reverse && !robot.platform.allows_reverse() {
            return Err(ProfileError::ReverseForbidden { index, s_m });
        }
        if let (Platform::Car(c), Some(k)) = (&robot.platform, s.kappa_per_m) {
            let limit = c.max_curvature_per_m();
            if k.abs() > limit * (1.0 + 1e-9) {
                return Err(ProfileError::CurvatureExceeded {
                    index,
                    s_m,
                    kappa_per_m: k,
                    limit_per_m: limit,
                });
            }
        }
    }
    Ok(())
}

pub(super) fn steer_of(car: &Car, kappa: f64) -> f64 {
    car.steer_of_curvature(kappa)
}

/// Splits the path into stop-to-stop segments and resamples each.
pub(super) fn segments(robot: &Robot, path: &Path, o: &ProfileOptions) -> Vec<Segment> {
    let samples = &path.samples;
    let n = samples.len();
    // Interval i runs from sample i to i + 1; drop rotations by a zero angle.
    let turn_of = |i: usize| {
        let d = angle_diff(samples[i + 1].pose.theta, samples[i].pose.theta);
        if d > 0.0 { 1.0 } else { -1.0 }
    };
    let intervals: Vec<usize> = (0..n - 1)
        .filter(|&i| {
            samples[i].motion != Motion::Rotate
                || angle_diff(samples[i + 1].pose.theta, samples[i].pose.theta).abs() > 1e-12
        })
        .collect();
    let rate_limited_car = match &robot.platform {
        Platform::Car(c) if c.max_steer_rate_radps.is_some() => Some(*c),
        _ => None,
    };
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for &i in &intervals {
        let split = match groups.last().and_then(|g| g.last()) {
            None => true,
            Some(&prev) => {
                let (a, b) = (&samples[prev], &samples[i]);
                a.motion != b.motion
                    || (a.motion == Motion::Rotate && turn_of(prev) != turn_of(i))
                    || rate_limited_car.is_some_and(|c| {
                        let da = steer_of(&c, a.kappa_per_m.unwrap_or(0.0));
                        let db = steer_of(&c, b.kappa_per_m.unwrap_or(0.0));
                        (db - da).abs() > o.steer_jump_rad
                    })
            }
        };
        if split {
            groups.push(vec![i]);
        } else if let Some(g) = groups.last_mut() {
            g.push(i);
        }
    }
    groups
        .into_iter()
        .map(|g| {
            let motion = samples[g[0]].motion;
            let lens: Vec<f64> = g
                .iter()
                .map(|&i| match motion {
                    Motion::Rotate => {
                        angle_diff(samples[i + 1].pose.theta, samples[i].pose.theta).abs()
                    }
                    _ => samples[i + 1].s_m - samples[i].s_m,
                })
                .collect();
            let step = match motion {
                Motion::Rotate => o.max_rotation_step_rad,
                _ => o.max_spacing_m,
            };
            let mut pieces: Vec<usize> = lens
                .iter()
                .map(|&l| ((l / step - 1e-9).ceil() as usize).max(1))
                .collect();
            let total: usize = pieces.iter().sum();
            if total < o.min_segment_intervals {
                let factor = o.min_segment_intervals.div_ceil(total);
                for p in pieces.iter_mut() {
                    *p *= factor;
                }
            }
            let mut nodes = Vec::new();
            for (k, &i) in g.iter().enumerate() {
                let a = samples[i];
                let kappa = a.kappa_per_m.unwrap_or(0.0);
                let turn = if motion == Motion::Rotate {
                    turn_of(i)
                } else {
                    0.0
                };
                let sigma = motion.sign();
                for m in 0..pieces[k] {
                    let u = lens[k] * m as f64 / pieces[k] as f64;
                    let pose = match motion {
                        Motion::Rotate => {
                            Pose2::new(a.pose.x, a.pose.y, normalize_angle(a.pose.theta + turn * u))
                        }
                        _ => integrate_exact(a.pose, sigma, sigma * kappa, u),
                    };
                    let s_m = if motion == Motion::Rotate {
                        a.s_m
                    } else {
                        a.s_m + u
                    };
                    nodes.push(Node {
                        pose,
                        s_m,
                        source: i,
                        kappa,
                        turn,
                    });
                }
            }
            let last = g[g.len() - 1];
            let end = samples[last + 1];
            let prev = nodes[nodes.len() - 1];
            nodes.push(Node {
                pose: end.pose,
                s_m: end.s_m,
                source: last + 1,
                ..prev
            });
            Segment {
                motion,
                nodes,
                first_index: g[0],
                last_index: last + 1,
            }
        })
        .collect()
}

/// Builds the program of one segment (limits shrunk by the margin).
pub(super) fn build_problem(robot: &Robot, seg: &Segment, o: &ProfileOptions) -> SegmentProblem {
    let shrink = 1.0 - o.limit_margin;
    let nodes = &seg.nodes;
    let n = nodes.len();
    let sigma = seg.motion.sign();
    let inf = Bound {
        value: f64::INFINITY,
        limit: Limit::Speed,
    };
    let mut cap = vec![inf; n];
    let mut a_lo = vec![
        Bound {
            value: f64::NEG_INFINITY,
            limit: Limit::Decel,
        };
        n - 1
    ];
    let mut a_hi = vec![
        Bound {
            value: f64::INFINITY,
            limit: Limit::Accel,
        };
        n - 1
    ];
    let mut rows = Vec::new();
    let mut ds = Vec::with_capacity(n - 1);
    // Caps that hold on a whole interval are applied at both of its ends.
    let cap_interval = |cap: &mut Vec<Bound>, i: usize, value: f64, limit: Limit| {
        cap[i].tighten(value, limit);
        cap[i + 1].tighten(value, limit);
    };
    match (&robot.platform, seg.motion) {
        (Platform::DiffDrive(d), Motion::Rotate) => {
            let half = 0.5 * d.track_width_m;
            let rim = d.max_rim_speed_mps() * shrink;
            let rim_acc = d.wheel_radius_m * d.max_wheel_accel_radps2 * shrink;
            for i in 0..n - 1 {
                ds.push(half * angle_diff(nodes[i + 1].pose.theta, nodes[i].pose.theta).abs());
                cap_interval(&mut cap, i, rim * rim, Limit::WheelSpeed);
                if let Some(w) = d.limits.max_yaw_rate_radps {
                    let p = w * half * shrink;
                    cap_interval(&mut cap, i, p * p, Limit::YawRate);
                }
                a_hi[i].tighten(rim_acc, Limit::WheelAccel);
                a_lo[i] = Bound {
                    value: -rim_acc,
                    limit: Limit::WheelAccel,
                };
            }
        }
        (Platform::DiffDrive(d), _) => {
            diff_drive_translation(d, seg, shrink, &mut cap, &mut a_lo, &mut a_hi, &mut rows);
            for i in 0..n - 1 {
                ds.push(nodes[i + 1].s_m - nodes[i].s_m);
            }
            // Coupled wheel-acceleration rows need ds: fill them now.
            for row in rows.iter_mut() {
                let dsi = ds[row.interval];
                row.coef_b0 /= dsi;
                row.coef_b1 /= dsi;
            }
        }
        (Platform::Car(c), _) => {
            let vmax = if sigma > 0.0 {
                (c.max_speed_mps, Limit::Speed)
            } else {
                (c.reverse_speed_limit_mps(), Limit::ReverseSpeed)
            };
            let steer: Vec<f64> = nodes.iter().map(|nd| steer_of(c, nd.kappa)).collect();
            for i in 0..n - 1 {
                let dsi = nodes[i + 1].s_m - nodes[i].s_m;
                ds.push(dsi);
                let v = vmax.0 * shrink;
                cap_interval(&mut cap, i, v * v, vmax.1);
                let k = nodes[i].kappa.abs();
                if k > 0.0 {
                    cap_interval(
                        &mut cap,
                        i,
                        c.max_lateral_accel_mps2 * shrink / k,
                        Limit::LateralAccel,
                    );
                }
                if let Some(rate) = c.max_steer_rate_radps {
                    // The last node carries the arriving steering angle: no change there.
                    let dd = if i + 1 == n - 1 {
                        0.0
                    } else {
                        (steer[i + 1] - steer[i]).abs()
                    };
                    if dd > 0.0 {
                        let v = dsi * rate * shrink / dd;
                        cap_interval(&mut cap, i, v * v, Limit::SteerRate);
                    }
                }
                a_hi[i].tighten(c.max_accel_mps2 * shrink, Limit::Accel);
                a_lo[i] = Bound {
                    value: -c.max_decel_mps2 * shrink,
                    limit: Limit::Decel,
                };
            }
        }
    }
    let mut problem = SegmentProblem {
        ds,
        cap,
        a_lo,
        a_hi,
        rows,
        objective_scale: 1.0,
        time_scale: 1.0,
        b_ref: 1.0,
    };
    // Scale the objective by what this segment can reach (not by the caps alone), so that a
    // 1 mm segment is solved as accurately as a 100 m one.
    let reachable = forward_backward(&problem)
        .into_iter()
        .fold(0.0f64, f64::max);
    let length: f64 = problem.ds.iter().sum();
    if reachable > 0.0 && length > 0.0 {
        problem.b_ref = reachable;
        problem.objective_scale = 1.0 / (reachable * length);
        problem.time_scale = reachable.sqrt() / length;
    }
    problem
}

pub(super) fn diff_drive_translation(
    d: &DiffDrive,
    seg: &Segment,
    shrink: f64,
    cap: &mut [Bound],
    a_lo: &mut [Bound],
    a_hi: &mut [Bound],
    rows: &mut Vec<LinearRow>,
) {
    let nodes = &seg.nodes;
    let n = nodes.len();
    let sigma = seg.motion.sign();
    let half = 0.5 * d.track_width_m;
    let rim = d.max_rim_speed_mps() * shrink;
    let rim_acc = d.wheel_radius_m * d.max_wheel_accel_radps2 * shrink;
    let l = &d.limits;
    let (vmax, vlimit) = if sigma > 0.0 {
        (l.max_speed_mps, Limit::Speed)
    } else {
        (l.max_reverse_speed_mps, Limit::ReverseSpeed)
    };
    for i in 0..n - 1 {
        let k = nodes[i].kappa;
        let mut cap_both = |value: f64, limit: Limit| {
            cap[i].tighten(value, limit);
            cap[i + 1].tighten(value, limit);
        };
        let u = rim / (1.0 + k.abs() * half);
        cap_both(u * u, Limit::WheelSpeed);
        if let Some(v) = vmax {
            cap_both((v * shrink).powi(2), vlimit);
        }
        if k != 0.0 {
            if let Some(w) = l.max_yaw_rate_radps {
                cap_both((w * shrink / k.abs()).powi(2), Limit::YawRate);
            }
            if let Some(a) = l.max_lateral_accel_mps2 {
                cap_both(a * shrink / k.abs(), Limit::LateralAccel);
            }
        }
        if let Some(a) = l.max_accel_mps2 {
            a_hi[i].tighten(a * shrink, Limit::Accel);
        }
        if let Some(a) = l.max_decel_mps2 {
            a_lo[i] = Bound {
                value: -a * shrink,
                limit: Limit::Decel,
            };
        }
        // Wheel accelerations between samples i and i + 1. Rim speed at a sample is
        // c sdot with c = sigma (1 +- kappa L/2) of the interval leaving it. The finite
        // difference over dt_i is c_i a_i + dc g / ds_i with g = sdot_{i+1} (sdot_i +
        // sdot_{i+1}) / 2, which lies in [b_{i+1} / 2, (b_i + 3 b_{i+1}) / 4]; the extremes
        // are linear in b and bound it from both sides.
        let k_next = if i + 1 == n - 1 {
            k
        } else {
            nodes[i + 1].kappa
        };
        // A coupled term that is tiny even at the largest speed (curvature noise of a
        // reconstructed arc) is folded into the bound on a instead: |c a| <= A - |dc| g_max / ds.
        let ds = nodes[i + 1].s_m - nodes[i].s_m;
        let g_max = cap[i].value.max(cap[i + 1].value);
        let mut a_bound = f64::INFINITY;
        for w in [1.0, -1.0] {
            let c = sigma * (1.0 + w * k * half);
            let dc = sigma * w * (k_next - k) * half;
            let coupled = dc.abs() * g_max / ds;
            if coupled <= 1e-3 * rim_acc {
                a_bound = a_bound.min((rim_acc - coupled) / c.abs());
                continue;
            }
            for (g0, g1) in [(0.0, 0.5), (0.25, 0.75)] {
                for side in [1.0, -1.0] {
                    rows.push(LinearRow {
                        interval: i,
                        coef_a: side * c,
                        coef_b0: side * dc * g0,
                        coef_b1: side * dc * g1,
                        limit: rim_acc,
                        kind: Limit::WheelAccel,
                    });
                }
            }
        }
        if a_bound.is_finite() {
            a_hi[i].tighten(a_bound, Limit::WheelAccel);
            if -a_bound > a_lo[i].value {
                a_lo[i] = Bound {
                    value: -a_bound,
                    limit: Limit::WheelAccel,
                };
            }
        }
    }
}
