//! Real public maps in ../shared/maps (see its README): every map loads with the sizes and
//! cell fractions of the README's table, every TPCAP case parses with the listed poses and
//! obstacle counts, and the collision checker's fast path agrees with its exact queries on
//! them. Fails (never skips) when the data is missing.

use std::f64::consts::PI;
use std::path::PathBuf;

use kinoplan::collision::{CollisionChecker, CollisionOptions};
use kinoplan::map::synthetic::SplitMix64;
use kinoplan::map::{Cell, OccupancyGrid, World, load_movingai, load_ros_map, load_tpcap_case};
use kinoplan::robot::load_robot;
use kinoplan::{Footprint, Pose2};

fn shared_maps() -> PathBuf {
    let root = std::env::var("KINOPLAN_SHARED_DIR")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../shared").to_string());
    let dir = PathBuf::from(root).join("maps");
    assert!(
        dir.join("README.md").is_file(),
        "shared map data missing: {} (set KINOPLAN_SHARED_DIR)",
        dir.display()
    );
    dir
}

fn fractions(g: &OccupancyGrid) -> [f64; 3] {
    let (o, f, u) = g.counts();
    let n = (g.width() * g.height()) as f64;
    [o as f64 / n, f as f64 / n, u as f64 / n]
}

/// (file, resolution, origin, width, height, occupied / free / unknown fractions)
type RosRow = (&'static str, f64, [f64; 2], usize, usize, [f64; 3]);
const ROS: [RosRow; 8] = [
    (
        "nav2/depot.yaml",
        0.05,
        [0.0, 0.0],
        604,
        307,
        [0.032, 0.968, 0.000],
    ),
    (
        "nav2/warehouse.yaml",
        0.03,
        [-15.1, -25.0],
        1006,
        1674,
        [0.018, 0.845, 0.137],
    ),
    (
        "nav2/tb3_sandbox.yaml",
        0.05,
        [-10.0, -10.0],
        384,
        384,
        [0.006, 0.054, 0.941],
    ),
    (
        "nav2/smoothers_world.yaml",
        0.05,
        [0.0, 0.0],
        300,
        300,
        [0.118, 0.882, 0.000],
    ),
    (
        "turtlebot3/map.yaml",
        0.05,
        [-10.0, -10.0],
        384,
        384,
        [0.005, 0.054, 0.941],
    ),
    (
        "willow/willow-full.yaml",
        0.1,
        [0.0, 0.0],
        584,
        526,
        [0.023, 0.439, 0.539],
    ),
    (
        "willow/willow-full-0.05.yaml",
        0.05,
        [0.0, 0.0],
        1165,
        945,
        [0.012, 0.499, 0.489],
    ),
    (
        "willow/lse_arena.yaml",
        0.05,
        [0.0, 0.0],
        80,
        60,
        [0.072, 0.928, 0.000],
    ),
];

#[test]
fn every_ros_map_loads_with_the_documented_size_and_fractions() {
    let dir = shared_maps();
    for (file, res, origin, w, h, frac) in ROS {
        let (g, meta) = load_ros_map(&dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!((g.width(), g.height()), (w, h), "{file}");
        assert_eq!(meta.resolution_m, res, "{file}");
        assert_eq!(g.origin_m(), origin, "{file}");
        let got = fractions(&g);
        for k in 0..3 {
            assert!(
                (got[k] - frac[k]).abs() <= 0.0011,
                "{file}: fractions {got:?} vs {frac:?}"
            );
        }
    }
}

const MOVINGAI: [(&str, usize, usize, f64); 8] = [
    ("AR0603SR.map", 512, 512, 0.781),
    ("Berlin_1_256.map", 256, 256, 0.275),
    ("Paris_1_256.map", 256, 256, 0.279),
    ("brc202d.map", 530, 481, 0.831),
    ("den520d.map", 256, 257, 0.572),
    ("lak503d.map", 194, 194, 0.523),
    ("ost003d.map", 194, 194, 0.649),
    ("random-64-64-20.map", 64, 64, 0.202),
];

#[test]
fn every_movingai_map_loads_with_the_documented_size_and_blocked_fraction() {
    let dir = shared_maps().join("movingai");
    for (file, w, h, blocked) in MOVINGAI {
        let g = load_movingai(&dir.join(file), 1.0).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!((g.width(), g.height()), (w, h), "{file}");
        let f = fractions(&g);
        assert!(
            (f[0] - blocked).abs() <= 0.0011,
            "{file}: blocked {} vs {blocked}",
            f[0]
        );
        assert_eq!(f[2], 0.0);
    }
}

/// (case, start, goal, polygons, bbox x, bbox y)
type Case = (u32, [f64; 3], [f64; 3], usize, [f64; 2], [f64; 2]);
const TPCAP: [Case; 13] = [
    (
        1,
        [-16.02, -13.507, 0.2],
        [-11.393, -14.751, 0.379],
        3,
        [-27.5, 7.6],
        [-23.6, -6.5],
    ),
    (
        2,
        [-8.856, 0.622, -0.99],
        [-5.572, -12.711, 0.761],
        3,
        [-21.4, 8.5],
        [-25.3, 1.8],
    ),
    (
        3,
        [-3.881, -2.264, -0.912],
        [-1.891, -11.816, 0.147],
        3,
        [-17.4, 16.5],
        [-22.2, -1.0],
    ),
    (
        4,
        [11.244, 6.144, -1.708],
        [14.328, 4.453, -1.929],
        33,
        [-1.0, 21.2],
        [-14.4, 20.6],
    ),
    (
        5,
        [-5.373, 9.726, 2.606],
        [-0.547, 15.199, -1.789],
        53,
        [-17.5, 17.9],
        [-2.4, 19.7],
    ),
    (
        6,
        [-4.179, -2.164, 1.727],
        [-14.279, 6.393, -0.331],
        29,
        [-23.6, 4.8],
        [-15.3, 22.3],
    ),
    (
        7,
        [-11.294, 1.07, 1.016],
        [-16.318, -2.264, 1.061],
        3,
        [-25.0, -6.2],
        [-16.8, 14.8],
    ),
    (
        8,
        [-13.333, 2.363, -0.242],
        [-3.433, 5.299, -1.836],
        3,
        [-20.1, 12.4],
        [-2.6, 11.0],
    ),
    (
        9,
        [15.373, -3.706, 0.496],
        [-3.731, -1.965, 0.695],
        2,
        [-21.9, 16.6],
        [-4.7, 2.6],
    ),
    (
        10,
        [1.18, 5.653, -3.973],
        [12.33, -16.411, -6.117],
        5,
        [-6.8, 22.0],
        [-20.0, 16.7],
    ),
    (
        11,
        [0.431, 13.007, -3.385],
        [10.333, -15.476, -5.02],
        5,
        [-8.5, 11.3],
        [-20.7, 19.0],
    ),
    (
        12,
        [14.15, 15.167, -5.121],
        [-7.002, 6.357, -5.98],
        5,
        [-14.1, 17.8],
        [-8.1, 22.3],
    ),
    (
        16,
        [-12.687, -1.318, 0.059],
        [-5.124, -3.159, 0.158],
        11,
        [-17.4, 14.5],
        [-8.8, 1.1],
    ),
];

fn same_heading(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d) < 1.5e-3
}

#[test]
fn every_tpcap_case_parses_with_the_listed_poses_and_counts() {
    let dir = shared_maps().join("tpcap");
    let robot = load_robot(&PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/maps/robots/tpcap-car.toml"
    )))
    .expect("tpcap car");
    for (n, start, goal, count, bx, by) in TPCAP {
        let case = load_tpcap_case(&dir.join(format!("Case{n}.csv")))
            .unwrap_or_else(|e| panic!("Case{n}: {e}"));
        assert_eq!(case.obstacles.len(), count, "Case{n}");
        for (p, want) in [(case.start, start), (case.goal, goal)] {
            assert!(
                (p.x - want[0]).abs() < 1e-3 && (p.y - want[1]).abs() < 1e-3,
                "Case{n}"
            );
            assert!(
                same_heading(p.theta, want[2]),
                "Case{n}: {} vs {}",
                p.theta,
                want[2]
            );
        }
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for o in &case.obstacles {
            let ob = o.bounds_m();
            b = [
                b[0].min(ob[0]),
                b[1].min(ob[1]),
                b[2].max(ob[2]),
                b[3].max(ob[3]),
            ];
        }
        for (got, want) in [(b[0], bx[0]), (b[2], bx[1]), (b[1], by[0]), (b[3], by[1])] {
            assert!((got - want).abs() <= 0.051, "Case{n}: bbox {b:?}");
        }
        // The benchmark's start and goal poses are collision-free for its car.
        let world = case.world().expect("world");
        let cc = CollisionChecker::new(&world, &robot.footprint, CollisionOptions::default())
            .expect("checker");
        assert!(cc.is_pose_free(&case.start), "Case{n}: start collides");
        assert!(cc.is_pose_free(&case.goal), "Case{n}: goal collides");
    }
}

