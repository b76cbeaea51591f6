//! The soundness campaign of the two collision methods: random motions of six families
//! (straights at any heading, axis-aligned, cell-aligned; arcs at R_min and in between;
//! rotations in place; both gears) on a world and the same world shifted far from the origin.
//! Each motion is decided by the planner's swept check (`CollisionChecker::check_motion`) and
//! by the checker's own method (`check::check_motion_independent`); disagreements and a seeded
//! sample of all motions are settled by a third, dense reference: the footprint inset by 1 mm,
//! tested with plain exact pose queries every 0.2 mm of point travel.
//!
//! Failures: a method calls free a motion the reference finds overlapping by more than 1 mm;
//! the checker reports a collision at a pose that does not overlap; the planner calls a motion
//! free at which the checker found a real overlap; a verdict that changes when the world moves.
#![allow(dead_code)]

use std::f64::consts::{FRAC_PI_2, PI};

use kinoplan::check::{IndependentVerdict, check_motion_independent, check_pose_independent};
use kinoplan::collision::{CollisionChecker, CollisionOptions, MotionVerdict};
use kinoplan::map::synthetic::SplitMix64;
use kinoplan::map::{Cell, OccupancyGrid, World};
use kinoplan::motion::Primitive;
use kinoplan::{Footprint, Pose2};
use rayon::prelude::*;

/// The motion families.
pub const FAMILIES: [&str; 6] = [
    "straight",
    "straight_axis",
    "straight_cell",
    "arc_r_min",
    "arc_between",
    "rotate",
];

/// What one campaign found.
#[derive(Debug, Clone, Default)]
pub struct Counts {
    pub motions: u64,
    pub both_free: u64,
    pub both_hit: u64,
    /// The planner's check stops closer than its tolerance; the checker's sees no overlap.
    pub planner_hit_checker_free: u64,
    /// The checker finds an overlap the planner's check calls free (a failure when real).
    pub planner_free_checker_hit: u64,
    /// Motions settled by the dense reference.
    pub reference_checked: u64,
    /// The same motion in the shifted world got another verdict.
    pub shift_mismatches: u64,
    pub failures: Vec<String>,
}

impl Counts {
    pub fn add(&mut self, o: &Counts) {
        self.motions += o.motions;
        self.both_free += o.both_free;
        self.both_hit += o.both_hit;
        self.planner_hit_checker_free += o.planner_hit_checker_free;
        self.planner_free_checker_hit += o.planner_free_checker_hit;
        self.reference_checked += o.reference_checked;
        self.shift_mismatches += o.shift_mismatches;
        self.failures.extend(o.failures.iter().take(20).cloned());
    }

    pub fn line(&self, what: &str) -> String {
        format!(
            "{what}: {} motions, both free {}, both hit {}, planner hit / checker free {}, \
             planner free / checker hit {}, reference-checked {}, shift mismatches {}, failures {}",
            self.motions,
            self.both_free,
            self.both_hit,
            self.planner_hit_checker_free,
            self.planner_free_checker_hit,
            self.reference_checked,
            self.shift_mismatches,
            self.failures.len()
        )
    }
}

/// A world and the same world moved by `shift` (both axes).
pub fn shifted(world: &World, shift: f64) -> World {
    let g = world.grid().expect("campaign worlds are grids");
    let moved = OccupancyGrid::from_cells(
        g.width(),
        g.height(),
        g.resolution_m(),
        [g.origin_m()[0] + shift, g.origin_m()[1] + shift],
        g.cells().to_vec(),
    )
    .expect("same grid, moved");
    World::from_grid(moved).with_allow_unknown(world.allow_unknown)
}

/// The footprint inset by `d` (rectangles and circles).
fn inset(fp: &Footprint, d: f64) -> Footprint {
    match fp {
        Footprint::Circle { radius_m } => Footprint::circle(radius_m - d).expect("inset circle"),
        Footprint::Polygon { vertices_m } => {
            let b = fp.bounds_m();
            assert_eq!(vertices_m.len(), 4, "campaign polygons are rectangles");
            Footprint::polygon(vec![
                [b[0] + d, b[1] + d],
                [b[2] - d, b[1] + d],
                [b[2] - d, b[3] - d],
                [b[0] + d, b[3] - d],
            ])
            .expect("inset rectangle")
        }
    }
}

/// Blocked cell centres to start motions near.
fn blocked_centres(world: &World) -> Vec<[f64; 2]> {
    let g = world.grid().expect("grid");
    let mut out = Vec::new();
    for row in 0..g.height() {
        for col in 0..g.width() {
            let c = g.cell(col, row).unwrap_or(Cell::Free);
            if c == Cell::Occupied || (c == Cell::Unknown && !world.allow_unknown) {
                out.push(g.cell_center_m(col as i64, row as i64));
            }
        }
    }
    out
}

