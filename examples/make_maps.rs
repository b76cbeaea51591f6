//! Generates the project's own maps and scenarios in `maps/` (see maps/README.md):
//! `cargo run --example make_maps [-- OUT_DIR]` (default: the crate's `maps/`).
//!
//! Every map is a ROS map_server YAML + binary PGM at 5 cm, origin (0, 0); every scenario is
//! a DESIGN §4 scenario TOML in `scenarios/` referring to `../robots/*.toml`.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use kinoplan::map::{Cell, OccupancyGrid, write_ros_map};

/// Cell size of every generated map, metres.
pub const RES_M: f64 = 0.05;

/// A blank (free) map of `w_m x h_m`.
fn blank(w_m: f64, h_m: f64) -> OccupancyGrid {
    let w = (w_m / RES_M).round() as usize;
    let h = (h_m / RES_M).round() as usize;
    match OccupancyGrid::new(w, h, RES_M, [0.0, 0.0], Cell::Free) {
        Ok(g) => g,
        Err(e) => panic!("map size: {e}"),
    }
}

fn wall(g: &mut OccupancyGrid, x0: f64, y0: f64, x1: f64, y1: f64) {
    // Shrink by a quarter cell so that edges on grid lines select exactly the cells inside.
    let e = RES_M / 4.0;
    g.fill_rect_m(x0 + e, y0 + e, x1 - e, y1 - e, Cell::Occupied);
}

fn free(g: &mut OccupancyGrid, x0: f64, y0: f64, x1: f64, y1: f64) {
    let e = RES_M / 4.0;
    g.fill_rect_m(x0 + e, y0 + e, x1 - e, y1 - e, Cell::Free);
}

fn border(g: &mut OccupancyGrid, t: f64) {
    let [w, h] = g.extent_m();
    wall(g, 0.0, 0.0, w, t);
    wall(g, 0.0, h - t, w, h);
    wall(g, 0.0, 0.0, t, h);
    wall(g, w - t, 0.0, w, h);
}

/// A parked car of 4.5 x 1.8 m centred at (cx, cy), long side along x or y.
fn parked_car(g: &mut OccupancyGrid, cx: f64, cy: f64, along_x: bool) {
    let (hx, hy) = if along_x { (2.25, 0.9) } else { (0.9, 2.25) };
    wall(g, cx - hx, cy - hy, cx + hx, cy + hy);
}

/// Parking lot 40 x 30 m: 12 perpendicular bays (2.6 x 5.0 m) along the bottom with one
/// empty, a 7 m aisle, a planter island, a 7 m upper aisle and a parallel lane along the top
/// with a 7.0 m gap and a 4.9 m gap between parked cars.
pub fn parking_lot() -> OccupancyGrid {
    let mut g = blank(40.0, 30.0);
    border(&mut g, 0.25);
    for k in 0..12 {
        let cx = 2.0 + 2.6 * k as f64 + 1.3;
        if k != 5 {
            parked_car(&mut g, cx, 0.5 + 2.25, false);
        }
    }
    wall(&mut g, 8.0, 12.25, 34.0, 17.75); // planter island
    wall(&mut g, 0.0, 27.25, 40.0, 30.0); // curb and building along the top
    for (x0, x1) in [
        (3.0, 7.5),
        (14.5, 19.0),
        (19.5, 24.0),
        (28.9, 33.4),
        (34.0, 38.5),
    ] {
        parked_car(&mut g, (x0 + x1) / 2.0, 26.1, true);
    }
    g
}

/// A dead-end street 50 x 12 m whose free width (7.5 m) is below 2 R_min = 8.46 m of the
/// compact car: turning around needs a three-point turn.
pub fn narrow_street() -> OccupancyGrid {
    let mut g = blank(50.0, 12.0);
    wall(&mut g, 0.0, 0.0, 50.0, 2.0);
    wall(&mut g, 0.0, 9.5, 50.0, 12.0);
    wall(&mut g, 0.0, 0.0, 1.0, 12.0);
    g
}

/// A wide two-way street 60 x 20 m with 14 m between the kerbs: more than 2 R_min + width
/// (10.2 m) of the compact car, so a forward-only (Dubins) car can make a U-turn.
pub fn wide_street() -> OccupancyGrid {
    let mut g = blank(60.0, 20.0);
    wall(&mut g, 0.0, 0.0, 60.0, 3.0);
    wall(&mut g, 0.0, 17.0, 60.0, 20.0);
    g
}

