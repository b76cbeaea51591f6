//! Assembling the trajectory: samples with their commands, and zero-order-hold commands.

use super::*;

pub(super) fn program_name(o: &ProfileOptions) -> &'static str {
    match (o.objective, o.jerk_weight > 0.0) {
        (Objective::MinTime, _) => "socp",
        (Objective::MaxSpeed, false) => "topp",
        (Objective::MaxSpeed, true) => "qp",
    }
}

pub(super) fn make_sample(
    robot: &Robot,
    t_s: f64,
    nd: &Node,
    motion: Motion,
    kappa: Option<f64>,
    v: f64,
    omega: f64,
) -> TrajectorySample {
    let mut s = TrajectorySample {
        t_s,
        pose: nd.pose,
        s_m: nd.s_m,
        motion,
        kappa_per_m: kappa,
        v_mps: v,
        omega_radps: omega,
        wheel_left_radps: None,
        wheel_right_radps: None,
        steer_rad: None,
        steer_rate_radps: None,
    };
    match &robot.platform {
        Platform::DiffDrive(d) => {
            let (wl, wr) = d.wheels_of_twist(v, omega);
            s.wheel_left_radps = Some(wl);
            s.wheel_right_radps = Some(wr);
        }
        Platform::Car(c) => {
            s.steer_rad = Some(steer_of(c, kappa.unwrap_or(0.0)));
        }
    }
    s
}

impl Trajectory {
    /// Zero-order-hold commands (DESIGN §5 `rollout` semantics: a row holds until the next
    /// row's `t_s`; the last row marks the end) that reproduce the path exactly under
    /// [`crate::robot::kinematics::rollout`] with exact integration. Between two samples the
    /// held twist is the interval mean: speed `(v_k + v_{k+1}) / 2` (speed is linear in time
    /// inside an interval) with the interval's curvature, or for a rotation the mean yaw rate
    /// `(omega_k + omega_{k+1}) / 2`. Cars get `steer_rad` of the sample.
    pub fn hold_commands(&self, robot: &Robot) -> Vec<TimedCommand> {
        let mut out = Vec::with_capacity(self.samples.len());
        for w in self.samples.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let v = 0.5 * (a.v_mps + b.v_mps);
            let command = match (&robot.platform, a.kappa_per_m) {
                (Platform::DiffDrive(d), Some(k)) => {
                    let (l, r) = d.wheels_of_twist(v, k * v);
                    Command::Wheels {
                        wheel_left_radps: l,
                        wheel_right_radps: r,
                    }
                }
                (Platform::DiffDrive(d), None) => {
                    let (l, r) = d.wheels_of_twist(0.0, 0.5 * (a.omega_radps + b.omega_radps));
                    Command::Wheels {
                        wheel_left_radps: l,
                        wheel_right_radps: r,
                    }
                }
                (Platform::Car(_), _) => Command::Steer {
                    v_mps: v,
                    steer_rad: a.steer_rad.unwrap_or(0.0),
                },
            };
            out.push(TimedCommand {
                t_s: a.t_s,
                command,
            });
        }
        if let Some(last) = self.samples.last() {
            let command = match &robot.platform {
                Platform::DiffDrive(_) => Command::Wheels {
                    wheel_left_radps: 0.0,
                    wheel_right_radps: 0.0,
                },
                Platform::Car(_) => Command::Steer {
                    v_mps: 0.0,
                    steer_rad: last.steer_rad.unwrap_or(0.0),
                },
            };
            out.push(TimedCommand {
                t_s: last.t_s,
                command,
            });
        }
        out
    }
}