/// One random motion of `family`, starting near a blocked cell.
fn motion(
    rng: &mut SplitMix64,
    family: &str,
    near: &[[f64; 2]],
    world: &World,
    reach_m: f64,
    r_min: f64,
) -> (Pose2, Primitive) {
    let g = world.grid().expect("grid");
    let h = g.resolution_m();
    let o = g.origin_m();
    let c = near[(rng.next_u64() % near.len() as u64) as usize];
    let mut x = c[0] + rng.range(-reach_m, reach_m);
    let mut y = c[1] + rng.range(-reach_m, reach_m);
    let gear = if rng.next_u64().is_multiple_of(2) {
        1.0
    } else {
        -1.0
    };
    let axis = [0.0, FRAC_PI_2, PI, -FRAC_PI_2][(rng.next_u64() % 4) as usize];
    let length = gear * rng.range(0.05, 2.0);
    match family {
        "straight" => (
            Pose2::new(x, y, rng.range(-PI, PI)),
            Primitive::Straight { length_m: length },
        ),
        "straight_axis" => (
            Pose2::new(x, y, axis),
            Primitive::Straight { length_m: length },
        ),
        "straight_cell" => {
            // On a cell boundary (or 1e-9 m beside it), lengths in whole cells.
            let nudge = [0.0, 1e-9, -1e-9][(rng.next_u64() % 3) as usize];
            x = o[0] + ((x - o[0]) / h).round() * h + nudge;
            y = o[1] + ((y - o[1]) / h).round() * h;
            let cells = 1 + (rng.next_u64() % 40) as i64;
            (
                Pose2::new(x, y, axis),
                Primitive::Straight {
                    length_m: gear * cells as f64 * h,
                },
            )
        }
        "arc_r_min" => {
            let k = if rng.next_u64().is_multiple_of(2) {
                1.0
            } else {
                -1.0
            } / r_min;
            (
                Pose2::new(x, y, rng.range(-PI, PI)),
                Primitive::Arc {
                    curvature_per_m: k,
                    length_m: gear * rng.range(0.05, 3.0),
                },
            )
        }
        "arc_between" => {
            let k = rng.range(-1.0, 1.0) / r_min;
            (
                Pose2::new(x, y, rng.range(-PI, PI)),
                Primitive::Arc {
                    curvature_per_m: k,
                    length_m: gear * rng.range(0.05, 3.0),
                },
            )
        }
        _ => (
            Pose2::new(x, y, rng.range(-PI, PI)),
            Primitive::Rotate {
                angle_rad: gear * rng.range(0.01, PI),
            },
        ),
    }
}

/// The fastest footprint point's speed per unit of the primitive's parameter.
fn max_speed(fp: &Footprint, p: &Primitive) -> f64 {
    let r = fp.max_radius_m();
    match *p {
        Primitive::Straight { .. } => 1.0,
        Primitive::Arc {
            curvature_per_m, ..
        } => 1.0 + r * curvature_per_m.abs(),
        Primitive::Rotate { .. } => r,
    }
}

/// The dense reference: the first pose (parameter) at which the footprint inset by 1 mm
/// overlaps an obstacle or leaves the bounds, sampled every 0.2 mm of point travel.
fn reference_overlap(
    inset: &CollisionChecker,
    fp: &Footprint,
    start: &Pose2,
    p: &Primitive,
) -> Option<f64> {
    let extent = p.signed_extent();
    let n = ((extent.abs() * max_speed(fp, p)) / 2e-4).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| extent * i as f64 / n as f64)
        .find(|&u| !inset.is_pose_free_exact(&p.pose_at(start, u).normalized()))
}