/// A parking-deck corner 24 x 20 m: walls along the bottom and left, perpendicular bays
/// (2.5 x 5.0 m) along both walls, 0.6 m pillars every third bay divider, parked cars in all
/// bays but the one next to the corner pillar, and a ramp block.
pub fn garage_corner() -> OccupancyGrid {
    let mut g = blank(24.0, 20.0);
    wall(&mut g, 0.0, 0.0, 24.0, 0.3);
    wall(&mut g, 0.0, 0.0, 0.3, 20.0);
    // Bottom row: bays x in [5.3 + 2.5k, 7.8 + 2.5k], y in [0.3, 5.3].
    for k in 0..7 {
        let x0 = 5.3 + 2.5 * k as f64;
        if k % 3 == 0 {
            wall(&mut g, x0 - 0.3, 4.7, x0 + 0.3, 5.3);
        }
        if k != 0 {
            parked_car(&mut g, x0 + 1.25, 0.6 + 2.25, false);
        }
    }
    // Left row: bays y in [5.3 + 2.5k, 7.8 + 2.5k], x in [0.3, 5.3].
    for k in 0..5 {
        let y0 = 5.3 + 2.5 * k as f64;
        if k % 3 == 0 && k > 0 {
            wall(&mut g, 4.7, y0 - 0.3, 5.3, y0 + 0.3);
        }
        parked_car(&mut g, 0.6 + 2.25, y0 + 1.25, true);
    }
    wall(&mut g, 0.3, 0.3, 4.7, 4.7); // the dead corner: storage cage
    wall(&mut g, 14.0, 14.0, 24.0, 20.0); // ramp structure
    g
}

/// Office and warehouse floor 30 x 20 m: a 2 m corridor with rooms on both sides (0.9 m
/// doors, one 0.5 m door), a closet of 1.10 x 1.10 m with a 0.7 m door off the corridor,
/// and a warehouse with shelving racks (0.9 m deep) and 1.2 m aisles.
pub fn office_warehouse() -> OccupancyGrid {
    let mut g = blank(30.0, 20.0);
    border(&mut g, 0.15);
    // Corridor y in [9.0, 11.0] between walls y in [8.85, 9.0] and [11.0, 11.15].
    wall(&mut g, 0.0, 8.85, 12.15, 9.0);
    wall(&mut g, 0.0, 11.0, 12.15, 11.15);
    for x in [4.0, 8.0] {
        wall(&mut g, x, 0.0, x + 0.15, 8.85);
        wall(&mut g, x, 11.15, x + 0.15, 20.0);
    }
    wall(&mut g, 12.0, 0.0, 12.15, 20.0);
    free(&mut g, 12.0, 9.0, 12.15, 11.0); // opening into the warehouse
    // Doors, lower rooms then upper rooms.
    for (x0, x1) in [(1.5, 2.4), (7.0, 7.9), (9.5, 10.4)] {
        free(&mut g, x0, 8.85, x1, 9.0);
    }
    for (x0, x1) in [(1.5, 2.0), (5.5, 6.4), (9.5, 10.4)] {
        free(&mut g, x0, 11.0, x1, 11.15);
    }
    // Closet: interior [5.45, 6.55] x [7.75, 8.85], walls 0.15 m, door [5.65, 6.35] in the
    // corridor wall.
    wall(&mut g, 5.3, 7.6, 6.7, 8.85);
    free(&mut g, 5.45, 7.75, 6.55, 8.85);
    free(&mut g, 5.65, 8.85, 6.35, 9.0);
    // Warehouse racks in two banks with a cross aisle y in [8.5, 11.5].
    for k in 0..7 {
        let x0 = 14.0 + 2.1 * k as f64;
        wall(&mut g, x0, 2.5, x0 + 0.9, 8.5);
        wall(&mut g, x0, 11.5, x0 + 0.9, 17.5);
    }
    g
}

/// One scenario file's text.
struct ScenarioText {
    file: &'static str,
    text: String,
}

fn scenario(
    file: &'static str,
    description: &str,
    map: &str,
    robot: &str,
    start: [f64; 3],
    goal: [f64; 3],
) -> ScenarioText {
    let f = |p: [f64; 3]| format!("[{}, {}, {}]", p[0], p[1], p[2]);
    ScenarioText {
        file,
        text: format!(
            "# Generated by examples/make_maps.rs; edit the generator, not this file.\n\
             description = \"{description}\"\n\
             map = \"../{map}.yaml\"\n\
             robot = \"../robots/{robot}.toml\"\n\
             start = {}\n\
             goal = {}\n\
             goal_tolerance = {{ position_m = 0.05, heading_rad = 0.02 }}\n",
            f(start),
            f(goal)
        ),
    }
}

