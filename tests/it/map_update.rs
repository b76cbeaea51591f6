//! Local map updates: after random region updates the collision checker answers exactly as one
//! built from scratch on the updated world (bit-equal distance field, same parts, equal pose,
//! clearance and swept-motion verdicts), on a synthetic map, on a shipped map (maps/), with
//! polygons and unknown cells; a planner replans after an update exactly as a fresh planner
//! does; an update that blocks a doorway makes the old path fail the checker.

use std::f64::consts::PI;
use std::path::Path;

use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::synthetic::{SplitMix64, structured_map};
use kinoplan::map::{Cell, CellRegion, OccupancyGrid, PolygonObstacle, World, load_ros_map};
use kinoplan::motion::Primitive;
use kinoplan::planner::{Plan, PlanError, Planner, PlannerConfig};
use kinoplan::problem::Budget;
use kinoplan::problem::GoalTolerance;
use kinoplan::robot::{Robot, load_robot};
use kinoplan::{Footprint, Pose2};

fn robot(name: &str) -> Robot {
    load_robot(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("maps/robots")
            .join(name),
    )
    .expect("robot loads")
}

fn checker(world: &World, fp: &Footprint) -> CollisionChecker {
    CollisionChecker::new(world, fp, CollisionOptions::default()).expect("checker builds")
}

fn random_region(rng: &mut SplitMix64, grid: &OccupancyGrid, max_side: usize) -> CellRegion {
    let w = 1 + (rng.next_u64() as usize) % max_side;
    let h = 1 + (rng.next_u64() as usize) % max_side;
    let w = w.min(grid.width());
    let h = h.min(grid.height());
    let c0 = (rng.next_u64() as usize) % (grid.width() - w + 1);
    let r0 = (rng.next_u64() as usize) % (grid.height() - h + 1);
    CellRegion::new(c0, r0, w, h)
}

/// Region contents: all occupied, all free, all unknown, or a random mix.
fn random_cells(rng: &mut SplitMix64, n: usize, round: usize) -> Vec<Cell> {
    (0..n)
        .map(|_| match round % 4 {
            0 => Cell::Occupied,
            1 => Cell::Free,
            2 => Cell::Unknown,
            _ => match rng.next_u64() % 3 {
                0 => Cell::Occupied,
                1 => Cell::Free,
                _ => Cell::Unknown,
            },
        })
        .collect()
}

fn random_primitive(rng: &mut SplitMix64) -> Primitive {
    let sign = if rng.next_u64().is_multiple_of(4) {
        -1.0
    } else {
        1.0
    };
    match rng.next_u64() % 10 {
        0..=3 => Primitive::Straight {
            length_m: sign * rng.range(0.1, 2.0),
        },
        4..=8 => Primitive::Arc {
            curvature_per_m: rng.range(-1.5, 1.5),
            length_m: sign * rng.range(0.1, 2.0),
        },
        _ => Primitive::Rotate {
            angle_rad: rng.range(-PI, PI),
        },
    }
}

/// Counts of checked (poses, motions) with equal answers; panics on the first difference.
fn assert_same_answers(
    updated: &CollisionChecker,
    fresh: &CollisionChecker,
    bounds: [f64; 4],
    rng: &mut SplitMix64,
    poses: usize,
    what: &str,
) -> (usize, usize) {
    assert!(
        updated.has_same_state_as(fresh),
        "{what}: internal state differs from a rebuild"
    );
    let a = updated.distance_field_m();
    let b = fresh.distance_field_m();
    assert_eq!(a.len(), b.len());
    let differing = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.to_bits() != y.to_bits())
        .count();
    assert_eq!(differing, 0, "{what}: distance field cells differ");
    let mut free = 0;
    for i in 0..poses {
        let p = Pose2::new(
            rng.range(bounds[0] - 0.3, bounds[2] + 0.3),
            rng.range(bounds[1] - 0.3, bounds[3] + 0.3),
            rng.range(-PI, PI),
        );
        let f = updated.is_pose_free(&p);
        assert_eq!(f, fresh.is_pose_free(&p), "{what}: is_pose_free at {p:?}");
        assert_eq!(f, fresh.is_pose_free_exact(&p), "{what}: exact at {p:?}");
        free += usize::from(f);
        assert_eq!(
            updated.check_pose(&p),
            fresh.check_pose(&p),
            "{what}: check_pose at {p:?}"
        );
        if i % 8 == 0 {
            let (c1, c2) = (updated.clearance_m(&p), fresh.clearance_m(&p));
            assert_eq!(c1.to_bits(), c2.to_bits(), "{what}: clearance at {p:?}");
        }
        let m = random_primitive(rng);
        assert_eq!(
            updated.check_motion(&p, &m),
            fresh.check_motion(&p, &m),
            "{what}: check_motion {m:?} from {p:?}"
        );
        let q = [p.x, p.y];
        assert_eq!(
            updated.obstacle_distance_lower_bound_m(q).to_bits(),
            fresh.obstacle_distance_lower_bound_m(q).to_bits()
        );
    }
    (free, poses)
}

