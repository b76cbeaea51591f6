//! The rules that turn one controller's parameters (and the URDF) into a robot section.

use super::params::Node;
use super::urdf::Urdf;
use super::{
    AGREE_M, ControllerJoints, ControllerKind, FootprintSource, ImportError, Prefer, Sheet, Val,
    reconcile,
};
use nalgebra::Vector3;

use crate::robot::Footprint;

/// What every rule reads.
pub(super) struct Context<'a> {
    pub(super) node: &'a Node,
    pub(super) origin: &'a str,
    pub(super) urdf: Option<&'a Urdf>,
    pub(super) base: &'a str,
    pub(super) prefer: Option<Prefer>,
}

impl Context<'_> {
    /// The number at the first of `keys` the node has, with its source.
    fn num(&self, keys: &[&str]) -> Result<Option<(f64, String)>, ImportError> {
        for k in keys {
            if let Some(v) = self.node.number(k, self.origin)? {
                return Ok(Some((
                    v,
                    format!("{}: {}", self.origin, self.node.qualified(k)),
                )));
            }
        }
        Ok(None)
    }

    /// The joint names at the first of `keys` the node has.
    fn names(&self, keys: &[&str]) -> Result<Vec<String>, ImportError> {
        for k in keys {
            if let Some(v) = self.node.strings(k, self.origin)? {
                return Ok(v);
            }
        }
        Ok(Vec::new())
    }

    fn src_joint(&self, joint: &str, what: &str) -> String {
        let u = self.urdf.map(|u| u.origin.as_str()).unwrap_or("");
        format!("{u}: joint `{joint}` {what}")
    }
}

/// A joint's position in the base frame.
type Position = Vector3<f64>;

/// The positions in the base frame of two groups of joints the controller names (`a_key`
/// names the first group in the error when either is empty).
fn joint_groups(
    ctx: &Context,
    u: &Urdf,
    a: &[String],
    b: &[String],
    a_key: &str,
) -> Result<(Vec<Position>, Vec<Position>), ImportError> {
    if a.is_empty() || b.is_empty() {
        return Err(ImportError::new(
            ctx.origin,
            &ctx.node.qualified(a_key),
            "",
            "the URDF cannot be matched without the controller's joint names",
        ));
    }
    let pos = |j: &String| u.joint_pose_in(ctx.base, j).map(|p| p.translation.vector);
    let pa = a.iter().map(pos).collect::<Result<_, _>>()?;
    let pb = b.iter().map(pos).collect::<Result<_, _>>()?;
    Ok((pa, pb))
}

/// The mean of one coordinate of `points`.
fn mean_of(points: &[Vector3<f64>], coord: fn(&Vector3<f64>) -> f64) -> f64 {
    points.iter().map(coord).sum::<f64>() / points.len() as f64
}

/// The smallest velocity limit of `joints` in the URDF, when every one has one.
fn velocity_limit(ctx: &Context, joints: &[String]) -> Result<Option<(f64, String)>, ImportError> {
    let Some(u) = ctx.urdf else { return Ok(None) };
    let mut best: Option<(f64, String)> = None;
    for j in joints {
        let Some(v) = u
            .joint(j)?
            .limit
            .and_then(|l| l.velocity)
            .filter(|v| *v > 0.0)
        else {
            return Ok(None);
        };
        if best.as_ref().is_none_or(|b| v < b.0) {
            best = Some((v, ctx.src_joint(j, "<limit velocity>")));
        }
    }
    Ok(best)
}