/// Runs `per_family` motions of every family for `fp` in `world` and in `world` shifted by
/// `shift` metres. Deterministic for a seed, on any thread count.
pub fn run(
    world: &World,
    fp: &Footprint,
    r_min: f64,
    per_family: usize,
    seed: u64,
    shift: f64,
) -> Counts {
    let options = CollisionOptions::default();
    let tol = options.tolerance_m;
    let planner = CollisionChecker::new(world, fp, options).expect("checker");
    let far_world = shifted(world, shift);
    let far = CollisionChecker::new(&far_world, fp, options).expect("shifted checker");
    let inset_checker =
        CollisionChecker::new(world, &inset(fp, 1e-3), options).expect("inset checker");
    let near = blocked_centres(world);
    assert!(!near.is_empty(), "the campaign needs obstacles");
    let reach = fp.max_radius_m() + 1.0;
    let chunk = 1000usize;
    let mut total = Counts::default();
    for (fi, family) in FAMILIES.iter().enumerate() {
        let chunks = per_family.div_ceil(chunk);
        let parts: Vec<Counts> = (0..chunks)
            .into_par_iter()
            .map(|ci| {
                let mut rng = SplitMix64::new(seed ^ ((fi as u64) << 48) ^ (ci as u64).wrapping_mul(0x9E37_79B9));
                let mut c = Counts::default();
                let count = chunk.min(per_family - ci * chunk);
                for k in 0..count {
                    // Mostly from free starts (a start in collision is decided at once).
                    let mut m = motion(&mut rng, family, &near, world, reach, r_min);
                    for _ in 0..20 {
                        if planner.is_pose_free(&m.0) {
                            break;
                        }
                        m = motion(&mut rng, family, &near, world, reach, r_min);
                    }
                    let (start, prim) = m;
                    c.motions += 1;
                    let pv = planner.check_motion(&start, &prim);
                    let iv = check_motion_independent(&planner, fp, &start, &prim, tol);
                    let far_start = Pose2::new(start.x + shift, start.y + shift, start.theta);
                    let fiv = check_motion_independent(&far, fp, &far_start, &prim, tol);
                    let what = || format!("{family} #{} from ({:.6}, {:.6}, {:.6}) {prim:?}", ci * chunk + k, start.x, start.y, start.theta);
                    if iv.is_free() != fiv.is_free() {
                        c.shift_mismatches += 1;
                        // Decided at the resolution limit? Only a failure when the motion
                        // truly overlaps by more than 1 mm or not at all.
                        let r = reference_overlap(&inset_checker, fp, &start, &prim);
                        c.reference_checked += 1;
                        if r.is_some() || planner.check_motion(&start, &prim).is_free() {
                            c.failures.push(format!("shifted by {shift} m the checker's verdict changes: {}", what()));
                        }
                    }
                    let sample = rng.next_u64().is_multiple_of(200);
                    match (pv.is_free(), &iv) {
                        (true, IndependentVerdict::Free) => {
                            c.both_free += 1;
                            if sample {
                                c.reference_checked += 1;
                                if let Some(u) = reference_overlap(&inset_checker, fp, &start, &prim) {
                                    c.failures.push(format!("both methods call free a motion that overlaps by more than 1 mm at {u:.5}: {}", what()));
                                }
                            }
                        }
                        (false, IndependentVerdict::Collides { .. }) => {
                            c.both_hit += 1;
                        }
                        (true, IndependentVerdict::Collides { pose, .. }) => {
                            c.planner_free_checker_hit += 1;
                            c.failures.push(format!(
                                "the planner's check calls free a motion the checker finds overlapping at ({:.6}, {:.6}, {:.6}) (exact pose query free: {}): {}",
                                pose.x, pose.y, pose.theta, planner.is_pose_free_exact(pose), what()
                            ));
                        }
                        (false, IndependentVerdict::Free) => {
                            c.planner_hit_checker_free += 1;
                            c.reference_checked += 1;
                            if let Some(u) = reference_overlap(&inset_checker, fp, &start, &prim) {
                                c.failures.push(format!("the checker calls free a motion that overlaps by more than 1 mm at {u:.5}: {}", what()));
                            }
                            // The planner's hit must be a near miss: within its tolerance.
                            if let MotionVerdict::Hit { pose, .. } = pv {
                                // (1e-9 m of slack: distances computed two ways round
                                // differently at exactly the tolerance.)
                                let d = planner.clearance_m(&pose);
                                if d < -1e-3 || d >= tol + 1e-9 {
                                    c.failures.push(format!("the planner's check stops at clearance {d:.6} m, the checker sees no overlap: {}", what()));
                                }
                            }
                        }
                    }
                    // The reported pose overlaps; re-tested from its world coordinates it may
                    // round to touching (cell-aligned starts sit 1e-9 m, the touching threshold,
                    // from a cell edge): a failure only when it is clear by more than 1e-6 m.
                    if let IndependentVerdict::Collides { pose, .. } = iv
                        && check_pose_independent(&planner, fp, &pose).is_none()
                        && planner.clearance_m(&pose) > 1e-6
                    {
                        c.failures.push(format!("the checker's collision pose is free: {}", what()));
                    }
                }
                c
            })
            .collect();
        let mut fam = Counts::default();
        for p in &parts {
            fam.add(p);
        }
        println!("{}", fam.line(&format!("  {family}")));
        total.add(&fam);
    }
    total
}

/// `IndependentVerdict::is_free`, for brevity.
pub trait IsFree {
    fn is_free(&self) -> bool;
}

impl IsFree for IndependentVerdict {
    fn is_free(&self) -> bool {
        matches!(self, IndependentVerdict::Free)
    }
}

/// The one-cell map of issue 14 hole 1: 200 x 200 cells of 5 cm, one occupied cell at column
/// 120, row 120 from the bottom (image row 79).
pub fn one_cell_world() -> World {
    let mut g = OccupancyGrid::new(200, 200, 0.05, [0.0, 0.0], Cell::Free).expect("grid");
    g.set_cell(120, 120, Cell::Occupied);
    World::from_grid(g)
}

/// The footprints of the campaign: the diff-drive rectangle of hole 1, a compact car, a disk.
pub fn footprints() -> Vec<(&'static str, Footprint, f64)> {
    vec![
        (
            "diff-drive rectangle",
            Footprint::polygon(vec![[-0.3, -0.2], [0.5, -0.2], [0.5, 0.2], [-0.3, 0.2]])
                .expect("fp"),
            0.5,
        ),
        (
            "car",
            Footprint::polygon(vec![[-0.9, -0.85], [3.6, -0.85], [3.6, 0.85], [-0.9, 0.85]])
                .expect("fp"),
            4.24,
        ),
        ("disk", Footprint::circle(0.105).expect("fp"), 0.3),
    ]
}
