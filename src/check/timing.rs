//! Timing checks from poses and times alone (see the module docs of [`super`]).

use crate::motion::StepReading as Step;
use crate::robot::Platform;

use super::context::Context;
use super::report::{ViolationKind, max_opt, min_opt};

/// The mean rates of the motions: signed speed, and the wheel speeds of a differential drive.
struct Rates {
    speed: Vec<f64>,
    wheels: Vec<Option<(f64, f64)>>,
}

impl Context<'_> {
    pub(super) fn t(&self, i: usize) -> f64 {
        self.poses[i].t_s.unwrap_or(0.0)
    }

    /// Checks the speed `value` (>= 0) against `limit` at motion `i`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn limit_check(
        &mut self,
        kind: ViolationKind,
        i: usize,
        value: f64,
        limit: f64,
        unit: &'static str,
        key: &str,
        what: &str,
    ) {
        if value > limit * (1.0 + self.o.limit_tolerance) + 1e-12 {
            self.out.push(
                kind,
                i,
                self.s[i],
                value,
                limit,
                unit,
                Some(self.pose(i)),
                format!(
                    "{what} between poses {i} and {} is {value:.5} {unit}, above {key} {limit} {unit}",
                    i + 1
                ),
            );
        }
    }

    /// The timing checks: time steps, mean rates, accelerations, the car's steering rate.
    pub(super) fn timing(&mut self) {
        let (dt, ok) = self.time_steps();
        let rates = self.rates(&dt, &ok);
        self.accelerations(&dt, &ok, &rates);
        self.steer_rate();
    }

    /// The time step of every motion, and whether it can be timed (a violation where time
    /// does not increase).
    fn time_steps(&mut self) -> (Vec<f64>, Vec<bool>) {
        let n = self.steps.len();
        let mut dt = vec![0.0; n];
        let mut ok = vec![false; n];
        for i in 0..n {
            dt[i] = self.t(i + 1) - self.t(i);
            let moving = self.steps[i] != Step::Still;
            if dt[i] < 0.0 || (dt[i] == 0.0 && moving) {
                self.out.push(
                    ViolationKind::TimeNotIncreasing,
                    i,
                    self.s[i],
                    dt[i],
                    0.0,
                    "s",
                    Some(self.pose(i + 1)),
                    format!(
                        "time goes from {} s at pose {i} to {} s at pose {}{}",
                        self.t(i),
                        self.t(i + 1),
                        i + 1,
                        if moving { " while the robot moves" } else { "" }
                    ),
                );
            } else {
                ok[i] = dt[i] > 0.0;
            }
        }
        (dt, ok)
    }

    /// The mean rates of every timed motion, checked against the speed, wheel, yaw-rate and
    /// lateral-acceleration limits.
    fn rates(&mut self, dt: &[f64], ok: &[bool]) -> Rates {
        let n = self.steps.len();
        let platform = self.robot.platform;
        let mut rates = Rates {
            speed: vec![0.0; n],
            wheels: vec![None; n],
        };
        for i in 0..n {
            if !ok[i] {
                continue;
            }
            match self.steps[i] {
                Step::Still => {}
                Step::Rotate { angle_rad } => {
                    let omega = angle_rad / dt[i];
                    if let Platform::DiffDrive(d) = platform {
                        let (wl, wr) = d.wheels_of_twist(0.0, omega);
                        rates.wheels[i] = Some((wl, wr));
                        let w = wl.abs().max(wr.abs());
                        self.wheel_margin(d.max_wheel_speed_radps - w);
                        self.limit_check(
                            ViolationKind::WheelSpeedExceeded,
                            i,
                            w,
                            d.max_wheel_speed_radps,
                            "rad/s",
                            "max_wheel_speed_radps",
                            "the mean wheel speed of the rotation",
                        );
                        if let Some(y) = d.limits.max_yaw_rate_radps {
                            self.limit_check(
                                ViolationKind::YawRateExceeded,
                                i,
                                omega.abs(),
                                y,
                                "rad/s",
                                "max_yaw_rate_radps",
                                "the mean yaw rate",
                            );
                        }
                    }
                }
                Step::Drive {
                    sigma,
                    length_m,
                    kappa_per_m,
                    ..
                } => {
                    let v = sigma * length_m / dt[i];
                    rates.speed[i] = v;
                    let (limit, key) = match platform {
                        Platform::DiffDrive(d) => {
                            if sigma > 0.0 {
                                (d.max_speed_mps(), "max_speed_mps")
                            } else {
                                (d.max_reverse_speed_mps(), "max_reverse_speed_mps")
                            }
                        }
                        Platform::Car(c) => {
                            if sigma > 0.0 {
                                (c.max_speed_mps, "max_speed_mps")
                            } else {
                                (c.reverse_speed_limit_mps(), "max_reverse_speed_mps")
                            }
                        }
                    };
                    if limit > 0.0 {
                        self.speed_margin(v.abs(), limit);
                        self.limit_check(
                            ViolationKind::SpeedExceeded,
                            i,
                            v.abs(),
                            limit,
                            "m/s",
                            key,
                            "the mean speed",
                        );
                    }
                    let lat = kappa_per_m.abs() * v * v;
                    match platform {
                        Platform::Car(c) => {
                            self.limit_check(
                                ViolationKind::LateralAccelExceeded,
                                i,
                                lat,
                                c.max_lateral_accel_mps2,
                                "m/s^2",
                                "max_lateral_accel_mps2",
                                "the lateral acceleration at the mean speed",
                            );
                        }
                        Platform::DiffDrive(d) => {
                            let (wl, wr) = d.wheels_of_twist(v, kappa_per_m * v);
                            rates.wheels[i] = Some((wl, wr));
                            let w = wl.abs().max(wr.abs());
                            self.wheel_margin(d.max_wheel_speed_radps - w);
                            self.limit_check(
                                ViolationKind::WheelSpeedExceeded,
                                i,
                                w,
                                d.max_wheel_speed_radps,
                                "rad/s",
                                "max_wheel_speed_radps",
                                "the mean speed of the outer wheel",
                            );
                            if let Some(y) = d.limits.max_yaw_rate_radps {
                                self.limit_check(
                                    ViolationKind::YawRateExceeded,
                                    i,
                                    (kappa_per_m * v).abs(),
                                    y,
                                    "rad/s",
                                    "max_yaw_rate_radps",
                                    "the mean yaw rate",
                                );
                            }
                            if let Some(a) = d.limits.max_lateral_accel_mps2 {
                                self.limit_check(
                                    ViolationKind::LateralAccelExceeded,
                                    i,
                                    lat,
                                    a,
                                    "m/s^2",
                                    "max_lateral_accel_mps2",
                                    "the lateral acceleration at the mean speed",
                                );
                            }
                        }
                    }
                }
            }
        }
        rates
    }

    /// Accelerations from rest, to rest and between adjacent motions of one mode (speed and
    /// wheel speeds).
    fn accelerations(&mut self, dt: &[f64], ok: &[bool], rates: &Rates) {
        let n = self.steps.len();
        let platform = self.robot.platform;
        let (speed, wheels) = (&rates.speed, &rates.wheels);
        let (acc, dec) = match platform {
            Platform::Car(c) => (Some(c.max_accel_mps2), Some(c.max_decel_mps2)),
            Platform::DiffDrive(d) => (d.limits.max_accel_mps2, d.limits.max_decel_mps2),
        };
        let wheel_acc = match platform {
            Platform::DiffDrive(d) => Some(d.max_wheel_accel_radps2),
            Platform::Car(_) => None,
        };
        let rest = self.rest_points();
        for i in 0..n {
            if !ok[i] || self.steps[i] == Step::Still {
                continue;
            }
            let m = speed[i].abs();
            // From or to rest within one step.
            let need = 2.0 * m / dt[i];
            if rest[i]
                && let Some(a) = acc
            {
                self.limit_check(
                    ViolationKind::AccelExceeded,
                    i,
                    need,
                    a,
                    "m/s^2",
                    "max_accel_mps2",
                    "the acceleration from rest needed",
                );
            }
            if rest[i + 1]
                && let Some(d) = dec
            {
                self.limit_check(
                    ViolationKind::AccelExceeded,
                    i,
                    need,
                    d,
                    "m/s^2",
                    "max_decel_mps2",
                    "the deceleration to rest needed",
                );
            }
            if let (Some(alpha), Some((wl, wr))) = (wheel_acc, wheels[i]) {
                let w = wl.abs().max(wr.abs());
                let need_w = 2.0 * w / dt[i];
                if rest[i] || rest[i + 1] {
                    self.limit_check(
                        ViolationKind::WheelAccelExceeded,
                        i,
                        need_w,
                        alpha,
                        "rad/s^2",
                        "max_wheel_accel_radps2",
                        "the wheel acceleration to or from rest needed",
                    );
                }
            }
            // Across to the next step (same mode, no rest between).
            if i + 1 < n && ok[i + 1] && !rest[i + 1] {
                let mid = 0.5 * (dt[i] + dt[i + 1]);
                let dm = speed[i + 1].abs() - m;
                let a = dm / mid;
                if a > 0.0 {
                    if let Some(lim) = acc {
                        self.limit_check(
                            ViolationKind::AccelExceeded,
                            i,
                            a,
                            lim,
                            "m/s^2",
                            "max_accel_mps2",
                            "the acceleration",
                        );
                    }
                } else if let Some(lim) = dec {
                    self.limit_check(
                        ViolationKind::AccelExceeded,
                        i,
                        -a,
                        lim,
                        "m/s^2",
                        "max_decel_mps2",
                        "the deceleration",
                    );
                }
                let same_curvature = match (self.steps[i], self.steps[i + 1]) {
                    (
                        Step::Drive {
                            kappa_per_m: k0, ..
                        },
                        Step::Drive {
                            kappa_per_m: k1, ..
                        },
                    ) => (k0 - k1).abs() <= 1e-9 + 1e-6 * k0.abs().max(k1.abs()),
                    (Step::Rotate { .. }, Step::Rotate { .. }) => true,
                    _ => false,
                };
                if let (Some(alpha), Some((l0, r0)), Some((l1, r1)), true) =
                    (wheel_acc, wheels[i], wheels[i + 1], same_curvature)
                {
                    let aw = (l1 - l0).abs().max((r1 - r0).abs()) / mid;
                    self.limit_check(
                        ViolationKind::WheelAccelExceeded,
                        i,
                        aw,
                        alpha,
                        "rad/s^2",
                        "max_wheel_accel_radps2",
                        "the wheel acceleration",
                    );
                }
            }
        }
    }

    /// Whether the robot is at rest at each pose: the ends of the path
    /// ([`super::CheckOptions::rest_at_ends`]), gear changes, the pivots of rotations in place
    /// and motionless intervals.
    fn rest_points(&self) -> Vec<bool> {
        let n = self.steps.len();
        let o = *self.o;
        let mode = |st: &Step| -> i8 {
            match *st {
                Step::Still => 0,
                Step::Rotate { angle_rad } => {
                    if angle_rad > 0.0 {
                        2
                    } else {
                        -2
                    }
                }
                Step::Drive { sigma, .. } => {
                    if sigma > 0.0 {
                        1
                    } else {
                        -1
                    }
                }
            }
        };
        // rest[j]: the robot is at rest at pose j.
        let mut rest = vec![false; n + 1];
        for (j, r) in rest.iter_mut().enumerate() {
            let before = if j > 0 {
                Some(&self.steps[j - 1])
            } else {
                None
            };
            let after = self.steps.get(j);
            *r = match (before, after) {
                (None, _) | (_, None) => o.rest_at_ends,
                (Some(b), Some(a)) => mode(b) != mode(a) || mode(a) == 0,
            };
        }
        rest
    }

    /// The car's steering rate between consecutive translations.
    fn steer_rate(&mut self) {
        let platform = self.robot.platform;
        let o = *self.o;
        if let Platform::Car(c) = platform
            && let Some(rate) = c.max_steer_rate_radps
        {
            let drives: Vec<(usize, f64)> = self
                .steps
                .iter()
                .enumerate()
                .filter_map(|(i, st)| match *st {
                    Step::Drive { kappa_per_m, .. } => Some((i, c.steer_of_curvature(kappa_per_m))),
                    _ => None,
                })
                .collect();
            for w in drives.windows(2) {
                let ((i, d0), (j, d1)) = (w[0], w[1]);
                let span = self.t(j) - self.t(i);
                let dd = (d1 - d0).abs();
                if dd <= o.heading_noise_rad {
                    continue;
                }
                if span <= 0.0 {
                    continue; // reported as time_not_increasing
                }
                self.limit_check(
                    ViolationKind::SteerRateExceeded,
                    i,
                    dd / span,
                    rate,
                    "rad/s",
                    "max_steer_rate_radps",
                    &format!(
                        "the steering rate ({:.4} rad to {:.4} rad in {span:.4} s)",
                        d0, d1
                    ),
                );
            }
        }
    }

    pub(super) fn speed_margin(&mut self, v: f64, limit: f64) {
        self.margins.speed_margin_mps = min_opt(self.margins.speed_margin_mps, limit - v);
        self.margins.max_speed_fraction = max_opt(self.margins.max_speed_fraction, v / limit);
    }

    pub(super) fn wheel_margin(&mut self, margin: f64) {
        self.margins.wheel_speed_margin_radps =
            min_opt(self.margins.wheel_speed_margin_radps, margin);
    }

    /// Curvatures of the motions arriving at and leaving pose `j`, and their rotation signs.
    pub(super) fn adjacent(&self, j: usize) -> Vec<Step> {
        let mut v = Vec::with_capacity(2);
        if j > 0 {
            v.push(self.steps[j - 1]);
        }
        if let Some(s) = self.steps.get(j) {
            v.push(*s);
        }
        v
    }
}