/// The differential-drive section. Returns the section name, the joints, and the position of
/// kinoplan's reference point (the wheel axle midpoint) in the base frame.
pub(super) fn diff_drive(
    ctx: &Context,
    sheet: &mut Sheet,
) -> Result<(&'static str, ControllerJoints, [f64; 2]), ImportError> {
    let node = ctx.node;
    let left = ctx.names(&["left_wheel_names", "left_wheel"])?;
    let right = ctx.names(&["right_wheel_names", "right_wheel"])?;
    let mult_sep = ctx
        .num(&["wheel_separation_multiplier"])?
        .map_or(1.0, |v| v.0);
    let mult_l = ctx
        .num(&["left_wheel_radius_multiplier", "wheel_radius_multiplier"])?
        .map_or(1.0, |v| v.0);
    let mult_r = ctx
        .num(&["right_wheel_radius_multiplier", "wheel_radius_multiplier"])?
        .map_or(1.0, |v| v.0);
    if mult_l != mult_r {
        return Err(ImportError::new(
            ctx.origin,
            &node.qualified("left_wheel_radius_multiplier"),
            &format!("{mult_l:?}"),
            &format!(
                "differs from right_wheel_radius_multiplier = {mult_r:?}: kinoplan's differential drive has one wheel radius; calibrate the wheels or give equal multipliers"
            ),
        ));
    }
    // The URDF's view: wheel positions in the base frame, wheel radii.
    let mut urdf_sep = None;
    let mut urdf_radius = None;
    let mut axle = [0.0, 0.0];
    if let Some(u) = ctx.urdf {
        let (ly, ry) = joint_groups(ctx, u, &left, &right, "left_wheel_names")?;
        let yl = mean_of(&ly, |p| p.y);
        let yr = mean_of(&ry, |p| p.y);
        let sep = yl - yr;
        if sep <= 0.0 {
            return Err(ImportError::new(
                &u.origin,
                &format!("joint `{}`", left[0]),
                &format!("y = {yl:?}"),
                &format!(
                    "the controller's left wheel is not left of its right wheel `{}` (y = {yr:?}) in frame `{}`: the wheels are swapped",
                    right[0], ctx.base
                ),
            ));
        }
        urdf_sep = Some((
            sep,
            format!(
                "{}: joints `{}` / `{}` (y distance in `{}`)",
                u.origin, left[0], right[0], ctx.base
            ),
        ));
        axle = [
            0.5 * (mean_of(&ly, |p| p.x) + mean_of(&ry, |p| p.x)),
            0.5 * (yl + yr),
        ];
        let mut radii = Vec::new();
        for j in left.iter().chain(right.iter()) {
            if let Some(r) = u.wheel_radius(j)? {
                radii.push((r, j.clone()));
            }
        }
        if let Some((r0, j0)) = radii.first() {
            if let Some((r1, j1)) = radii.iter().find(|(r, _)| (r - r0).abs() > AGREE_M) {
                return Err(ImportError::new(
                    &u.origin,
                    &format!("joint `{j1}`"),
                    &format!("radius {r1:?}"),
                    &format!("the wheels differ: joint `{j0}` has radius {r0:?}"),
                ));
            }
            urdf_radius = Some((*r0, ctx.src_joint(j0, "link collision radius")));
        }
    }
    let sep = reconcile(
        "diff_drive.track_width_m",
        ctx.num(&["wheel_separation"])?,
        urdf_sep,
        AGREE_M,
        ctx.prefer,
        &mut sheet.notes,
    )?;
    let radius = reconcile(
        "diff_drive.wheel_radius_m",
        ctx.num(&["wheel_radius"])?,
        urdf_radius,
        AGREE_M,
        ctx.prefer,
        &mut sheet.notes,
    )?;
    let scaled =
        |found: Option<(Val, String, bool)>, m: f64, what: &str, notes: &mut Vec<String>| {
            found.map(|(v, s, a)| match v {
                Val::Num(x) if m != 1.0 => {
                    notes.push(format!(
                        "{what} {m:?} applied: the controller drives with {:?}",
                        x * m
                    ));
                    (Val::Num(x * m), format!("{s} x {what} {m:?}"), a)
                }
                other => (other, s, a),
            })
        };
    let sep = scaled(
        sep,
        mult_sep,
        "wheel_separation_multiplier",
        &mut sheet.notes,
    );
    let radius = scaled(radius, mult_l, "wheel radius multiplier", &mut sheet.notes);
    sheet.put("diff_drive.wheel_radius_m", radius)?;
    sheet.put("diff_drive.track_width_m", sep)?;
    let r = sheet.num("diff_drive.wheel_radius_m");

    // Body limits (ROS 2 speed limiter): `has_*_limits: false` switches a group off.
    let on =
        |k: &str| -> Result<bool, ImportError> { Ok(node.boolean(k, ctx.origin)? != Some(false)) };
    let lin_v = on("linear.x.has_velocity_limits")?;
    let lin_a = on("linear.x.has_acceleration_limits")?;
    let ang_v = on("angular.z.has_velocity_limits")?;
    let gated = |on: bool, keys: &[&str]| -> Result<Option<(f64, String)>, ImportError> {
        if on { ctx.num(keys) } else { Ok(None) }
    };
    let vmax = gated(lin_v, &["linear.x.max_velocity"])?;
    let vmin = gated(lin_v, &["linear.x.min_velocity"])?;
    let amax = gated(lin_a, &["linear.x.max_acceleration"])?;
    let dmax = gated(
        lin_a,
        &["linear.x.max_deceleration", "linear.x.min_acceleration"],
    )?
    .map(|(v, s)| (v.abs(), s));
    let wmax = gated(ang_v, &["angular.z.max_velocity"])?;

    let wheel_limit = velocity_limit(
        ctx,
        &left.iter().chain(right.iter()).cloned().collect::<Vec<_>>(),
    )?;
    let wheel_speed = match (wheel_limit, &vmax, r) {
        (Some((v, s)), _, _) => Some((Val::Num(v), s, false)),
        (None, Some((v, s)), Some(r)) => Some((
            Val::Num(v / r),
            format!("{s} / wheel radius (the rim at the linear limit)"),
            true,
        )),
        _ => None,
    };
    sheet.put("diff_drive.max_wheel_speed_radps", wheel_speed)?;
    let wheel_accel = match (&amax, r) {
        (Some((a, s)), Some(r)) => Some((Val::Num(a / r), format!("{s} / wheel radius"), true)),
        _ => None,
    };
    sheet.put("diff_drive.max_wheel_accel_radps2", wheel_accel)?;
    let reverse = match &vmin {
        Some((v, s)) => Some((Val::Bool(*v < 0.0), s.clone(), false)),
        None => Some((
            Val::Bool(true),
            "the controller accepts negative linear.x".to_string(),
            true,
        )),
    };
    sheet.put("diff_drive.reverse", reverse)?;
    let opt = |sheet: &mut Sheet, key: &str, v: Option<(f64, String)>| -> Result<(), ImportError> {
        match v {
            Some((x, s)) => sheet.put(key, Some((Val::Num(x), s, false))),
            None => {
                // Optional: only the caller's --set gives it then.
                if sheet.set.iter().any(|(k, _)| k == key) {
                    sheet.put(key, None)
                } else {
                    Ok(())
                }
            }
        }
    };
    opt(sheet, "diff_drive.max_speed_mps", vmax)?;
    opt(
        sheet,
        "diff_drive.max_reverse_speed_mps",
        vmin.filter(|v| v.0 < 0.0).map(|(v, s)| (-v, s)),
    )?;
    opt(sheet, "diff_drive.max_accel_mps2", amax)?;
    opt(sheet, "diff_drive.max_decel_mps2", dmax)?;
    opt(sheet, "diff_drive.max_yaw_rate_radps", wmax)?;
    opt(sheet, "diff_drive.max_lateral_accel_mps2", None)?;
    Ok((
        "diff_drive",
        ControllerJoints {
            left_or_traction: left,
            right_or_steering: right,
            ..ControllerJoints::default()
        },
        axle,
    ))
}