fn run_rounds(world: World, fp: &Footprint, rounds: usize, max_side: usize, seed: u64, what: &str) {
    let mut rng = SplitMix64::new(seed);
    let mut world = world;
    let mut updated = checker(&world, fp);
    let bounds = world.bounds_m();
    let mut free_total = 0;
    let mut checked = 0;
    let mut rows_recomputed = 0;
    for round in 0..rounds {
        let grid = world.grid().expect("grid world");
        let region = random_region(&mut rng, grid, max_side);
        let cells = random_cells(&mut rng, region.cell_count(), round);
        world.set_cells(region, &cells).expect("region inside");
        let stats = updated.update_cells(&world, region).expect("update");
        rows_recomputed += stats.field_rows_recomputed;
        let fresh = checker(&world, fp);
        let (f, n) = assert_same_answers(
            &updated,
            &fresh,
            bounds,
            &mut rng,
            400,
            &format!("{what} round {round} ({region})"),
        );
        free_total += f;
        checked += n;
    }
    // The pose sample must exercise both answers, and the updates must have done work.
    assert!(
        free_total > checked / 50 && free_total < checked * 49 / 50,
        "{what}: {free_total} of {checked} poses free"
    );
    assert!(rows_recomputed > 0, "{what}: no field row recomputed");
}

#[test]
fn synthetic_map_updates_equal_a_rebuild() {
    let fp = robot("warehouse-amr.toml").footprint;
    run_rounds(
        World::from_grid(structured_map(3)),
        &fp,
        12,
        60,
        11,
        "structured",
    );
}

#[test]
fn synthetic_map_with_polygons_and_allowed_unknown_equals_a_rebuild() {
    let fp = robot("compact-car.toml").footprint;
    let poly = PolygonObstacle::new(
        vec![[4.0, 4.0], [9.0, 5.0], [7.0, 8.0], [6.5, 6.0]],
        "<test>",
        "polygon",
    )
    .expect("polygon");
    let world = World::from_grid(structured_map(5))
        .with_polygon(poly)
        .with_allow_unknown(true);
    run_rounds(world, &fp, 8, 80, 12, "structured + polygon");
}

#[test]
fn polygon_world_gains_and_loses_its_only_grid_cells() {
    // A grid with no blocked cells and a polygon: the checker has no cells-only field until
    // an update blocks cells, and loses it again when they are cleared.
    let fp = robot("turtlebot3-burger.toml").footprint;
    let grid = OccupancyGrid::new(100, 80, 0.05, [10.0, -3.0], Cell::Free).expect("grid");
    let poly = PolygonObstacle::new(
        vec![[12.0, -2.0], [13.0, -2.0], [13.0, -1.0]],
        "<test>",
        "polygon",
    )
    .expect("polygon");
    let mut world = World::from_grid(grid).with_polygon(poly);
    let mut c = checker(&world, &fp);
    let bounds = world.bounds_m();
    let mut rng = SplitMix64::new(5);
    let region = CellRegion::new(60, 40, 8, 5);
    for cell in [Cell::Occupied, Cell::Unknown, Cell::Free] {
        world
            .set_cells(region, &vec![cell; region.cell_count()])
            .expect("inside");
        c.update_cells(&world, region).expect("update");
        let fresh = checker(&world, &fp);
        assert_same_answers(&c, &fresh, bounds, &mut rng, 1500, &format!("{cell:?}"));
    }
}

