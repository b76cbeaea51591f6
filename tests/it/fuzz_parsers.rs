//! Fuzzing every input reader of the library, as a proptest suite with a bounded case count
//! (`KINOPLAN_FUZZ_CASES`, default [`crate::common::fuzz::DEFAULT_CASES`] per target).
//!
//! Inputs: arbitrary bytes, printable junk, and structure-aware mutations of valid seed files
//! (byte flips, truncation anywhere, duplicated or deleted lines, numbers replaced by NaN, inf,
//! -0, 1e308, -1, 0 or huge integers, unknown keys and sections inserted). Property: the reader
//! returns (Ok or Err) without panicking, quickly, and an error is one non-empty line. Readers
//! that accept the input are followed by the library call that consumes the result (the TPCAP
//! world, the `[planner]` table, a rollout of parsed commands), which must be as robust.
//!
//! Every crash found by this suite is a named `regression_*` test at the end of the file.

use std::path::{Path, PathBuf};

use crate::common::fuzz::{Mutation, apply, fuzz, inputs, robust, text_inputs};
use kinoplan::Pose2;
use kinoplan::check::parse_path_any_json;
use kinoplan::map::{RosMapMeta, load_ros_map, parse_movingai, parse_pgm, parse_tpcap_case};
use kinoplan::panel::Panel;
use kinoplan::path::{parse_path_csv, parse_path_json};
use kinoplan::planner::PlannerConfig;
use kinoplan::robot::Robot;
use kinoplan::robot::kinematics::{RolloutOptions, parse_commands_csv, rollout};
use kinoplan::scenario::Scenario;
use proptest::prelude::*;

const CAR: &str = include_str!("../../maps/robots/compact-car.toml");
const TURTLEBOT: &str = include_str!("../../maps/robots/turtlebot3-burger.toml");
const AMR: &str = include_str!("../../maps/robots/warehouse-amr.toml");
const CAR_FORWARD: &str = include_str!("../../maps/robots/compact-car-forward.toml");
const MAP_YAML: &str = include_str!("../../maps/garage-corner.yaml");

fn car() -> Robot {
    Robot::from_toml_str(CAR, "compact-car.toml").unwrap()
}

fn turtlebot() -> Robot {
    Robot::from_toml_str(TURTLEBOT, "turtlebot3-burger.toml").unwrap()
}

/// A small binary PGM: `w x h`, maxval 255, free with a wall and an unknown cell.
fn small_pgm(w: usize, h: usize) -> Vec<u8> {
    let mut b = format!("P5\n# fuzz seed\n{w} {h}\n255\n").into_bytes();
    for i in 0..w * h {
        b.push(match i % 7 {
            0 => 0,
            3 => 205,
            _ => 254,
        });
    }
    b
}

fn ascii_pgm() -> Vec<u8> {
    b"P2\n4 3\n15\n0 15 15 15\n15 7 15 0\n15 15 15 15\n".to_vec()
}

fn pgm16() -> Vec<u8> {
    let mut b = b"P5 3 2 1000\n".to_vec();
    for v in [0u16, 1000, 500, 999, 1, 1000] {
        b.extend(v.to_be_bytes());
    }
    b
}

fn png_bytes(w: u32, h: u32, color: png::ColorType, depth: png::BitDepth) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(color);
        enc.set_depth(depth);
        if color == png::ColorType::Indexed {
            enc.set_palette(vec![0, 0, 0, 254, 254, 254, 205, 205, 205]);
        }
        let mut wr = enc.write_header().unwrap();
        let bits = depth as usize * color.samples();
        let line = (w as usize * bits).div_ceil(8);
        let data: Vec<u8> = (0..line * h as usize)
            .map(|i| {
                if color == png::ColorType::Indexed {
                    (i % 3) as u8
                } else {
                    (i * 37) as u8
                }
            })
            .collect();
        wr.write_image_data(&data).unwrap();
    }
    out
}

