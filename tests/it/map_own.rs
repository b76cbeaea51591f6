//! The project's own maps and scenarios (maps/): they are exactly what the generator
//! produces, they load, and their geometry does what the scenario descriptions promise.

#[allow(dead_code)]
#[path = "../../examples/make_maps.rs"]
mod make_maps;

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

use kinoplan::Pose2;
use kinoplan::collision::{
    CollisionChecker, CollisionOptions, HitCause, MotionVerdict, PoseVerdict,
};
use kinoplan::map::{Cell, load_ros_map};
use kinoplan::motion::Primitive;
use kinoplan::scenario::{Scenario, load_scenario};

fn maps_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("maps")
}

fn load(name: &str) -> (Scenario, CollisionChecker) {
    let s = load_scenario(&maps_dir().join("scenarios").join(name)).expect("scenario loads");
    let cc = CollisionChecker::new(&s.world, &s.robot.footprint, CollisionOptions::default())
        .expect("checker");
    (s, cc)
}

#[test]
fn committed_maps_equal_the_generator_output() {
    let tmp = std::env::temp_dir().join(format!("kinoplan-make-maps-{}", std::process::id()));
    make_maps::write_all(&tmp).expect("generator runs");
    let mut compared = 0;
    for (name, _) in make_maps::maps() {
        for ext in ["yaml", "pgm"] {
            let f = format!("{name}.{ext}");
            let want = std::fs::read(tmp.join(&f)).expect("generated");
            let have = std::fs::read(maps_dir().join(&f)).expect("committed");
            assert!(want == have, "maps/{f} differs from the generator's output");
            compared += 1;
        }
    }
    for entry in std::fs::read_dir(tmp.join("scenarios")).expect("dir") {
        let p = entry.expect("entry").path();
        let f = p.file_name().expect("name");
        let have = std::fs::read(maps_dir().join("scenarios").join(f)).expect("committed scenario");
        assert!(
            std::fs::read(&p).expect("generated") == have,
            "{f:?} differs"
        );
        compared += 1;
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert_eq!(compared, 2 * 5 + 14);
}

#[test]
fn maps_have_the_documented_sizes() {
    for (name, w, h) in [
        ("parking-lot", 800, 600),
        ("narrow-street", 1000, 240),
        ("garage-corner", 480, 400),
        ("office-warehouse", 600, 400),
    ] {
        let (g, meta) = load_ros_map(&maps_dir().join(format!("{name}.yaml"))).expect("loads");
        assert_eq!((g.width(), g.height()), (w, h), "{name}");
        assert_eq!(meta.resolution_m, 0.05);
        let (occ, free, unknown) = g.counts();
        assert_eq!(unknown, 0, "{name}");
        assert!(
            occ > 1000 && free > occ,
            "{name}: {occ} occupied, {free} free"
        );
    }
}

#[test]
fn solvable_scenarios_have_free_start_and_goal() {
    for name in [
        "parking-lot-perpendicular.toml",
        "parking-lot-parallel.toml",
        "parking-lot-gap-too-short.toml",
        "narrow-street-three-point-turn.toml",
        "garage-corner-bay.toml",
        "office-closet-rotation.toml",
        "office-warehouse-aisle.toml",
        "office-turtlebot-room.toml",
        "office-amr-door-too-narrow.toml",
    ] {
        let (s, cc) = load(name);
        assert!(
            cc.is_pose_free(&s.start),
            "{name}: start {:?} collides",
            s.start
        );
        assert!(
            cc.is_pose_free(&s.goal),
            "{name}: goal {:?} collides",
            s.goal
        );
        assert!(s.planner.is_empty());
    }
}

#[test]
fn goal_in_wall_scenarios_have_colliding_goals() {
    for name in [
        "parking-lot-goal-in-car.toml",
        "office-turtlebot-goal-in-wall.toml",
    ] {
        let (s, cc) = load(name);
        assert!(cc.is_pose_free(&s.start), "{name}");
        assert!(
            matches!(
                cc.check_pose(&s.goal),
                PoseVerdict::Collision {
                    cause: HitCause::Obstacle,
                    ..
                }
            ),
            "{name}"
        );
    }
}

#[test]
fn closet_admits_the_amr_only_through_a_centred_in_place_rotation() {
    let (s, cc) = load("office-closet-rotation.toml");
    let centre = Pose2::new(s.goal.x, s.goal.y, -FRAC_PI_2);
    // Drive in from the corridor facing the closet, then turn sideways in place.
    let above = Pose2::new(s.goal.x, 10.0, -FRAC_PI_2);
    assert!(
        cc.check_motion(
            &above,
            &Primitive::Straight {
                length_m: 10.0 - s.goal.y
            }
        )
        .is_free()
    );
    let turn = Primitive::Rotate {
        angle_rad: FRAC_PI_2,
    };
    assert!(cc.check_motion(&centre, &turn).is_free());
    assert!((turn.end_pose(&centre).theta - s.goal.theta).abs() < 1e-12);
    // A full turn fits too, but 2.5 cm off-centre the corners sweep into the wall, although
    // the pose itself and the goal heading there are free.
    assert!(
        cc.check_motion(
            &centre,
            &Primitive::Rotate {
                angle_rad: 2.0 * PI
            }
        )
        .is_free()
    );
    let off = Pose2::new(centre.x + 0.025, centre.y, -FRAC_PI_2);
    assert!(cc.is_pose_free(&off));
    assert!(cc.is_pose_free(&turn.end_pose(&off)));
    assert!(!cc.check_motion(&off, &turn).is_free());
    // The goal heading cannot be reached by driving: sideways the AMR is wider than the door.
    let sideways_in_door = Pose2::new(s.goal.x, 8.9, 0.0);
    assert!(!cc.is_pose_free(&sideways_in_door));
}

#[test]
fn street_is_narrower_than_a_u_turn() {
    let (s, cc) = load("narrow-street-three-point-turn.toml");
    let r_min = s.robot.min_turn_radius_m();
    let grid = s.world.grid().expect("grid");
    let free_rows = (0..grid.height())
        .filter(|&row| grid.cell(500, row) == Some(Cell::Free))
        .count();
    let width_m = free_rows as f64 * grid.resolution_m();
    assert!(
        (width_m - 7.5).abs() < 1e-9 && width_m < 2.0 * r_min,
        "{width_m} vs {r_min}"
    );
    // A forward U-turn at full lock from the start hits a kerb, to either side.
    for sign in [1.0, -1.0] {
        let u_turn = Primitive::Arc {
            curvature_per_m: sign / r_min,
            length_m: PI * r_min,
        };
        assert!(matches!(
            cc.check_motion(&s.start, &u_turn),
            MotionVerdict::Hit { .. }
        ));
    }
}

#[test]
fn short_gap_and_narrow_door_are_what_they_claim() {
    let (s, _) = load("parking-lot-gap-too-short.toml");
    let grid = s.world.grid().expect("grid");
    let row = grid.world_to_cell([0.0, s.goal.y]).1 as usize;
    let col0 = grid.world_to_cell([s.goal.x, 0.0]).0 as usize;
    let run = |dir: i64| {
        let mut n = 0;
        let mut c = col0 as i64;
        while grid.cell(c as usize, row) == Some(Cell::Free) {
            n += 1;
            c += dir;
        }
        n
    };
    let gap_m = (run(1) + run(-1) - 1) as f64 * grid.resolution_m();
    assert!((gap_m - 4.9).abs() < 1e-9, "gap {gap_m}");
    let (s, _) = load("office-amr-door-too-narrow.toml");
    let grid = s.world.grid().expect("grid");
    let door_row = grid.world_to_cell([0.0, 11.075]).1 as usize;
    let door = (0..80)
        .filter(|&c| grid.cell(c, door_row) == Some(Cell::Free))
        .count();
    let door_m = door as f64 * grid.resolution_m();
    let amr_width = s.robot.footprint.bounds_m();
    assert!((door_m - 0.5).abs() < 1e-9);
    assert!(door_m < amr_width[3] - amr_width[1]);
}