/// The car section of a steering controller.
pub(super) fn car(
    ctx: &Context,
    kind: ControllerKind,
    sheet: &mut Sheet,
) -> Result<(&'static str, ControllerJoints, [f64; 2]), ImportError> {
    let node = ctx.node;
    if node.boolean("front_steering", ctx.origin)? == Some(false) {
        return Err(ImportError::new(
            ctx.origin,
            &node.qualified("front_steering"),
            "false",
            "rear-wheel steering is not modelled (kinoplan's car steers its front axle)",
        ));
    }
    let traction = ctx.names(&["traction_joints_names", "rear_wheels_names"])?;
    let steering = ctx.names(&["steering_joints_names", "front_wheels_names"])?;
    let radius_keys: &[&str] = match kind {
        ControllerKind::Bicycle => &["traction_wheel_radius", "rear_wheel_radius"],
        _ => &["traction_wheels_radius", "rear_wheels_radius"],
    };
    let steer_track = match kind {
        ControllerKind::Ackermann => ctx.num(&[
            "steering_track_width",
            "front_wheel_track",
            "traction_track_width",
            "rear_wheel_track",
        ])?,
        _ => None,
    };
    let mut urdf_wheelbase = None;
    let mut urdf_radius = None;
    let mut axle = [0.0, 0.0];
    let mut steer_limit = None;
    let mut steer_rate = None;
    let mut first_left = true;
    if let Some(u) = ctx.urdf {
        let (tp, sp) = joint_groups(ctx, u, &traction, &steering, "traction_joints_names")?;
        axle = [mean_of(&tp, |p| p.x), mean_of(&tp, |p| p.y)];
        let front = mean_of(&sp, |p| p.x);
        urdf_wheelbase = Some((
            front - axle[0],
            format!(
                "{}: joints `{}` to `{}` (x distance in `{}`)",
                u.origin, traction[0], steering[0], ctx.base
            ),
        ));
        if let Some(r) = u.wheel_radius(&traction[0])? {
            urdf_radius = Some((r, ctx.src_joint(&traction[0], "link collision radius")));
        }
        // Steering limits: every steering joint needs lower and upper.
        let mut limits = Vec::new();
        for (j, p) in steering.iter().zip(&sp) {
            let l = u.joint(j)?.limit;
            let (Some(lo), Some(hi)) = (l.and_then(|l| l.lower), l.and_then(|l| l.upper)) else {
                return Err(ImportError::new(
                    &u.origin,
                    &format!("joint `{j}`"),
                    "",
                    &format!(
                        "a steering joint needs <limit lower=... upper=...> (radians; this one is `{}`): the steering range cannot be assumed",
                        u.joint(j)?.kind
                    ),
                ));
            };
            if !(lo < 0.0 && hi > 0.0) {
                return Err(ImportError::new(
                    &u.origin,
                    &format!("joint `{j}` limit"),
                    &format!("[{lo:?}, {hi:?}]"),
                    "a steering range must hold both signs (left and right)",
                ));
            }
            limits.push((j.clone(), lo, hi, p.y));
        }
        if limits.len() >= 2 {
            first_left = limits[0].3 > limits[1].3;
        }
        steer_rate = velocity_limit(ctx, &steering)?;
        steer_limit = Some(limits);
    }
    let wheelbase = reconcile(
        "car.wheelbase_m",
        ctx.num(&["wheelbase"])?,
        urdf_wheelbase,
        AGREE_M,
        ctx.prefer,
        &mut sheet.notes,
    )?;
    sheet.put("car.wheelbase_m", wheelbase)?;
    let l = sheet.num("car.wheelbase_m");
    let radius = reconcile(
        "traction wheel radius",
        ctx.num(radius_keys)?,
        urdf_radius,
        AGREE_M,
        ctx.prefer,
        &mut sheet.notes,
    )?;
    let r = radius.as_ref().and_then(|(v, _, _)| match v {
        Val::Num(x) => Some(*x),
        Val::Bool(_) => None,
    });
    let steer = match (steer_limit, l) {
        (Some(limits), Some(l)) => Some(max_steer(&limits, l, steer_track.clone(), kind, ctx)?),
        _ => None,
    };
    sheet.put("car.max_steer_rad", steer)?;
    if let Some((v, s)) = steer_rate {
        sheet.put("car.max_steer_rate_radps", Some((Val::Num(v), s, false)))?;
    } else if sheet
        .set
        .iter()
        .any(|(k, _)| k == "car.max_steer_rate_radps")
    {
        sheet.put("car.max_steer_rate_radps", None)?;
    } else {
        sheet.notes.push(
            "no steering-joint velocity limit: the robot has no steering-rate limit".to_string(),
        );
    }
    sheet.put(
        "car.reverse",
        Some((
            Val::Bool(true),
            "steering controllers accept negative linear.x".to_string(),
            true,
        )),
    )?;
    let traction_limit = velocity_limit(ctx, &traction)?;
    let speed = match (traction_limit, r) {
        (Some((w, s)), Some(r)) => Some((
            Val::Num(w * r),
            format!("{s} x traction wheel radius"),
            false,
        )),
        _ => None,
    };
    sheet.put("car.max_speed_mps", speed)?;
    if sheet
        .set
        .iter()
        .any(|(k, _)| k == "car.max_reverse_speed_mps")
    {
        sheet.put("car.max_reverse_speed_mps", None)?;
    }
    for key in [
        "car.max_accel_mps2",
        "car.max_decel_mps2",
        "car.max_lateral_accel_mps2",
    ] {
        sheet.put(key, None)?;
    }
    Ok((
        "car",
        ControllerJoints {
            left_or_traction: traction,
            right_or_steering: steering,
            traction_radius_m: r,
            steering_track_m: steer_track.map(|t| t.0),
            first_steering_is_left: first_left,
        },
        axle,
    ))
}