#[test]
fn shipped_office_map_updates_equal_a_rebuild() {
    let (grid, _) =
        load_ros_map(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/office-warehouse.yaml"))
            .expect("map loads");
    let fp = robot("warehouse-amr.toml").footprint;
    run_rounds(World::from_grid(grid), &fp, 6, 60, 13, "office-warehouse");
}

#[test]
fn bad_updates_are_rejected_and_change_nothing() {
    let fp = robot("warehouse-amr.toml").footprint;
    let mut world = World::from_grid(structured_map(3));
    let mut c = checker(&world, &fp);
    let before = world.clone();
    let outside = CellRegion::new(390, 0, 20, 5);
    assert!(world.set_cells(outside, &[Cell::Free; 100]).is_err());
    assert!(
        world
            .set_cells(CellRegion::new(0, 0, 2, 2), &[Cell::Free; 3])
            .is_err()
    );
    assert!(world.set_cells(CellRegion::new(0, 0, 0, 2), &[]).is_err());
    assert_eq!(world, before);
    assert!(c.update_cells(&world, outside).is_err());
    // A world of another size is not the checker's world.
    let other = World::from_grid(OccupancyGrid::new(10, 10, 0.05, [0.0, 0.0], Cell::Free).unwrap());
    let err = c
        .update_cells(&other, CellRegion::new(0, 0, 1, 1))
        .expect_err("incompatible");
    assert!(err.to_string().contains("not the one the checker"), "{err}");
    assert!(c.has_same_state_as(&checker(&world, &fp)));
    // Polygon-only worlds have no cells to update.
    let polys = World::from_polygons([0.0, 0.0, 5.0, 5.0], vec![]).expect("world");
    let mut pc = checker(&polys, &fp);
    assert!(
        pc.update_cells(&polys, CellRegion::new(0, 0, 1, 1))
            .is_err()
    );
}

/// A 12 m x 6 m room split by a wall at x = 6 m with two 1.2 m doors (y 1.0..2.2 and
/// 3.8..5.0).
fn two_door_world() -> World {
    let mut g = OccupancyGrid::new(240, 120, 0.05, [0.0, 0.0], Cell::Free).expect("grid");
    g.fill_rect_m(5.9, 0.0, 6.1, 6.0, Cell::Occupied);
    g.fill_rect_m(5.8, 1.0, 6.2, 2.2, Cell::Free);
    g.fill_rect_m(5.8, 3.8, 6.2, 5.0, Cell::Free);
    World::from_grid(g)
}

fn plan(p: &Planner, start: Pose2, goal: Pose2) -> Result<Plan, PlanError> {
    p.plan(start, goal, GoalTolerance::default(), &Budget::default())
}

fn assert_same_plan(a: &Plan, b: &Plan) {
    assert_eq!(a.motions, b.motions);
    assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    assert_eq!(a.path, b.path);
    assert_eq!(a.stats.expansions, b.stats.expansions);
}

fn motions_free(c: &CollisionChecker, plan: &Plan) -> bool {
    plan.motions
        .iter()
        .all(|(p, m)| c.check_motion(p, m).is_free())
}

#[test]
fn replan_after_blocking_the_door_equals_a_fresh_planner() {
    let amr = robot("warehouse-amr.toml");
    let config = PlannerConfig::default();
    let mut planner = Planner::new(amr.clone(), two_door_world(), config).expect("planner");
    let (start, goal) = (Pose2::new(2.0, 1.6, 0.0), Pose2::new(10.0, 1.6, 0.0));
    let first = plan(&planner, start, goal).expect("first plan");
    assert!(motions_free(planner.checker(), &first));
    let through_lower_door = |p: &Plan| {
        p.path
            .samples
            .iter()
            .any(|s| (5.8..=6.2).contains(&s.pose.x) && s.pose.y < 3.0)
    };
    assert!(
        through_lower_door(&first),
        "the first path uses the lower door"
    );

    // Block the lower door.
    let grid = planner.world().grid().expect("grid");
    let door = CellRegion::covering_m(grid, [5.8, 0.9, 6.2, 2.3]).expect("door cells");
    let stats = planner.fill_cells(door, Cell::Occupied).expect("update");
    assert!(stats.cells_changed > 0);
    assert_eq!(stats.heuristics_dropped, 1, "the door changes the table");
    assert_eq!(stats.heuristics_kept, 0);
    // Perturbation: the old path now collides.
    assert!(
        !motions_free(planner.checker(), &first),
        "the blocked door must make the old path fail"
    );
    let second = plan(&planner, start, goal).expect("replan");
    assert!(!second.stats.heuristic_cached);
    assert!(motions_free(planner.checker(), &second));
    assert!(
        !through_lower_door(&second),
        "the new path avoids the blocked door"
    );
    assert!(second.path.length_m() > first.path.length_m());
    for s in &second.path.samples {
        assert!(planner.checker().is_pose_free(&s.pose));
    }

    // A fresh planner on the updated world plans the identical path.
    let fresh = Planner::new(amr.clone(), planner.world().clone(), config).expect("fresh");
    assert!(planner.checker().has_same_state_as(fresh.checker()));
    let expected = plan(&fresh, start, goal).expect("fresh plan");
    assert_same_plan(&second, &expected);

    // Re-opening the door restores the first plan exactly.
    planner.fill_cells(door, Cell::Free).expect("update");
    let third = plan(&planner, start, goal).expect("third plan");
    assert_same_plan(&third, &first);

    // Both doors blocked: the goal is unreachable, reported as such.
    let grid = planner.world().grid().expect("grid");
    let upper = CellRegion::covering_m(grid, [5.8, 3.7, 6.2, 5.1]).expect("door cells");
    planner.fill_cells(door, Cell::Occupied).expect("update");
    planner.fill_cells(upper, Cell::Occupied).expect("update");
    assert_eq!(
        plan(&planner, start, goal).unwrap_err(),
        PlanError::GoalUnreachable
    );
}

#[test]
fn updates_that_cannot_change_the_heuristic_keep_it() {
    let amr = robot("warehouse-amr.toml");
    let config = PlannerConfig::default();
    let mut planner = Planner::new(amr.clone(), two_door_world(), config).expect("planner");
    let (start, goal) = (Pose2::new(2.0, 1.6, 0.0), Pose2::new(10.0, 1.6, 0.0));
    let first = plan(&planner, start, goal).expect("first plan");

    // Occupied -> unknown inside the wall: blocked either way, no distance changes.
    let grid = planner.world().grid().expect("grid");
    let wall = CellRegion::covering_m(grid, [5.95, 5.2, 6.05, 5.9]).expect("wall cells");
    let stats = planner.fill_cells(wall, Cell::Unknown).expect("update");
    assert!(stats.cells_changed > 0);
    assert_eq!(stats.checker.field_cells_changed, 0);
    assert_eq!(stats.checker.changed_bounds_m, None);
    assert_eq!((stats.heuristics_kept, stats.heuristics_dropped), (1, 0));

    // A cell in the room's corner: distances change near it, but every heuristic cell there
    // is already limited by the map boundary, so the table stays.
    let stats = planner
        .fill_cells(CellRegion::new(0, 0, 1, 1), Cell::Occupied)
        .expect("update");
    assert!(stats.checker.field_cells_changed > 0);
    assert_eq!((stats.heuristics_kept, stats.heuristics_dropped), (1, 0));

    // Writing the same values again changes nothing.
    let stats = planner
        .fill_cells(CellRegion::new(0, 0, 1, 1), Cell::Occupied)
        .expect("update");
    assert_eq!(stats.cells_changed, 0);
    assert_eq!(stats.checker.field_rows_recomputed, 0);

    let again = plan(&planner, start, goal).expect("replan");
    assert!(again.stats.heuristic_cached);
    let fresh = Planner::new(amr, planner.world().clone(), config).expect("fresh");
    let expected = plan(&fresh, start, goal).expect("fresh plan");
    assert_same_plan(&again, &expected);
    assert_eq!(again.motions, first.motions);
}

#[test]
fn planner_rejects_bad_updates() {
    let mut planner = Planner::new(
        robot("warehouse-amr.toml"),
        two_door_world(),
        PlannerConfig::default(),
    )
    .expect("planner");
    let before = planner.world().clone();
    let err = planner
        .update_cells(CellRegion::new(230, 0, 20, 1), &[Cell::Occupied; 20])
        .expect_err("outside");
    assert_eq!(err.label(), "perception_error");
    assert!(err.to_string().contains("240 x 120"), "{err}");
    assert!(
        planner
            .update_cells(CellRegion::new(0, 0, 2, 2), &[Cell::Occupied; 3])
            .is_err()
    );
    assert_eq!(planner.world(), &before);
}