#[test]
fn fast_path_agrees_with_exact_queries_on_real_maps() {
    let dir = shared_maps();
    let amr = Footprint::rectangle(0.445, 0.445, 0.29, 0.29).expect("amr");
    let burger = Footprint::circle(0.105).expect("burger");
    for file in [
        "nav2/depot.yaml",
        "nav2/smoothers_world.yaml",
        "willow/willow-full.yaml",
    ] {
        let (g, _) = load_ros_map(&dir.join(file)).expect("loads");
        let [x0, y0, x1, y1] = g.bounds_m();
        let world = World::from_grid(g);
        for fp in [&amr, &burger] {
            let cc = CollisionChecker::new(&world, fp, CollisionOptions::default()).expect("cc");
            let mut rng = SplitMix64::new(17);
            let mut free = 0;
            for _ in 0..3000 {
                let p = Pose2::new(rng.range(x0, x1), rng.range(y0, y1), rng.range(-PI, PI));
                let fast = cc.is_pose_free(&p);
                assert_eq!(fast, cc.is_pose_free_exact(&p), "{file} {p:?}");
                free += fast as usize;
            }
            assert!(free > 100 && free < 2900, "{file}: {free} free");
        }
        // Unknown space counts as an obstacle unless allowed.
        if world.grid().is_some_and(|g| g.counts().2 > 0) {
            let relaxed = world.clone().with_allow_unknown(true);
            let g = world.grid().expect("grid");
            let (c, r) = (0..g.height())
                .flat_map(|r| (0..g.width()).map(move |c| (c, r)))
                .find(|&(c, r)| {
                    c > 10
                        && r > 10
                        && c + 10 < g.width()
                        && r + 10 < g.height()
                        && (0..9).all(|k| g.cell(c + k % 3, r + k / 3) == Some(Cell::Unknown))
                })
                .expect("an unknown patch");
            let p = g.cell_center_m(c as i64 + 1, r as i64 + 1);
            let tiny = Footprint::circle(0.01).expect("tiny");
            let strict_tiny =
                CollisionChecker::new(&world, &tiny, CollisionOptions::default()).expect("cc");
            let open_tiny =
                CollisionChecker::new(&relaxed, &tiny, CollisionOptions::default()).expect("cc");
            let pose = Pose2::new(p[0], p[1], 0.0);
            assert!(!strict_tiny.is_pose_free(&pose), "{file}");
            assert!(open_tiny.is_pose_free(&pose), "{file}");
            assert!(matches!(
                strict_tiny.check_pose(&pose),
                kinoplan::collision::PoseVerdict::Collision {
                    cause: kinoplan::collision::HitCause::Unknown,
                    ..
                }
            ));
        }
    }
}