/// The bicycle-equivalent steering limit of the steering joints' ranges. One joint: the
/// smaller of its two sides. Two (Ackermann, track `T`): for each turn direction the centre
/// radius each wheel allows (inner wheel `L / tan(a) + T/2`, outer `L / tan(a) - T/2`), the
/// larger of the two; the limit is `atan(L / R)` for the larger radius of the two directions.
fn max_steer(
    limits: &[(String, f64, f64, f64)],
    l: f64,
    track: Option<(f64, String)>,
    kind: ControllerKind,
    ctx: &Context,
) -> Result<(Val, String, bool), ImportError> {
    let u = ctx.urdf.map(|u| u.origin.as_str()).unwrap_or("");
    if limits.len() == 1 || kind != ControllerKind::Ackermann {
        let (j, lo, hi, _) = &limits[0];
        let a = hi.min(-lo);
        return Ok((
            Val::Num(a),
            format!("{u}: joint `{j}` <limit lower upper> (the smaller side)"),
            false,
        ));
    }
    let Some((t, tsrc)) = track else {
        return Err(ImportError::new(
            ctx.origin,
            &ctx.node.qualified("front_wheel_track"),
            "",
            "two steering joints need the steered track (front_wheel_track or steering_track_width) to combine their limits",
        ));
    };
    let (left, right) = if limits[0].3 > limits[1].3 {
        (&limits[0], &limits[1])
    } else {
        (&limits[1], &limits[0])
    };
    let radius =
        |inner: f64, outer: f64| (l / inner.tan() + 0.5 * t).max(l / outer.tan() - 0.5 * t);
    let r_left = radius(left.2, right.2);
    let r_right = radius(-right.1, -left.1);
    let r = r_left.max(r_right);
    if !(r.is_finite() && r > 0.0) {
        return Err(ImportError::new(
            u,
            &format!("joints `{}` / `{}` limits", left.0, right.0),
            &format!("R = {r:?}"),
            "the steering limits give no positive tightest radius",
        ));
    }
    Ok((
        Val::Num((l / r).atan()),
        format!(
            "{u}: joints `{}` / `{}` <limit> with {tsrc} (Ackermann: tightest centre radius {r:?} m)",
            left.0, right.0
        ),
        false,
    ))
}