fn png_seeds() -> Vec<Vec<u8>> {
    use png::{BitDepth, ColorType};
    vec![
        png_bytes(6, 4, ColorType::Grayscale, BitDepth::Eight),
        png_bytes(3, 2, ColorType::Rgba, BitDepth::Eight),
        png_bytes(4, 4, ColorType::Grayscale, BitDepth::Sixteen),
        png_bytes(2, 3, ColorType::GrayscaleAlpha, BitDepth::Eight),
        png_bytes(5, 2, ColorType::Rgb, BitDepth::Sixteen),
        png_bytes(3, 3, ColorType::Indexed, BitDepth::Eight),
        png_bytes(9, 2, ColorType::Grayscale, BitDepth::One),
    ]
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Recomputes the CRC of every complete chunk, so that mutated chunks reach the decoder.
fn fix_png_crcs(b: &mut [u8]) {
    let mut pos = 8;
    while pos + 12 <= b.len() {
        let len = u32::from_be_bytes([b[pos], b[pos + 1], b[pos + 2], b[pos + 3]]) as usize;
        let Some(end) = (pos + 8).checked_add(len).filter(|&e| e + 4 <= b.len()) else {
            return;
        };
        let crc = crc32(&b[pos + 4..end]);
        b[end..end + 4].copy_from_slice(&crc.to_be_bytes());
        pos = end + 4;
    }
}

/// Sets the IHDR width and height (bytes 16..24) and fixes the CRCs.
fn set_png_size(b: &mut [u8], w: u32, h: u32) {
    if b.len() >= 33 {
        b[16..20].copy_from_slice(&w.to_be_bytes());
        b[20..24].copy_from_slice(&h.to_be_bytes());
        fix_png_crcs(b);
    }
}

const HUGE_U32: &[u32] = &[
    0,
    1,
    2,
    65_535,
    65_536,
    65_537,
    7_072,
    100_000,
    1 << 20,
    (1 << 31) - 1,
    1 << 31,
    u32::MAX,
];

/// A directory holding a map YAML that names `map.pgm` / `map.png`, plus the files a scenario
/// refers to (robot, ROS map, MovingAI grid).
struct Files {
    dir: tempfile::TempDir,
}

impl Files {
    fn new() -> Files {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("car.toml"), CAR).unwrap();
        std::fs::write(d.join("amr.toml"), TURTLEBOT).unwrap();
        std::fs::write(d.join("small.pgm"), small_pgm(8, 6)).unwrap();
        std::fs::write(
            d.join("small.yaml"),
            "image: small.pgm\nresolution: 0.5\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\n\
             occupied_thresh: 0.65\nfree_thresh: 0.25\n",
        )
        .unwrap();
        std::fs::write(d.join("grid.map"), MOVINGAI).unwrap();
        for (yaml, image) in [("pgm.yaml", "map.pgm"), ("png.yaml", "map.png")] {
            std::fs::write(
                d.join(yaml),
                format!(
                    "image: {image}\nresolution: 0.1\norigin: [2.0, -3.0, 0.0]\nnegate: 0\n\
                     occupied_thresh: 0.65\nfree_thresh: 0.25\nmode: scale\n"
                ),
            )
            .unwrap();
        }
        Files { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Loads `bytes` as the image of a ROS map (`map.pgm` or `map.png`).
    fn load_image(&self, image: &str, bytes: &[u8]) -> Result<(), kinoplan::map::MapError> {
        std::fs::write(self.path(image), bytes).unwrap();
        let yaml = if image.ends_with(".png") {
            "png.yaml"
        } else {
            "pgm.yaml"
        };
        let (grid, _) = load_ros_map(&self.path(yaml))?;
        assert_eq!(grid.cells().len(), grid.width() * grid.height());
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Robot TOML

const ROBOT_INSERTS: &[&str] = &[
    "bogus_key = 1\n",
    "[bogus]\n",
    "[car]\n",
    "[diff_drive]\nwheel_radius_m = 0.1\n",
    "footprint_radius_m = 0.3\n",
    "model = \"diff-drive\"\n",
    "model = \"car\"\n",
    "max_steer_rate_radps = nan\n",
    "footprint_m = [[0, 0], [0, 0], [0, 0]]\n",
    "footprint_m = [[0, 0], [1, 1], [1, 0], [0, 1]]\n",
    "reverse = 1\n",
    "name = \"\"\n",
];

#[test]
fn fuzz_robot_toml() {
    fuzz(
        "robot_toml",
        text_inputs(&[CAR, TURTLEBOT, AMR, CAR_FORWARD], ROBOT_INSERTS),
        |text| {
            robust("Robot::from_toml_str", &text, || {
                Robot::from_toml_str(&text, "fuzz.toml")
            })?;
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// Scenario TOML (with the robot and map files it names)

const SCENARIO_ROS: &str = r#"name = "fuzz"
description = "ros map"
map = "small.yaml"
robot = "car.toml"
start = [0.5, 0.5, 0.0]
goal = [2.0, 1.0, 3.14159]
goal_tolerance = { position_m = 0.05, heading_rad = 0.02 }
allow_unknown = false
[[obstacles]]
polygon_m = [[1, 1], [2, 1], [2, 1.5], [1, 1.5]]
[planner]
heading_bins = 16
"#;

const SCENARIO_MOVINGAI: &str = r#"map = "grid.map"
map_resolution_m = 0.5
robot = "amr.toml"
start = [0.2, 0.2, -3.14159]
goal = [2.2, 1.2, 1.5]
"#;

const SCENARIO_POLYGONS: &str = r#"bounds_m = [0, 0, 30, 20]
robot = "car.toml"
start = [2.0, 3.5, 0.0]
goal = [14.0, 3.2, 3.1416]
[[obstacles]]
polygon_m = [[5, 1], [9, 1], [9, 2.8], [5, 2.8]]
[[obstacles]]
polygon_m = [[15, 10], [16, 12], [14, 12]]
"#;

const SCENARIO_INSERTS: &[&str] = &[
    "bogus = 1\n",
    "[planner]\nbogus = 1\n",
    "[planner]\nheading_bins = 0\n",
    "[planner]\nmax_expansions = -1\n",
    "[[obstacles]]\npolygon_m = [[0, 0], [1, 0], [1, 1]]\n",
    "[[obstacles]]\npolygon_m = [[0, 0], [0, 0], [0, 0]]\n",
    "map_resolution_m = 0.5\n",
    "allow_unknown = true\n",
    "bounds_m = [0, 0, 1e308, 1e308]\n",
    "bounds_m = [5, 5, 1, 1]\n",
    "map = \"grid.map\"\n",
    "map = \"small.yaml\"\n",
    "robot = \"amr.toml\"\n",
    "goal_tolerance = { position_m = -1, heading_rad = nan }\n",
];

#[test]
fn fuzz_scenario_toml() {
    let files = Files::new();
    let base = files.dir.path().to_path_buf();
    fuzz(
        "scenario_toml",
        text_inputs(
            &[SCENARIO_ROS, SCENARIO_MOVINGAI, SCENARIO_POLYGONS],
            SCENARIO_INSERTS,
        ),
        |text| {
            let scenario = robust("Scenario::from_toml_str", &text, || {
                Scenario::from_toml_str(&text, Path::new("fuzz.toml"), &base)
            })?;
            if let Some(s) = scenario {
                robust("PlannerConfig::from_toml_table", &text, || {
                    PlannerConfig::from_toml_table(&s.planner)
                })?;
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// ROS map YAML, PGM and PNG

const MAP_YAML_RAW: &str = "image: \"map image.png\"\nmode: raw\nresolution: 0.025\n\
    origin: [-1e6, 2.5e6, 0]\nnegate: true\noccupied_thresh: 0.9\nfree_thresh: 0.1\n";

const YAML_INSERTS: &[&str] = &[
    "bogus: 1\n",
    "mode: scale\n",
    "mode: 3\n",
    "origin: [1e9, -1e9, 0]\n",
    "origin: [0, 0]\n",
    "? [a]\n: b\n",
    "a: &x [1, 2]\nb: *x\n",
    "resolution: .nan\n",
    "resolution: .inf\n",
    "---\n",
    "image: \"\"\n",
    "negate: 2\n",
];

#[test]
fn fuzz_map_yaml() {
    fuzz(
        "map_yaml",
        text_inputs(&[MAP_YAML, MAP_YAML_RAW], YAML_INSERTS),
        |text| {
            robust("RosMapMeta::parse", &text, || {
                RosMapMeta::parse(&text, "fuzz.yaml")
            })?;
            Ok(())
        },
    );
}

const PGM_INSERTS: &[&str] = &[
    "# comment\n",
    "\n",
    " ",
    "P5 ",
    "P2\n",
    "65536 65536\n",
    "0 ",
];

#[test]
fn fuzz_pgm_bytes() {
    let files = Files::new();
    fuzz(
        "pgm_bytes",
        inputs(
            vec![small_pgm(8, 6), small_pgm(1, 1), ascii_pgm(), pgm16()],
            PGM_INSERTS,
        ),
        |bytes| {
            let parsed = robust("parse_pgm", &bytes, || parse_pgm(&bytes, "fuzz.pgm"))?;
            if let Some((w, h, _, samples)) = parsed {
                prop_assert_eq!(samples.len(), w * h);
            }
            robust("load_ros_map (PGM)", &bytes, || {
                files.load_image("map.pgm", &bytes)
            })?;
            Ok(())
        },
    );
}

#[derive(Debug, Clone)]
enum PngEdit {
    /// A generic mutation, with the chunk CRCs recomputed afterwards or not.
    Bytes(Mutation, bool),
    /// New IHDR width and height (CRC fixed).
    Size(u32, u32),
}

#[test]
fn fuzz_png_bytes() {
    let files = Files::new();
    let edit = prop_oneof![
        4 => (crate::common::fuzz::mutation(), any::<bool>()).prop_map(|(m, f)| PngEdit::Bytes(m, f)),
        1 => (prop::sample::select(HUGE_U32), prop::sample::select(HUGE_U32))
            .prop_map(|(w, h)| PngEdit::Size(w, h)),
    ];
    let mutated = (
        prop::sample::select(png_seeds()),
        prop::collection::vec(edit, 1..5),
    )
        .prop_map(|(mut b, edits)| {
            for e in &edits {
                match e {
                    PngEdit::Bytes(m, fix) => {
                        apply(&mut b, m, &[]);
                        if *fix {
                            fix_png_crcs(&mut b);
                        }
                    }
                    PngEdit::Size(w, h) => set_png_size(&mut b, *w, *h),
                }
            }
            b
        });
    let strategy = prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..128).prop_map(|mut b| {
            let mut v = b"\x89PNG\r\n\x1a\n".to_vec();
            v.append(&mut b);
            v
        }),
        6 => mutated,
    ];
    fuzz("png_bytes", strategy, |bytes| {
        robust("load_ros_map (PNG)", &bytes, || {
            files.load_image("map.png", &bytes)
        })?;
        Ok(())
    });
}

// ---------------------------------------------------------------------------------------------
// MovingAI grids

const MOVINGAI: &str = "type octile\nheight 4\nwidth 5\nmap\n.....\n.@@..\n..T..\nGS.WO\n";
const MOVINGAI_CRLF: &str = "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@.\r\n...\r\n\r\n";
const MOVINGAI_INSERTS: &[&str] = &[
    "height 3\n",
    "width 9\n",
    "height 7000\nwidth 7000\n",
    "type octile\n",
    "map\n",
    "\r\n",
    "@@@@@\n",
    "x\n",
];

#[test]
fn fuzz_movingai_map() {
    let resolutions = [0.5, 1.0, 0.0, -1.0, f64::NAN, f64::INFINITY, 1e-300, 1e300];
    fuzz(
        "movingai_map",
        (
            text_inputs(&[MOVINGAI, MOVINGAI_CRLF], MOVINGAI_INSERTS),
            prop::sample::select(resolutions.to_vec()),
        ),
        |(text, res)| {
            let input = (&text, res);
            let grid = robust("parse_movingai", &input, || {
                parse_movingai(&text, res, "fuzz.map")
            })?;
            if let Some(g) = grid {
                prop_assert_eq!(g.cells().len(), g.width() * g.height());
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// TPCAP cases

const TPCAP: &str = "0,0,0,10,5,1.57,2,4,3,1,1,2,1,2,2,1,2,5,5,6,5,5.5,6\n";
const TPCAP_SPACED: &str = "1.5, -2.0, 3.14159, 20, 4, -1.2, 1, 4,\n 5, 5, 8, 5, 8, 7, 5, 7\n";
const TPCAP_INSERTS: &[&str] = &[",", "\n", "1e308,", "-1e308,", "NaN,", "0,", "3,", "1e6,"];

#[test]
fn fuzz_tpcap_csv() {
    fuzz(
        "tpcap_csv",
        text_inputs(&[TPCAP, TPCAP_SPACED], TPCAP_INSERTS),
        |text| {
            let case = robust("parse_tpcap_case", &text, || parse_tpcap_case(&text))?;
            if let Some(c) = case {
                robust("TpcapCase::world", &text, || c.world())?;
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// Path files (JSON, nav_msgs/Path JSON, CSV)

const PATH_JSON: &str = r#"[{"x_m": 1.0, "y_m": 2.0, "theta_rad": 0.0, "t_s": 0.0},
 {"x_m": 1.5, "y_m": 2.0, "theta_rad": 0.0, "t_s": 1.0},
 {"x_m": 2.0, "y_m": 2.1, "theta_rad": 0.3, "t_s": 2.5}]"#;

const PATH_RECORD: &str = r#"{"schema": "kinoplan/evidence/v1", "path": [
 {"x_m": 0, "y_m": 0, "theta_rad": 0, "s_m": 0, "kappa_per_m": 0, "motion": "forward"},
 {"x_m": 0, "y_m": 0, "theta_rad": 1.5, "s_m": 0, "kappa_per_m": null, "motion": "rotate"},
 {"x_m": 0, "y_m": -1, "theta_rad": 1.5, "s_m": 1, "kappa_per_m": 0, "motion": "reverse"}]}"#;

const NAV_PATH: &str = r#"{"header": {"stamp": {"sec": 10, "nanosec": 0}, "frame_id": "map"},
 "poses": [
  {"header": {"stamp": {"sec": 10, "nanosec": 0}},
   "pose": {"position": {"x": 1.0, "y": 2.0, "z": 0.0},
            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}},
  {"header": {"stamp": {"secs": 10, "nsecs": 500000000}},
   "pose": {"position": {"x": 1.5, "y": 2.0, "z": 0.0},
            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0998, "w": 0.995}}},
  {"header": {"stamp": 11.25},
   "pose": {"position": {"x": 2.0, "y": 2.1, "z": 0.0},
            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}}]}"#;

const JSON_INSERTS: &[&str] = &[
    "\"bogus\": 1, ",
    "{",
    "[",
    "null, ",
    "{\"x_m\": 1e308, \"y_m\": -1e308, \"theta_rad\": 1e308},\n",
    "\"t_s\": \"1\", ",
    "\"poses\": [], ",
    "\"path\": {}, ",
    "\"stamp\": {\"sec\": 1e308, \"nanosec\": -1e308}, ",
    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
];

#[test]
fn fuzz_path_json() {
    fuzz(
        "path_json",
        text_inputs(&[PATH_JSON, PATH_RECORD, NAV_PATH], JSON_INSERTS),
        |text| {
            robust("parse_path_json", &text, || parse_path_json(&text))?;
            let any = robust("parse_path_any_json", &text, || parse_path_any_json(&text))?;
            if let Some(poses) = any {
                prop_assert!(poses.iter().all(|p| p.pose.is_finite()));
            }
            Ok(())
        },
    );
}

const PATH_CSV: &str = "x_m,y_m,theta_rad\n0,0,0\n0.5,0,0\n1.0,0.1,0.2\n";
const PATH_CSV_TIMED: &str = "\u{feff}x_m, y_m, theta_rad, t_s\n# comment\n0,0,3.14159,0\n\n\
    -0.5,0,3.14159,1.5\n-1,0.0,-3.14159,3\n";
const CSV_INSERTS: &[&str] = &[
    "# c\n",
    "x_m,y_m,theta_rad\n",
    ",,\n",
    "\u{feff}",
    "1,2,3,4,5\n",
    "1e308,-1e308,1e308\n",
    "\r\n",
    "\"1\",\"2\",\"3\"\n",
];

#[test]
fn fuzz_path_csv() {
    fuzz(
        "path_csv",
        text_inputs(&[PATH_CSV, PATH_CSV_TIMED], CSV_INSERTS),
        |text| {
            let poses = robust("parse_path_csv", &text, || parse_path_csv(&text))?;
            if let Some(poses) = poses {
                prop_assert!(poses.iter().all(|p| p.pose.is_finite()));
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// Commands CSV (and the rollout of what parses)

const WHEELS_CSV: &str = "t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n0.5,1,-1\n1.0,0,0\n";
const STEER_CSV: &str = "# car\nt_s, v_mps, steer_rad\n0, 1.0, 0.2\n0.25, -0.5, -0.5\n0.5,0,0\n";

#[test]
fn fuzz_commands_csv() {
    let robots = [turtlebot(), car()];
    fuzz(
        "commands_csv",
        text_inputs(&[WHEELS_CSV, STEER_CSV], CSV_INSERTS),
        |text| {
            let commands = robust("parse_commands_csv", &text, || parse_commands_csv(&text))?;
            if let Some(commands) = commands {
                for robot in &robots {
                    robust("rollout", &text, || {
                        rollout(
                            robot,
                            Pose2::new(1.0, 2.0, 0.5),
                            &commands,
                            &RolloutOptions::default(),
                        )
                    })?;
                }
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// Bench panels (JSON Lines)

const PANEL: &str = r#"{"schema":"kinoplan/panel/v1","description":"fuzz","generator":{"map":"m.yaml","robot":"r.toml","pairs":2,"seed":7,"min_distance_m":1.0,"attempts":9}}
{"id":"p0","map":"office.yaml","robot":"amr.toml","start":[1.0,2.0,0.0],"goal":[8.0,3.0,1.57]}
{"id":"p1","map":"den520d.map","map_resolution_m":0.5,"robot":"car.toml","start":[1,2,3],"goal":[4,5,6],"goal_tolerance":{"position_m":0.1,"heading_rad":0.1},"allow_unknown":true}

{"id":"s0","scenario":"parking.toml"}
{"id":"c1","scenario":"Case1.csv","robot":"tpcap-car.toml","start":[0,0,0]}
"#;

const PANEL_INSERTS: &[&str] = &[
    "{\"schema\":\"kinoplan/panel/v1\"}\n",
    "{\"id\":\"x\",\"bogus\":1}\n",
    "{\"scenario\":\"a.toml\",\"map\":\"b.yaml\"}\n",
    "{\"map\":\"b.yaml\",\"robot\":\"r.toml\",\"start\":[1e308,0,0],\"goal\":[0,0,0]}\n",
    "{}\n",
    "\n",
    "[1,2,3]\n",
];

#[test]
fn fuzz_panel_jsonl() {
    fuzz(
        "panel_jsonl",
        text_inputs(&[PANEL], PANEL_INSERTS),
        |text| {
            let panel = robust("Panel::parse", &text, || Panel::parse(&text, "fuzz.jsonl"))?;
            if let Some(p) = panel {
                prop_assert!(!p.problems.is_empty());
                // What parses serialises and parses back to the same panel.
                let back = Panel::parse(&p.to_jsonl(), "back.jsonl");
                prop_assert_eq!(back.as_ref().ok(), Some(&p), "{:?}", back);
            }
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// Nav2 footprint strings

const FOOTPRINT: &str = "[[0.5, 0.3], [-0.5, 0.3], [-0.5, -0.3], [0.5, -0.3]]";

#[test]
fn fuzz_nav2_footprint() {
    fuzz(
        "nav2_footprint",
        text_inputs(
            &[FOOTPRINT, "[[0,0],[1,0],[1,1],[0,0]]"],
            &["[", "]", ",", "[0.1, 0.2], "],
        ),
        |text| {
            robust("ros::parse_footprint", &text, || {
                kinoplan::ros::parse_footprint(&text)
            })?;
            Ok(())
        },
    );
}

// ---------------------------------------------------------------------------------------------
// Regression tests: every crash found by the targets above, with its exact input.

/// The error is one non-empty line that contains every `needle`.
fn assert_one_line(err: impl std::fmt::Display, needles: &[&str]) {
    let msg = err.to_string();
    assert!(
        !msg.trim().is_empty() && !msg.contains('\n') && !msg.contains('\r'),
        "not one line: {msg:?}"
    );
    for n in needles {
        assert!(msg.contains(n), "{msg:?} lacks {n:?}");
    }
}

#[test]
fn regression_yaml_block_scalar_in_message() {
    // A YAML document that is a multi-line string was echoed as a block scalar.
    let e = RosMapMeta::parse("a\n\na", "fuzz.yaml").unwrap_err();
    assert_one_line(e, &["fuzz.yaml", "expected a mapping of map_server keys"]);
}

#[test]
fn regression_movingai_header_line_with_carriage_return() {
    let e = parse_movingai("\0\r\0", 1.0, "fuzz.map").unwrap_err();
    assert_one_line(e, &["line 1", "\\r", "unexpected header line"]);
}

#[test]
fn regression_path_csv_header_with_carriage_return() {
    let e = parse_path_csv("\u{e}\r\u{e}").unwrap_err();
    assert_one_line(e, &["line 1", "\\r", "is not `x_m,y_m,theta_rad`"]);
}

#[test]
fn regression_commands_csv_header_with_carriage_return() {
    let e = parse_commands_csv("\0\r\0").unwrap_err();
    assert_one_line(e, &["header `\\u{0}\\r\\u{0}`"]);
    let e = parse_commands_csv("t_s,v_mps,steer_rad\n0,1\r2,0\n").unwrap_err();
    assert_one_line(e, &["line 2", "`1\\r2` is not a number"]);
}

#[test]
fn regression_toml_key_with_carriage_return() {
    let e = Robot::from_toml_str("\u{e}\r\0=", "fuzz.toml").unwrap_err();
    assert_one_line(e, &["fuzz.toml: line 1", "\\r"]);
    let dir = tempfile::tempdir().unwrap();
    let e =
        Scenario::from_toml_str("\u{e}\r\u{e}=", Path::new("fuzz.toml"), dir.path()).unwrap_err();
    assert_one_line(e, &["fuzz.toml: line 1", "\\r"]);
}

#[test]
fn regression_panel_unknown_key_with_escaped_newline() {
    let text = "{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"a.map\",\"map_res\\n_m\":0.5}\n";
    let e = Panel::parse(text, "fuzz.jsonl").unwrap_err();
    assert_one_line(e, &["fuzz.jsonl: line 2", "unknown field `map_res\\n_m`"]);
}

#[test]
fn regression_panel_header_schema_with_escaped_newline() {
    // Found in CI-style reruns: the header's schema value was echoed with its decoded newline.
    let text = "{\"schema\":\"kinopla\\n/panel/v1\"}\n{\"id\":\"s0\",\"scenario\":\"p.toml\"}\n";
    let e = Panel::parse(text, "fuzz.jsonl").unwrap_err();
    assert_one_line(
        e,
        &[
            "fuzz.jsonl: the first line must be the header",
            "kinopla\\n/panel/v1",
        ],
    );
}

#[test]
fn regression_path_json_unknown_key_with_escaped_newline() {
    let e = parse_path_json(r#"[{"x_m": 0, "y_m": 0, "theta_rad": 0, "a\nb": 1}]"#).unwrap_err();
    assert_one_line(e, &["sample 0", "unknown key `a\\nb`"]);
}

#[test]
fn regression_rollout_huge_time_span() {
    // A command time of 1e300 asked for 1e302 samples of 0.01 s (the first fuzz run hung and
    // ran out of memory here); now refused before anything is allocated.
    let commands = parse_commands_csv("t_s,v_mps,steer_rad\n0,1,0\n1e300,0,0\n").unwrap();
    let e = rollout(
        &car(),
        Pose2::new(0.0, 0.0, 0.0),
        &commands,
        &RolloutOptions::default(),
    )
    .unwrap_err();
    assert_one_line(e, &["the commands span 1e300 s", "5000000 samples"]);
    // At the limit (5e6 steps of 1 s) refused; a short span rolls out, one sample a step.
    let one_s = RolloutOptions {
        dt_s: 1.0,
        ..RolloutOptions::default()
    };
    let commands = parse_commands_csv("t_s,v_mps,steer_rad\n0,1,0\n5000000,0,0\n").unwrap();
    let e = rollout(&car(), Pose2::new(0.0, 0.0, 0.0), &commands, &one_s).unwrap_err();
    assert_one_line(e, &["the commands span 5e6 s, 5e6 steps"]);
    let commands = parse_commands_csv("t_s,v_mps,steer_rad\n0,1,0\n1000,0,0\n").unwrap();
    let r = rollout(&car(), Pose2::new(0.0, 0.0, 0.0), &commands, &one_s).unwrap();
    assert_eq!(r.samples.len(), 1001);
}

#[test]
fn regression_movingai_huge_header_is_truncated_not_allocated() {
    // 7000 x 7000 is within the size limit, but the file holds one row: the error comes before
    // any grid-sized allocation (the cells are now allocated as rows are read).
    let text = format!(
        "type octile\nheight 7000\nwidth 7000\nmap\n{}\n",
        ".".repeat(7000)
    );
    let e = parse_movingai(&text, 1.0, "big.map").unwrap_err();
    assert_one_line(
        e,
        &[
            "big.map",
            "1 rows",
            "truncated: the header's height is 7000",
        ],
    );
    // Row order survives the new allocation: the file's last row is grid row 0.
    let g = parse_movingai("height 2\nwidth 3\nmap\n@..\n..T\n", 1.0, "m.map").unwrap();
    use kinoplan::map::Cell::{Free, Occupied};
    assert_eq!(g.cells(), &[Free, Free, Occupied, Occupied, Free, Free]);
}

#[test]
fn regression_pgm_huge_header_is_truncated_not_allocated() {
    let e = parse_pgm(b"P5 7000 7000 255\n\x00", "big.pgm").unwrap_err();
    assert_one_line(
        e,
        &[
            "truncated PGM",
            "7000 x 7000 x 1 bytes = 49000000",
            "file has 1",
        ],
    );
    let e = parse_pgm(b"P2 7000 7000 255\n0 1 2", "big.pgm").unwrap_err();
    assert_one_line(e, &["truncated P2 PGM", "49000000 samples, file has 3"]);
}

#[test]
fn regression_scenario_file_name_with_carriage_return() {
    // Found by the 100k campaign: `robot = "ca\r.toml"` was echoed raw in the read error. The
    // same holds for map file names and every value echoed from the scenario.
    let files = Files::new();
    let base = files.dir.path();
    let text = SCENARIO_POLYGONS.replace("robot = \"car.toml\"", "robot = \"ca\\r.toml\"");
    let e = Scenario::from_toml_str(&text, Path::new("fuzz.toml"), base).unwrap_err();
    assert_one_line(e, &["cannot read robot file", "ca\\r.toml"]);
    let text = SCENARIO_ROS.replace("map = \"small.yaml\"", "map = \"sm\\nall.yaml\"");
    let e = Scenario::from_toml_str(&text, Path::new("fuzz.toml"), base).unwrap_err();
    assert_one_line(e, &["cannot read map file", "sm\\nall.yaml"]);
    let text = SCENARIO_ROS.replace("map = \"small.yaml\"", "map = \"small\\r.png\"");
    let e = Scenario::from_toml_str(&text, Path::new("fuzz.toml"), base).unwrap_err();
    assert_one_line(e, &["`map` = small\\r.png", "expected a ROS map YAML"]);
}
