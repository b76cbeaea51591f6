//! The rules of the steering controllers (bicycle, Ackermann, tricycle): a car section.

use super::platform::{Context, joint_groups, mean_of, velocity_limit};
use super::{AGREE_M, ControllerJoints, ControllerKind, ImportError, Sheet, Val, reconcile};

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