/// The footprint in kinoplan's reference frame (the driven axle's midpoint `axle`, given in
/// the base frame), with its source.
pub(super) fn footprint(
    source: &FootprintSource,
    urdf: Option<&Urdf>,
    base: &str,
    axle: [f64; 2],
    notes: &mut Vec<String>,
) -> Result<(Footprint, String), ImportError> {
    let shift = |p: [f64; 2]| [p[0] - axle[0], p[1] - axle[1]];
    if urdf.is_none() {
        notes.push(format!(
            "no URDF: the base frame `{base}` is assumed to be at the driven axle's midpoint (kinoplan's reference point)"
        ));
    } else if axle != [0.0, 0.0] {
        notes.push(format!(
            "the driven axle's midpoint is at ({:?}, {:?}) in `{base}`: the footprint is moved there",
            axle[0], axle[1]
        ));
    }
    match source {
        FootprintSource::Nav2(text) => {
            let fp = crate::ros::parse_footprint(text)
                .map_err(|e| ImportError::new("--footprint", "footprint", text, &e.to_string()))?;
            match fp {
                Footprint::Polygon { vertices_m } => {
                    let v = vertices_m.into_iter().map(shift).collect();
                    let fp = Footprint::polygon(v).map_err(|e| {
                        ImportError::new("--footprint", "footprint", text, &e.to_string())
                    })?;
                    Ok((fp, format!("--footprint in `{base}`")))
                }
                circle => Ok((circle, format!("--footprint in `{base}`"))),
            }
        }
        FootprintSource::Radius(r) => {
            if axle != [0.0, 0.0] {
                let v = circle_points([0.0, 0.0], *r)
                    .into_iter()
                    .map(shift)
                    .collect();
                let fp = Footprint::polygon(v).map_err(|e| {
                    ImportError::new(
                        "--footprint-radius-m",
                        "radius",
                        &format!("{r:?}"),
                        &e.to_string(),
                    )
                })?;
                return Ok((
                    fp,
                    format!("--footprint-radius-m {r:?} about `{base}` (circumscribed 16-gon)"),
                ));
            }
            let fp = Footprint::circle(*r).map_err(|e| {
                ImportError::new(
                    "--footprint-radius-m",
                    "radius",
                    &format!("{r:?}"),
                    &e.to_string(),
                )
            })?;
            Ok((fp, format!("--footprint-radius-m {r:?}")))
        }
        FootprintSource::UrdfLink(link) => {
            let Some(u) = urdf else {
                return Err(ImportError::new(
                    "--footprint-from-urdf",
                    link,
                    "",
                    "needs --urdf",
                ));
            };
            let (points, circles) = u.footprint_points(base, link)?;
            let src = format!("{}: link `{link}` collision geometry", u.origin);
            if points.is_empty() && circles.len() == 1 {
                let (c, r) = circles[0];
                let c = shift(c);
                if c[0].abs() < 1e-12 && c[1].abs() < 1e-12 {
                    let fp = Footprint::circle(r).map_err(|e| {
                        ImportError::new(&u.origin, link, &format!("{r:?}"), &e.to_string())
                    })?;
                    return Ok((fp, src));
                }
            }
            let mut all: Vec<[f64; 2]> = points.into_iter().map(shift).collect();
            for (c, r) in circles {
                all.extend(circle_points(shift(c), r));
            }
            let hull = convex_hull(all);
            let fp = Footprint::polygon(hull).map_err(|e| {
                ImportError::new(&u.origin, &format!("link `{link}`"), "", &e.to_string())
            })?;
            Ok((fp, format!("{src}, convex hull of its projection")))
        }
    }
}

/// A 16-gon that contains the circle (its edges touch it).
fn circle_points(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let n = 16;
    let rr = r / (std::f64::consts::PI / n as f64).cos();
    (0..n)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            [c[0] + rr * a.cos(), c[1] + rr * a.sin()]
        })
        .collect()
}

/// The convex hull, counter-clockwise (Andrew's monotone chain).
fn convex_hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let chain = |points: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut h: Vec<[f64; 2]> = Vec::new();
        for q in points {
            while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
        h
    };
    let mut lower = chain(&mut p.iter().copied());
    let upper = chain(&mut p.iter().rev().copied());
    lower.extend(upper);
    lower
}
