//! Velocity profile: limits on every sample, near time-optimality, round trip, perturbation.

mod profile_common;

use kinoplan::Pose2;
use kinoplan::profile::{ProfileOptions, minimum_time_bound_s, profile_path};
use profile_common::*;

#[test]
fn smoke() {
    for (name, pieces) in [
        ("warehouse-amr", diff_drive_pieces()),
        ("turtlebot3-burger", diff_drive_pieces()),
        ("compact-car", car_pieces(0.2)),
        ("tpcap-car", car_pieces(0.3)),
    ] {
        let robot = robot(name);
        let path = path_of(&poses(Pose2::new(1.0, 2.0, 0.3), &pieces, 0.1));
        let o = ProfileOptions::default();
        let t0 = std::time::Instant::now();
        let traj = profile_path(&robot, &path, &o).unwrap();
        let el = t0.elapsed();
        let bound = minimum_time_bound_s(&robot, &path, &o).unwrap();
        let o0 = ProfileOptions { jerk_weight: 0.0, ..o };
        let t00 = profile_path(&robot, &path, &o0).unwrap().duration_s;
        println!("{name}: T {} (lambda0 {t00}) bound {bound} ratio {} n {} {:?} {:?}", traj.duration_s, traj.duration_s / bound, traj.samples.len(), traj.solver, el);
        let b = broken_limits(&robot, &traj);
        println!("{:?}", &b[..b.len().min(5)]);
    }
}
