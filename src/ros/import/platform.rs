//! The rules that turn one controller's parameters (and the URDF) into a robot section.

use super::params::Node;
use super::urdf::Urdf;
use super::{AGREE_M, ControllerJoints, ImportError, Prefer, Sheet, Val, reconcile};
use nalgebra::Vector3;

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
    pub(super) fn num(&self, keys: &[&str]) -> Result<Option<(f64, String)>, ImportError> {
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
    pub(super) fn names(&self, keys: &[&str]) -> Result<Vec<String>, ImportError> {
        for k in keys {
            if let Some(v) = self.node.strings(k, self.origin)? {
                return Ok(v);
            }
        }
        Ok(Vec::new())
    }

    pub(super) fn src_joint(&self, joint: &str, what: &str) -> String {
        let u = self.urdf.map(|u| u.origin.as_str()).unwrap_or("");
        format!("{u}: joint `{joint}` {what}")
    }
}

/// A joint's position in the base frame.
pub(super) type Position = Vector3<f64>;

/// The positions in the base frame of two groups of joints the controller names (`a_key`
/// names the first group in the error when either is empty).
pub(super) fn joint_groups(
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
pub(super) fn mean_of(points: &[Vector3<f64>], coord: fn(&Vector3<f64>) -> f64) -> f64 {
    points.iter().map(coord).sum::<f64>() / points.len() as f64
}

/// The smallest velocity limit of `joints` in the URDF, when every one has one.
pub(super) fn velocity_limit(
    ctx: &Context,
    joints: &[String],
) -> Result<Option<(f64, String)>, ImportError> {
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