fn scenarios() -> Vec<ScenarioText> {
    vec![
        scenario(
            "parking-lot-perpendicular.toml",
            "compact car reverses into the empty perpendicular bay (the sixth from the left)",
            "parking-lot",
            "compact-car",
            [4.0, 8.75, 0.0],
            [16.3, 1.5, FRAC_PI_2],
        ),
        scenario(
            "parking-lot-parallel.toml",
            "compact car parallel-parks into the 7.0 m gap of the top lane",
            "parking-lot",
            "compact-car",
            [4.0, 21.25, 0.0],
            [9.65, 26.1, 0.0],
        ),
        scenario(
            "parking-lot-perpendicular-forward.toml",
            "compact car drives forward into the empty perpendicular bay",
            "parking-lot",
            "compact-car",
            [4.0, 8.75, 0.0],
            [16.3, 4.4, -FRAC_PI_2],
        ),
        scenario(
            "wide-street-u-turn-dubins.toml",
            "forward-only compact car (Dubins) makes a U-turn in a 14 m street",
            "wide-street",
            "compact-car-forward",
            [10.0, 6.0, 0.0],
            [10.0, 14.0, PI],
        ),
        scenario(
            "narrow-street-forward-only-turn.toml",
            "MUST FAIL (no_path): a forward-only car cannot turn around in the 7.5 m street; only a rotation in place or reversing would fit",
            "narrow-street",
            "compact-car-forward",
            [12.0, 5.75, PI],
            [12.0, 5.75, 0.0],
        ),
        scenario(
            "parking-lot-gap-too-short.toml",
            "MUST FAIL (no_path): the 4.9 m gap holds the 4.5 m car statically but cannot be entered",
            "parking-lot",
            "compact-car",
            [4.0, 21.25, 0.0],
            [25.15, 26.1, 0.0],
        ),
        scenario(
            "parking-lot-goal-in-car.toml",
            "MUST FAIL (state_error): the goal lies inside a parked car",
            "parking-lot",
            "compact-car",
            [4.0, 8.75, 0.0],
            [8.8, 1.5, FRAC_PI_2],
        ),
        scenario(
            "narrow-street-three-point-turn.toml",
            "compact car turns around in a 7.5 m dead-end street (< 2 R_min = 8.46 m)",
            "narrow-street",
            "compact-car",
            [12.0, 5.75, PI],
            [12.0, 5.75, 0.0],
        ),
        scenario(
            "garage-corner-bay.toml",
            "compact car reverses into the bay next to the corner pillar of the parking deck",
            "garage-corner",
            "compact-car",
            [16.0, 8.3, PI],
            [6.55, 1.5, FRAC_PI_2],
        ),
        scenario(
            "office-closet-rotation.toml",
            "warehouse AMR enters the 1.10 m closet and turns sideways in place (1.9 cm to spare)",
            "office-warehouse",
            "warehouse-amr",
            [3.0, 10.0, 0.0],
            [6.0, 8.3, 0.0],
        ),
        scenario(
            "office-warehouse-aisle.toml",
            "warehouse AMR drives from the office corridor into a 1.2 m rack aisle",
            "office-warehouse",
            "warehouse-amr",
            [2.0, 10.0, 0.0],
            [19.7, 5.0, -FRAC_PI_2],
        ),
        scenario(
            "office-turtlebot-room.toml",
            "TurtleBot3 Burger goes through a 0.9 m door into the upper-right office",
            "office-warehouse",
            "turtlebot3-burger",
            [1.0, 10.0, 0.0],
            [10.0, 15.0, FRAC_PI_2],
        ),
        scenario(
            "office-turtlebot-goal-in-wall.toml",
            "MUST FAIL (state_error): the goal lies inside the wall between two rooms",
            "office-warehouse",
            "turtlebot3-burger",
            [1.0, 10.0, 0.0],
            [8.075, 5.0, 0.0],
        ),
        scenario(
            "office-amr-door-too-narrow.toml",
            "MUST FAIL (no_path): the upper-left room's 0.5 m door is narrower than the 0.58 m AMR",
            "office-warehouse",
            "warehouse-amr",
            [3.0, 10.0, 0.0],
            [2.0, 15.0, FRAC_PI_2],
        ),
    ]
}

/// The maps, by file stem.
pub fn maps() -> Vec<(&'static str, OccupancyGrid)> {
    vec![
        ("parking-lot", parking_lot()),
        ("narrow-street", narrow_street()),
        ("garage-corner", garage_corner()),
        ("office-warehouse", office_warehouse()),
        ("wide-street", wide_street()),
    ]
}

/// Writes every map (`DIR/NAME.yaml` + `DIR/NAME.pgm`) and scenario (`DIR/scenarios/*.toml`).
pub fn write_all(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir.join("scenarios")).map_err(|e| e.to_string())?;
    for (name, grid) in maps() {
        write_ros_map(
            &grid,
            &dir.join(format!("{name}.yaml")),
            &format!("{name}.pgm"),
        )
        .map_err(|e| e.to_string())?;
    }
    for s in scenarios() {
        std::fs::write(dir.join("scenarios").join(s.file), s.text).map_err(|e| e.to_string())?;
    }
    Ok(())
}

#[allow(dead_code)] // unused when this file is included by tests
fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/maps").to_string());
    if let Err(e) = write_all(Path::new(&dir)) {
        eprintln!("make_maps: {e}");
        std::process::exit(2);
    }
    println!("wrote maps and scenarios to {dir}");
}
