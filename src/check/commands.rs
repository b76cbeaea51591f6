//! The trajectory's commands against the path and the platform limits.

use crate::motion::StepReading as Step;
use crate::profile::Trajectory;
use crate::robot::Platform;

use super::context::Context;
use super::report::ViolationKind;

impl Context<'_> {
    pub(super) fn commands(&mut self, trajectory: &Trajectory) {
        let o = *self.o;
        let platform = self.robot.platform;
        let samples = &trajectory.samples;
        let tol = o.limit_tolerance;
        for (j, smp) in samples.iter().enumerate() {
            let v = smp.v_mps;
            // Speed at the sample.
            let (limit, key) = match platform {
                Platform::DiffDrive(d) => {
                    if v >= 0.0 {
                        (d.max_speed_mps(), "max_speed_mps")
                    } else {
                        (d.max_reverse_speed_mps(), "max_reverse_speed_mps")
                    }
                }
                Platform::Car(c) => {
                    if v >= 0.0 {
                        (c.max_speed_mps, "max_speed_mps")
                    } else {
                        (c.reverse_speed_limit_mps(), "max_reverse_speed_mps")
                    }
                }
            };
            if v != 0.0 {
                if limit > 0.0 {
                    self.speed_margin(v.abs(), limit);
                }
                if v.abs() > limit * (1.0 + tol) + 1e-12 {
                    self.push_sample(
                        ViolationKind::SpeedExceeded,
                        j,
                        v.abs(),
                        limit,
                        "m/s",
                        format!(
                            "the commanded speed at sample {j} is {:.5} m/s, above {key} {limit} m/s",
                            v.abs()
                        ),
                    );
                }
            }
            let adjacent = self.adjacent(j);
            // Durations of the adjacent steps, in the order of `adjacent`.
            let adjacent_dt: Vec<f64> = [
                j.checked_sub(1).map(|i| smp.t_s - samples[i].t_s),
                samples.get(j + 1).map(|b| b.t_s - smp.t_s),
            ]
            .into_iter()
            .flatten()
            .take(adjacent.len())
            .collect();
            match platform {
                Platform::DiffDrive(d) => {
                    let (Some(wl), Some(wr)) = (smp.wheel_left_radps, smp.wheel_right_radps) else {
                        continue;
                    };
                    let w = wl.abs().max(wr.abs());
                    self.wheel_margin(d.max_wheel_speed_radps - w);
                    if w > d.max_wheel_speed_radps * (1.0 + tol) + 1e-12 {
                        self.push_sample(
                            ViolationKind::WheelSpeedExceeded,
                            j,
                            w,
                            d.max_wheel_speed_radps,
                            "rad/s",
                            format!(
                                "the wheel commands at sample {j} are {wl:.4} / {wr:.4} rad/s (left / right), above max_wheel_speed_radps {}",
                                d.max_wheel_speed_radps
                            ),
                        );
                    }
                    let (vc, wc) = d.twist_of_wheels(wl, wr);
                    let scale = vc.abs() + wc.abs() * 0.5 * d.track_width_m;
                    if scale <= 1e-9 {
                        continue;
                    }
                    // The wheel commands must drive one of the adjacent motions.
                    // A still step (a heading change within heading_noise_rad, a tiny rotation
                    // sampled finely) fits commands that turn the robot by at most twice that
                    // over the step (a ramp from rest peaks at twice its mean).
                    let fits = adjacent
                        .iter()
                        .zip(&adjacent_dt)
                        .any(|(st, &dt)| match *st {
                            Step::Still => {
                                vc.abs() * dt <= 2.0 * o.position_tolerance_m
                                    && wc.abs() * dt <= 2.0 * o.heading_noise_rad * (1.0 + tol)
                            }
                            Step::Rotate { angle_rad } => {
                                vc.abs() <= o.command_tolerance * scale + 1e-9
                                    && wc * angle_rad >= 0.0
                            }
                            Step::Drive {
                                sigma, kappa_per_m, ..
                            } => {
                                vc * sigma >= -1e-9
                                    && (wc - kappa_per_m * vc).abs() * 0.5 * d.track_width_m
                                        <= o.command_tolerance * scale + 1e-9
                            }
                        });
                    if !fits {
                        let want = adjacent
                            .iter()
                            .map(|st| match *st {
                                Step::Drive { kappa_per_m, .. } => {
                                    format!("yaw rate {:.4} rad/s", kappa_per_m * vc)
                                }
                                Step::Rotate { angle_rad } => {
                                    format!("a rotation of sign {}", angle_rad.signum())
                                }
                                Step::Still => format!(
                                    "no motion (a heading change within heading_noise_rad = {} rad)",
                                    o.heading_noise_rad
                                ),
                            })
                            .fold(Vec::<String>::new(), |mut v, w| {
                                if !v.contains(&w) {
                                    v.push(w);
                                }
                                v
                            })
                            .join(" or ");
                        self.push_sample(
                            ViolationKind::CommandMismatch,
                            j,
                            wc,
                            vc,
                            "rad/s",
                            format!(
                                "the wheel commands at sample {j} ({wl:.4} / {wr:.4} rad/s left / right) give v = {vc:.4} m/s, yaw rate {wc:.4} rad/s, but the path needs {want}"
                            ),
                        );
                    }
                }
                Platform::Car(c) => {
                    let Some(steer) = smp.steer_rad else {
                        continue;
                    };
                    if steer.abs() > c.max_steer_rad * (1.0 + tol) + 1e-12 {
                        self.push_sample(
                            ViolationKind::CurvatureExceeded,
                            j,
                            steer.abs(),
                            c.max_steer_rad,
                            "rad",
                            format!(
                                "the steering command at sample {j} is {steer:.4} rad, beyond max_steer_rad {}",
                                c.max_steer_rad
                            ),
                        );
                    }
                    if let (Some(r), Some(lim)) = (smp.steer_rate_radps, c.max_steer_rate_radps)
                        && r.abs() > lim * (1.0 + tol) + 1e-12
                    {
                        self.push_sample(
                                ViolationKind::SteerRateExceeded,
                                j,
                                r.abs(),
                                lim,
                                "rad/s",
                                format!(
                                    "the steering rate at sample {j} is {r:.4} rad/s, above max_steer_rate_radps {lim}"
                                ),
                            );
                    }
                    let drives: Vec<f64> = adjacent
                        .iter()
                        .filter_map(|st| match *st {
                            Step::Drive { kappa_per_m, .. } => Some(kappa_per_m),
                            _ => None,
                        })
                        .collect();
                    if drives.is_empty() {
                        continue;
                    }
                    let kc = c.curvature_of_steer(steer);
                    let fits = drives.iter().any(|&k| {
                        (c.steer_of_curvature(k) - steer).abs()
                            <= o.command_tolerance * c.max_steer_rad + 1e-9
                    });
                    if !fits {
                        self.push_sample(
                            ViolationKind::CommandMismatch,
                            j,
                            kc,
                            drives[0],
                            "1/m",
                            format!(
                                "the steering command at sample {j} ({steer:.4} rad) drives curvature {kc:.5} 1/m, but the path has {}",
                                drives
                                    .iter()
                                    .map(|k| format!("{k:.5} 1/m"))
                                    .collect::<Vec<_>>()
                                    .join(" or ")
                            ),
                        );
                    }
                }
            }
        }
        // Speeds must carry the robot along the path in the time given.
        for (i, w) in samples.windows(2).enumerate() {
            let Some(Step::Drive {
                sigma, length_m, ..
            }) = self.steps.get(i).copied()
            else {
                continue;
            };
            let dt = w[1].t_s - w[0].t_s;
            if dt <= 0.0 {
                continue;
            }
            let mean = 0.5 * (w[0].v_mps + w[1].v_mps);
            let need = sigma * length_m / dt;
            if (mean - need).abs() > o.command_tolerance * need.abs().max(mean.abs()) + 1e-9 {
                self.push_sample(
                    ViolationKind::CommandMismatch,
                    i,
                    mean,
                    need,
                    "m/s",
                    format!(
                        "the speeds at samples {i} and {} ({:.4}, {:.4} m/s) do not cover the {length_m:.4} m between them in {dt:.4} s (mean {need:.4} m/s needed)",
                        i + 1,
                        w[0].v_mps,
                        w[1].v_mps
                    ),
                );
            }
        }
    }

    pub(super) fn push_sample(
        &mut self,
        kind: ViolationKind,
        j: usize,
        value: f64,
        limit: f64,
        unit: &'static str,
        message: String,
    ) {
        let s = self.s[j.min(self.s.len() - 1)];
        let pose = self.poses.get(j).map(|p| p.pose);
        self.out.push(kind, j, s, value, limit, unit, pose, message);
    }
}
