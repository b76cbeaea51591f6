//! Every input the CLI reads, malformed in every way we could think of, in one table.
//!
//! Each row runs the real binary in a fresh directory holding a set of good inputs (robot,
//! map, scenario, paths, commands, batch, panel, TPCAP case) with the row's files written
//! over them, and asserts: exit code exactly 2 (never a panic, never a hang: each child is
//! killed after 20 s), stderr is one non-empty line of at most 400 bytes that names the file
//! (or flag) at fault and the problem, no temporary output file is left behind, the files the row lists are
//! unchanged (byte for byte) and the outputs it lists are absent.
//!
//! The narrower suites (cli_robot_files.rs, cli_rollout.rs, cli_check.rs, cli_plan.rs,
//! cli_steer.rs, cli_render.rs, cli_bench.rs, cli_profile.rs, map.rs) test the good paths
//! and some of these errors in depth; this table is the one place that covers every format.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TIMEOUT: Duration = Duration::from_secs(20);

const AMR: &str = include_str!("../../maps/robots/turtlebot3-burger.toml");
const CAR: &str = include_str!("../../maps/robots/compact-car.toml");

/// A 40 x 40 P5 image (0.25 m cells: a 10 m x 10 m room) with a one-cell wall around it.
fn room_pgm() -> Vec<u8> {
    let mut v = b"P5\n40 40\n255\n".to_vec();
    for r in 0..40 {
        for c in 0..40 {
            let wall = r == 0 || c == 0 || r == 39 || c == 39;
            v.push(if wall { 0 } else { 254 });
        }
    }
    v
}

fn yaml(image: &str, resolution: &str) -> String {
    format!(
        "image: {image}\nresolution: {resolution}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.25\n"
    )
}

fn scenario(map: &str, extra: &str) -> String {
    format!(
        "map = \"{map}\"\nrobot = \"robot.toml\"\nstart = [2.0, 2.0, 0.0]\ngoal = [3.0, 2.0, 0.0]\n{extra}"
    )
}

fn movingai(h: usize, w: usize, rows: &[&str]) -> String {
    format!(
        "type octile\nheight {h}\nwidth {w}\nmap\n{}\n",
        rows.join("\n")
    )
}

const PATH_JSON: &str =
    r#"[{"x_m":2.0,"y_m":2.0,"theta_rad":0.0},{"x_m":3.0,"y_m":2.0,"theta_rad":0.0}]"#;
const PATH_CSV: &str = "x_m,y_m,theta_rad\n2,2,0\n3,2,0\n";
const CMDS: &str = "t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n1,1,1\n";
const BATCH: &str = "{\"model\":\"dubins\",\"radius_m\":1.0,\"from\":[0,0,0],\"to\":[4,0,0]}\n";
const PANEL: &str = "{\"schema\":\"kinoplan/panel/v1\"}\n\
    {\"id\":\"a\",\"map\":\"map.yaml\",\"robot\":\"robot.toml\",\"start\":[2,2,0],\"goal\":[3,2,0]}\n";
/// A TPCAP case: start, goal, one square obstacle.
const CASE: &str = "0,0,0,10,0,0,1,4,4,4,6,4,6,6,4,6\n";

/// The good inputs every row starts from.
fn base_files() -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("robot.toml", AMR.into()),
        ("car.toml", CAR.into()),
        ("map.pgm", room_pgm()),
        ("map.yaml", yaml("map.pgm", "0.25").into()),
        ("scen.toml", scenario("map.yaml", "").into()),
        ("path.json", PATH_JSON.into()),
        ("path.csv", PATH_CSV.into()),
        ("cmds.csv", CMDS.into()),
        ("batch.jsonl", BATCH.into()),
        ("panel.jsonl", PANEL.into()),
        ("case.csv", CASE.into()),
    ]
}

/// A PNG with the given IHDR size and one IDAT chunk of `idat` (CRCs computed).
fn png_with(width: u32, height: u32, idat: &[u8]) -> Vec<u8> {
    fn crc32(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
        out.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        out.extend(&body);
        out.extend(crc32(&body).to_be_bytes());
    }
    let mut v = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]); // 8-bit greyscale
    chunk(&mut v, b"IHDR", &ihdr);
    chunk(&mut v, b"IDAT", idat);
    chunk(&mut v, b"IEND", &[]);
    v
}

/// A real 4 x 4 greyscale PNG.
fn good_png() -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 4, 4);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().expect("png header");
        w.write_image_data(&[254; 16]).expect("png data");
    }
    out
}

/// One row of the table.
struct Row {
    /// Arguments after `kinoplan`; paths are relative to the row's directory.
    args: Vec<String>,
    /// Files written over the base files (`name/` makes a directory, an empty name list
    /// entry with `None` content removes the file).
    files: Vec<(String, Option<Vec<u8>>)>,
    /// Substrings the one-line message must contain (the first names the file or flag).
    expect: Vec<String>,
    /// Files that must be byte-identical afterwards.
    unchanged: Vec<String>,
    /// Paths that must not exist afterwards.
    absent: Vec<String>,
}

fn row(args: &str, expect: &[&str]) -> Row {
    Row {
        args: args.split_whitespace().map(String::from).collect(),
        files: Vec::new(),
        expect: expect.iter().map(|s| s.to_string()).collect(),
        unchanged: Vec::new(),
        absent: Vec::new(),
    }
}

impl Row {
    fn file(mut self, name: &str, bytes: impl Into<Vec<u8>>) -> Self {
        self.files.push((name.to_string(), Some(bytes.into())));
        self
    }
    fn dir(mut self, name: &str) -> Self {
        self.files.push((format!("{name}/"), None));
        self
    }
    fn remove(mut self, name: &str) -> Self {
        self.files.push((name.to_string(), None));
        self
    }
    fn unchanged(mut self, names: &[&str]) -> Self {
        self.unchanged.extend(names.iter().map(|s| s.to_string()));
        self
    }
    fn absent(mut self, names: &[&str]) -> Self {
        self.absent.extend(names.iter().map(|s| s.to_string()));
        self
    }
    /// An argument that contains spaces or is empty.
    fn arg(mut self, a: &str) -> Self {
        self.args.push(a.to_string());
        self
    }
}

const NOT_UTF8: &[u8] = b"name = \"\xff\xfe\"\n";

fn rows() -> Vec<Row> {
    let robot_rows: Vec<(&str, String, &[&str])> = vec![
        ("empty", String::new(), &["missing"]),
        (
            "truncated",
            "name = \"x\"\nmodel = \"diff-dr".into(),
            &["line 2"],
        ),
        (
            "wrong type",
            AMR.replace("wheel_radius_m = 0.033", "wheel_radius_m = \"big\""),
            &["wheel_radius_m"],
        ),
        (
            "nan",
            AMR.replace("wheel_radius_m = 0.033", "wheel_radius_m = nan"),
            &["wheel_radius_m"],
        ),
        (
            "inf",
            AMR.replace("track_width_m = 0.160", "track_width_m = inf"),
            &["track_width_m"],
        ),
        (
            "negative",
            AMR.replace("track_width_m = 0.160", "track_width_m = -0.16"),
            &["track_width_m"],
        ),
        (
            "zero",
            AMR.replace("wheel_radius_m = 0.033", "wheel_radius_m = 0.0"),
            &["wheel_radius_m"],
        ),
        ("unknown key", format!("colour = 1\n{AMR}"), &["colour"]),
        (
            "footprint too few",
            AMR.replace(
                "footprint_radius_m = 0.105",
                "footprint_m = [[0, 0], [1, 0]]",
            ),
            &["footprint_m"],
        ),
        (
            "footprint nan",
            AMR.replace(
                "footprint_radius_m = 0.105",
                "footprint_m = [[0, 0], [1, nan], [0, 1]]",
            ),
            &["footprint_m"],
        ),
        (
            "footprint zero radius",
            AMR.replace("footprint_radius_m = 0.105", "footprint_radius_m = 0.0"),
            &["footprint_radius_m"],
        ),
    ];
    let mut rows = Vec::new();
    for (what, text, expect) in robot_rows {
        let mut e = vec!["robot.toml"];
        e.extend(expect.iter().copied());
        let _ = what;
        rows.push(row("profile --robot robot.toml --path path.json", &e).file("robot.toml", text));
    }
    rows.extend([
        row(
            "profile --robot robot.toml --path path.json",
            &["robot.toml", "UTF-8"],
        )
        .file("robot.toml", NOT_UTF8),
        row(
            "profile --robot robot.toml --path path.json",
            &["robot.toml", "directory"],
        )
        .remove("robot.toml")
        .dir("robot.toml"),
        row(
            "profile --robot nothere.toml --path path.json",
            &["nothere.toml"],
        ),
        row("plan scen.toml", &["robot.toml", "wheel_radius_m"]).file(
            "robot.toml",
            AMR.replace("wheel_radius_m = 0.033", "wheel_radius_m = -1.0"),
        ),
        row("plan scen.toml", &["robot.toml", "UTF-8"]).file("robot.toml", NOT_UTF8),
        row(
            "rollout --robot robot.toml --commands cmds.csv",
            &["robot.toml", "colour"],
        )
        .file("robot.toml", format!("colour = 1\n{AMR}")),
    ]);

    // Scenario TOML.
    let scen = |text: String, expect: &[&str]| {
        let mut e = vec!["scen.toml"];
        e.extend(expect.iter().copied());
        row("plan scen.toml", &e).file("scen.toml", text)
    };
    rows.extend([
        scen(String::new(), &["missing"]),
        scen("map = \"map.yaml\"\nstart = [1, 2".into(), &["line 2"]),
        scen(
            scenario("map.yaml", "").replace("start = [2.0, 2.0, 0.0]", "start = \"here\""),
            &["start"],
        ),
        scen(
            scenario("map.yaml", "").replace("start = [2.0, 2.0, 0.0]", "start = [2.0, 2.0]"),
            &["start"],
        ),
        scen(
            scenario("map.yaml", "").replace("start = [2.0, 2.0, 0.0]", "start = [nan, 2.0, 0.0]"),
            &["start"],
        ),
        scen(
            scenario("map.yaml", "").replace("goal = [3.0, 2.0, 0.0]", "goal = [inf, 2.0, 0.0]"),
            &["goal"],
        ),
        scen(scenario("map.yaml", "colour = 1\n"), &["colour"]),
        scen(
            scenario("map.yaml", "goal_tolerance = { position_m = -1.0, heading_rad = 0.1 }\n"),
            &["goal_tolerance.position_m"],
        ),
        scen(scenario("map.txt", ""), &["map.txt"]),
        row("plan scen.toml", &["scen.toml", "`map` = \"nomap.yaml\"", "No such file"])
            .file("scen.toml", scenario("nomap.yaml", "")),
        row("plan scen.toml", &["scen.toml", "`robot` = \"norobot.toml\"", "No such file"]).file(
            "scen.toml",
            scenario("map.yaml", "").replace("robot = \"robot.toml\"", "robot = \"norobot.toml\""),
        ),
        scen(scenario("map.yaml", "map_resolution_m = 1.0\n"), &["map_resolution_m"]),
        scen(scenario("map.yaml", "[planner]\nturbo = 1\n"), &["turbo"]),
        scen(
            scenario("map.yaml", "[planner]\nheuristic_weight = nan\n"),
            &["heuristic_weight"],
        ),
        scen(
            scenario("map.yaml", "[planner]\nmax_expansions = -5\n"),
            &["max_expansions"],
        ),
        scen(
            "bounds_m = [0, 0, -5, 5]\nrobot = \"robot.toml\"\nstart = [1, 1, 0]\ngoal = [2, 1, 0]\n"
                .into(),
            &["bounds_m"],
        ),
        // A polygon-only world a billion metres wide: the search grid would not fit.
        scen(
            "bounds_m = [0, 0, 1e9, 1e9]\nrobot = \"robot.toml\"\nstart = [1, 1, 0]\ngoal = [2, 1, 0]\n"
                .into(),
            &["cells", "--max-map-cells"],
        ),
        // A small grid of huge cells: the search grid (at most 0.5 m cells) would not fit.
        row("plan scen.toml", &["scen.toml", "cells", "--max-map-cells"])
            .file("scen.toml", scenario("g.map", "map_resolution_m = 10000.0\n"))
            .file("g.map", movingai(2, 2, &["..", ".."])),
        row("plan scen.toml", &["scen.toml", "UTF-8"]).file("scen.toml", NOT_UTF8),
        row("plan scen.toml", &["scen.toml", "directory"]).remove("scen.toml").dir("scen.toml"),
        row("plan nothere.toml", &["nothere.toml"]),
        row("check --scenario scen.toml --path path.json", &["scen.toml", "colour"])
            .file("scen.toml", scenario("map.yaml", "colour = 1\n")),
        row("bench scen.toml", &["scen.toml", "colour"])
            .file("scen.toml", scenario("map.yaml", "colour = 1\n")),
    ]);

    // Map YAML, through a scenario, `render --map` and `check --map`.
    let map_yaml = |text: String, expect: &[&str]| {
        let mut e = vec!["map.yaml"];
        e.extend(expect.iter().copied());
        row("plan scen.toml", &e).file("map.yaml", text)
    };
    rows.extend([
        map_yaml(String::new(), &["yaml"]),
        map_yaml("image: map.pgm\nresolution: [".into(), &["yaml"]),
        map_yaml(yaml("map.pgm", "fine"), &["resolution"]),
        map_yaml(yaml("map.pgm", ".nan"), &["resolution"]),
        map_yaml(yaml("map.pgm", ".inf"), &["resolution"]),
        map_yaml(yaml("map.pgm", "-0.05"), &["resolution"]),
        map_yaml(yaml("map.pgm", "0"), &["resolution"]),
        map_yaml(
            format!("{}colour: red\n", yaml("map.pgm", "0.25")),
            &["colour"],
        ),
        map_yaml(
            yaml("map.pgm", "0.25").replace("origin: [0.0, 0.0, 0.0]", "origin: [0.0, 0.0]"),
            &["origin"],
        ),
        map_yaml(
            yaml("map.pgm", "0.25").replace("origin: [0.0, 0.0, 0.0]", "origin: [0.0, .nan, 0.0]"),
            &["origin[1]"],
        ),
        map_yaml(
            yaml("map.pgm", "0.25").replace("origin: [0.0, 0.0, 0.0]", "origin: [0.0, 0.0, 0.5]"),
            &["origin[2]"],
        ),
        map_yaml(
            yaml("map.pgm", "0.25").replace("free_thresh: 0.25", "free_thresh: 0.9"),
            &["free_thresh"],
        ),
        map_yaml(
            yaml("map.pgm", "0.25").replace("negate: 0", "negate: maybe"),
            &["negate"],
        ),
        map_yaml(
            format!("{}mode: fancy\n", yaml("map.pgm", "0.25")),
            &["mode"],
        ),
        row("plan scen.toml", &["missing.pgm", "No such file"])
            .file("map.yaml", yaml("missing.pgm", "0.25")),
        row("plan scen.toml", &["img.pgm", "directory"])
            .file("map.yaml", yaml("img.pgm", "0.25"))
            .dir("img.pgm"),
        row("plan scen.toml", &["map.yaml", "UTF-8"]).file("map.yaml", NOT_UTF8),
        row("plan scen.toml", &["map.yaml", "directory"])
            .remove("map.yaml")
            .dir("map.yaml"),
        // A nanometre resolution over a real image: a 40 nm world; the start lies outside.
        map_yaml(yaml("map.pgm", "1e-9"), &["resolution", "0.0001 m"]),
        map_yaml(yaml("map.pgm", "1e9"), &["resolution", "10000 m"]),
        row("render --map map.yaml", &["map.yaml", "colour"]).file(
            "map.yaml",
            format!("{}colour: red\n", yaml("map.pgm", "0.25")),
        ),
        row(
            "check --robot robot.toml --map map.yaml --path path.json",
            &["map.yaml", "resolution"],
        )
        .file("map.yaml", yaml("map.pgm", "-1")),
        row(
            "check --robot robot.toml --map map.yaml --map-resolution-m 1 --path path.json",
            &["--map-resolution-m", "map.yaml"],
        ),
        row("render --map map.txt", &["map.txt", "expected"]).file("map.txt", "x"),
    ]);

    // PGM images (P5 and P2).
    let pgm = |bytes: Vec<u8>, expect: &[&str]| {
        let mut e = vec!["map.pgm"];
        e.extend(expect.iter().copied());
        row("plan scen.toml", &e).file("map.pgm", bytes)
    };
    let mut truncated = room_pgm();
    truncated.truncate(500);
    let mut long = room_pgm();
    long.extend([0; 7]);
    rows.extend([
        pgm(Vec::new(), &["unsupported image format"]),
        pgm(
            b"P6\n2 2\n255\n\0\0\0\0".to_vec(),
            &["unsupported image format"],
        ),
        pgm(b"GIF89a".to_vec(), &["unsupported image format"]),
        pgm(
            b"P5\n1000000 1000000\n255\n\0".to_vec(),
            &["1000000 x 1000000", "TB", "--max-map-cells"],
        ),
        pgm(
            b"P5\n60000 60000\n255\n\0".to_vec(),
            &["60000 x 60000", "GB", "--max-map-cells"],
        ),
        pgm(b"P5\n99999999999999999999999 2\n255\n".to_vec(), &["width"]),
        pgm(b"P5\n0 10\n255\n".to_vec(), &["0 x 10"]),
        pgm(b"P5\n-3 10\n255\n".to_vec(), &["width"]),
        pgm(b"P5\n10".to_vec(), &["height"]),
        pgm(b"P5\n# only a comment\n".to_vec(), &["width"]),
        pgm(truncated, &["truncated"]),
        pgm(long, &["longer"]),
        pgm(b"P5\n2 2\n0\n\0\0\0\0".to_vec(), &["maxval"]),
        pgm(b"P5\n2 2\n70000\n\0\0\0\0".to_vec(), &["maxval"]),
        pgm(b"P5\n2 2\n255".to_vec(), &["maxval"]),
        pgm(b"P2\n2 2\n255\n0 1 2\n".to_vec(), &["truncated"]),
        pgm(b"P2\n2 2\n255\n0 1 2 x\n".to_vec(), &["\"x\""]),
        pgm(b"P2\n2 2\n255\n0 1 2 300\n".to_vec(), &["maxval"]),
        pgm(b"P2\n2 2\n255\n0 1 2 3 4\n".to_vec(), &["more samples"]),
        pgm(b"P2\n2 2\n255\n0 1 \xff 3\n".to_vec(), &["not text"]),
        pgm(
            b"P2\n100000 100000\n255\n0\n".to_vec(),
            &["100000 x 100000", "--max-map-cells"],
        ),
        // A limit set by flag refuses the real image.
        row(
            "plan scen.toml --max-map-cells 1000",
            &["map.pgm", "40 x 40", "1000"],
        ),
        row(
            "render --map map.yaml --max-map-cells 100",
            &["map.pgm", "40 x 40", "100"],
        ),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --max-map-cells 100",
            &["map.pgm", "40 x 40", "100"],
        ),
        row(
            "bench scen.toml --max-map-cells 100",
            &["map.pgm", "40 x 40", "100"],
        ),
        row(
            "bench --panel panel.jsonl --max-map-cells 100",
            &["map.pgm", "40 x 40", "100"],
        ),
    ]);

    // PNG images.
    let png_row = |bytes: Vec<u8>, expect: &[&str]| {
        let mut e = vec!["map.png"];
        e.extend(expect.iter().copied());
        row("plan scen.toml", &e)
            .file("map.yaml", yaml("map.png", "0.25"))
            .file("map.png", bytes)
    };
    let mut cut = good_png();
    cut.truncate(cut.len() - 20);
    let mut bad_crc = good_png();
    bad_crc[20] ^= 0xff;
    rows.extend([
        png_row(cut, &["PNG"]),
        png_row(bad_crc, &["PNG"]),
        png_row(b"\x89PNG\r\n\x1a\n".to_vec(), &["PNG"]),
        png_row(
            png_with(1_000_000, 1_000_000, &[]),
            &["1000000 x 1000000", "--max-map-cells"],
        ),
        png_row(png_with(0, 10, &[]), &["PNG"]),
        png_row(png_with(4, 4, b"not zlib"), &["PNG"]),
    ]);

    // MovingAI grids.
    let mai = |text: String, expect: &[&str]| {
        let mut e = vec!["g.map"];
        e.extend(expect.iter().copied());
        row("plan scen.toml", &e)
            .file("scen.toml", scenario("g.map", "map_resolution_m = 1.0\n"))
            .file("g.map", text)
    };
    rows.extend([
        mai(String::new(), &["missing `map` line"]),
        mai(
            "type octile\nheight 31623\nwidth 31623\nmap\n".into(),
            &["31623 x 31623", "GB", "--max-map-cells"],
        ),
        mai(
            "type octile\nheight 1000000000\nwidth 1\nmap\n".into(),
            &["1 x 1000000000", "--max-map-cells"],
        ),
        mai("type octile\nheight -4\nwidth 4\nmap\n".into(), &["height"]),
        mai("type octile\nheight 0\nwidth 4\nmap\n".into(), &["4 x 0"]),
        mai(
            "type octile\nheight four\nwidth 4\nmap\n".into(),
            &["height"],
        ),
        mai("type octile\nwidth 4\nmap\n....\n".into(), &["height"]),
        mai(
            "type octile\nheight 2\nwidth 4\ncolour red\nmap\n".into(),
            &["line 4"],
        ),
        mai(movingai(2, 4, &["....", "..."]), &["line 6"]),
        mai(movingai(3, 4, &["....", "...."]), &["truncated"]),
        mai(movingai(1, 4, &["....", "...."]), &["more rows"]),
        mai(movingai(2, 4, &["....", "..x."]), &["column 3"]),
        row("plan scen.toml", &["g.map", "UTF-8"])
            .file("scen.toml", scenario("g.map", "map_resolution_m = 1.0\n"))
            .file(
                "g.map",
                b"type octile\nheight 1\nwidth 1\nmap\n\xff\n".to_vec(),
            ),
        row("plan scen.toml", &["scen.toml", "map_resolution_m"])
            .file("scen.toml", scenario("g.map", ""))
            .file("g.map", movingai(1, 1, &["."])),
        row("plan scen.toml", &["scen.toml", "map_resolution_m"])
            .file("scen.toml", scenario("g.map", "map_resolution_m = -1.0\n"))
            .file("g.map", movingai(1, 1, &["."])),
        row("plan scen.toml", &["scen.toml", "map_resolution_m"])
            .file("scen.toml", scenario("g.map", "map_resolution_m = nan\n"))
            .file("g.map", movingai(1, 1, &["."])),
        row("render --map g.map", &["g.map", "--map-resolution-m"])
            .file("g.map", movingai(1, 1, &["."])),
        row(
            "render --map g.map --map-resolution-m 0",
            &["--map-resolution-m", "0"],
        )
        .file("g.map", movingai(1, 1, &["."])),
        row(
            "render --map g.map --map-resolution-m nan",
            &["--map-resolution-m", "NaN"],
        )
        .file("g.map", movingai(1, 1, &["."])),
        row(
            "check --robot robot.toml --map g.map --map-resolution-m -1 --path path.json",
            &["--map-resolution-m", "-1"],
        )
        .file("g.map", movingai(1, 1, &["."])),
        row(
            "plan --map g.map --map-resolution-m inf --robot robot.toml --start 1,1,0 --goal 2,1,0",
            &["map_resolution_m", "inf"],
        )
        .file("g.map", movingai(1, 1, &["."])),
    ]);

    // TPCAP case files.
    let case = |text: &str, expect: &[&str]| {
        let mut e = vec!["case.csv"];
        e.extend(expect.iter().copied());
        row("plan case.csv --robot car.toml", &e).file("case.csv", text)
    };
    rows.extend([
        case("", &["0 values"]),
        case("0,0,0,10,0,0", &["6 values"]),
        case("0,0,0,10,zero,0,0", &["value 5", "zero"]),
        case("0,0,0,10,nan,0,0", &["value 5", "finite"]),
        case("0,0,0,10,inf,0,0", &["value 5", "finite"]),
        case("0,0,0,10,0,0,-1", &["N (number of obstacles)"]),
        case("0,0,0,10,0,0,1.5,3", &["N (number of obstacles)"]),
        case("0,0,0,10,0,0,1,4,4,4,6,4,6,6", &["vertices"]),
        case("0,0,0,10,0,0,1,2,4,4,6,4", &["obstacle 1"]),
        // Coordinates a billion metres apart: the search grid would not fit.
        case("0,0,0,1e9,1e9,0,0", &["cells", "--max-map-cells"]),
        row("plan case.csv --robot car.toml", &["case.csv", "UTF-8"])
            .file("case.csv", b"0,\xff".to_vec()),
        row("plan case.csv", &["case.csv", "--robot"]),
        row(
            "plan case.csv --robot car.toml --map map.yaml",
            &["--map", "case.csv"],
        ),
        row(
            "check --scenario case.csv --path path.json",
            &["case.csv", "--robot"],
        ),
        row(
            "check --scenario case.csv --robot car.toml --path path.json",
            &["case.csv", "value 1"],
        )
        .file("case.csv", "x"),
    ]);

    // Path files for check, profile and render.
    let with_path = |cmd: &str, name: &str, text: Vec<u8>, expect: &[&str]| {
        let mut e = vec![name];
        e.extend(expect.iter().copied());
        let args = match cmd {
            "check" => format!("check --robot robot.toml --map map.yaml --path {name}"),
            "profile" => format!("profile --robot robot.toml --path {name}"),
            _ => format!("render --path {name}"),
        };
        row(&args, &e).file(name, text)
    };
    for cmd in ["check", "profile", "render"] {
        rows.extend([
            with_path(cmd, "p.json", Vec::new(), &["EOF"]),
            with_path(cmd, "p.json", br#"[{"x_m":1.0,"y_m""#.to_vec(), &["EOF"]),
            with_path(
                cmd,
                "p.json",
                br#"[{"x_m":"a","y_m":1,"theta_rad":0}]"#.to_vec(),
                &["x_m"],
            ),
            with_path(
                cmd,
                "p.json",
                br#"[{"x_m":1e999,"y_m":1,"theta_rad":0}]"#.to_vec(),
                &["number out of range"],
            ),
            with_path(
                cmd,
                "p.json",
                br#"[{"x_m":1,"y_m":1}]"#.to_vec(),
                &["theta_rad"],
            ),
            with_path(cmd, "p.json", br#"[]"#.to_vec(), &["p.json"]),
            with_path(cmd, "p.json", br#"{"colour":1}"#.to_vec(), &["p.json"]),
            with_path(cmd, "p.json", b"[\xff]".to_vec(), &["UTF-8"]),
            with_path(cmd, "p.csv", Vec::new(), &["header"]),
            with_path(cmd, "p.csv", b"x,y,theta\n1,2,3\n".to_vec(), &["header"]),
            with_path(
                cmd,
                "p.csv",
                b"x_m,y_m,theta_rad\n1,2\n".to_vec(),
                &["line 2"],
            ),
            with_path(
                cmd,
                "p.csv",
                b"x_m,y_m,theta_rad\n1,NaN,0\n2,0,0\n".to_vec(),
                &["line 2"],
            ),
            with_path(
                cmd,
                "p.csv",
                b"x_m,y_m,theta_rad\n1,inf,0\n2,0,0\n".to_vec(),
                &["line 2"],
            ),
            with_path(
                cmd,
                "p.csv",
                b"x_m,y_m,theta_rad\n1,abc,0\n".to_vec(),
                &["line 2"],
            ),
            with_path(
                cmd,
                "p.csv",
                b"x_m,y_m,theta_rad\n1,\xff,0\n".to_vec(),
                &["UTF-8"],
            ),
            with_path(cmd, "p.txt", b"1 2 3".to_vec(), &["p.txt"]),
        ]);
        let args = match cmd {
            "check" => "check --robot robot.toml --map map.yaml --path pdir.json",
            "profile" => "profile --robot robot.toml --path pdir.json",
            _ => "render --path pdir.json",
        };
        rows.push(row(args, &["pdir.json", "directory"]).dir("pdir.json"));
        rows.push(row(&args.replace("pdir.json", "none.json"), &["none.json"]));
    }
    rows.extend([
        // Poses far apart: the reconstructed path would need too many samples.
        with_path(
            "profile",
            "p.csv",
            b"x_m,y_m,theta_rad\n0,0,0\n1e12,0,0\n".to_vec(),
            &["samples"],
        ),
    ]);

    // Plan records (render's positional input, a path source for check) and check reports.
    let rec = |args: &str, name: &str, text: &str, expect: &[&str]| {
        let mut e = vec![name];
        e.extend(expect.iter().copied());
        row(args, &e).file(name, text)
    };
    rows.extend([
        rec("render rec.json", "rec.json", "", &["EOF"]),
        rec("render rec.json", "rec.json", "{\"status\":", &["EOF"]),
        rec("render rec.json", "rec.json", "[1, 2]", &["rec.json"]),
        rec(
            "render rec.json",
            "rec.json",
            "{\"path\": \"x\"}",
            &["expected a sequence"],
        ),
        rec(
            "render rec.json",
            "rec.json",
            "{\"inputs\": {\"map\": {\"path\": \"none.yaml\"}}}",
            &["missing field `bounds_m`"],
        ),
        rec(
            "render --path path.json --check chk.json",
            "chk.json",
            "{}",
            &["violations"],
        ),
        rec(
            "render --path path.json --check chk.json",
            "chk.json",
            "{\"violations\": 7}",
            &["chk.json"],
        ),
        rec(
            "render --path path.json --check chk.json",
            "chk.json",
            "\u{0}",
            &["chk.json"],
        ),
        rec(
            "check --robot robot.toml --map map.yaml --path rec.json",
            "rec.json",
            "{\"path\": 5}",
            &["path"],
        ),
        rec(
            "profile --robot robot.toml --path rec.json",
            "rec.json",
            "{\"path\": [{\"x_m\": 1}]}",
            &["y_m"],
        ),
        row("", &["subcommand", "kinoplan --help"]),
    ]);

    // Coordinates at the edge of f64: the arc length overflows; one short line.
    rows.push(with_path(
        "profile",
        "p.csv",
        b"x_m,y_m,theta_rad\n-1e308,0,0\n1e308,0,0\n".to_vec(),
        &["non-finite", "1e308", "inf"],
    ));

    // Commands CSV for rollout.
    let cmds = |text: &[u8], expect: &[&str]| {
        let mut e = vec!["cmds.csv"];
        e.extend(expect.iter().copied());
        row("rollout --robot robot.toml --commands cmds.csv", &e).file("cmds.csv", text)
    };
    rows.extend([
        cmds(b"", &["empty"]),
        cmds(b"t,l,r\n0,1,1\n", &["header"]),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,1\n",
            &["line 2"],
        ),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,NaN,1\n1,1,1\n",
            &["row 0"],
        ),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,inf,1\n1,1,1\n",
            &["row 0"],
        ),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,x,1\n1,1,1\n",
            &["line 2"],
        ),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n1,1,1\n0,1,1\n",
            &["row 1"],
        ),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n",
            &["cmds.csv"],
        ),
        cmds(b"t_s,v_mps,steer_rad\n0,1,0\n1,0,0\n", &["steer"]),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n1e12,1,1\n",
            &["samples", "--dt-s"],
        ),
        cmds(
            b"t_s,wheel_left_radps,wheel_right_radps\n0,1,1\n\xff,1,1\n",
            &["UTF-8"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv",
            &["cmds.csv", "directory"],
        )
        .remove("cmds.csv")
        .dir("cmds.csv"),
        row(
            "rollout --robot robot.toml --commands none.csv",
            &["none.csv"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --dt-s 0",
            &["--dt-s", "0"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --dt-s nan",
            &["--dt-s", "NaN"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --dt-s -1",
            &["--dt-s", "-1"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --dt-s 1e-12",
            &["samples", "--dt-s"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --start 1,2",
            &["--start", "1,2"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --start 1,nan,0",
            &["--start", "nan"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --method magic",
            &["--method", "magic"],
        ),
    ]);

    // Steer: batch JSON Lines and flags.
    let batch = |text: &[u8], expect: &[&str]| {
        let mut e = vec!["batch.jsonl"];
        e.extend(expect.iter().copied());
        row("steer --batch batch.jsonl", &e).file("batch.jsonl", text)
    };
    rows.extend([
        batch(b"{\"model\":\"dubins\"", &["1 of 1"]),
        batch(b"not json\n", &["1 of 1"]),
        batch(
            b"{\"model\":\"dubins\",\"radius_m\":1,\"from\":[0,0,0],\"to\":[1,0,0],\"colour\":1}\n",
            &["1 of 1"],
        ),
        batch(
            b"{\"model\":\"dubins\",\"radius_m\":-1,\"from\":[0,0,0],\"to\":[1,0,0]}\n",
            &["1 of 1"],
        ),
        batch(
            b"{\"model\":\"dubins\",\"radius_m\":0,\"from\":[0,0,0],\"to\":[1,0,0]}\n",
            &["1 of 1"],
        ),
        batch(
            b"{\"model\":\"dubins\",\"radius_m\":1e999,\"from\":[0,0,0],\"to\":[1,0,0]}\n",
            &["1 of 1"],
        ),
        batch(
            b"{\"model\":\"boat\",\"radius_m\":1,\"from\":[0,0,0],\"to\":[1,0,0]}\n",
            &["1 of 1"],
        ),
        batch(
            b"{\"model\":\"dubins\",\"radius_m\":1,\"from\":[0,0],\"to\":[1,0,0]}\n",
            &["1 of 1"],
        ),
        batch(
            b"{\"model\":\"dubins\",\"radius_m\":1,\"from\":[0,0,0],\"to\":[1,0,0]}\n\n",
            &["1 of 2"],
        ),
        batch(b"\xff\n", &["UTF-8"]),
        row("steer --batch bdir.jsonl", &["bdir.jsonl", "directory"]).dir("bdir.jsonl"),
        row("steer --batch none.jsonl", &["none.jsonl"]),
        row(
            "steer --batch batch.jsonl --sample-step-m 1e-12",
            &["batch.jsonl", "1 of 1"],
        ),
        row(
            "steer --model dubins --radius-m nan --from 0,0,0 --to 1,0,0",
            &["--radius-m", "NaN"],
        ),
        row(
            "steer --model dubins --radius-m inf --from 0,0,0 --to 1,0,0",
            &["--radius-m", "inf"],
        ),
        row(
            "steer --model dubins --radius-m -1 --from 0,0,0 --to 1,0,0",
            &["--radius-m", "-1"],
        ),
        row(
            "steer --model dubins --radius-m 0 --from 0,0,0 --to 1,0,0",
            &["--radius-m", "0"],
        ),
        row(
            "steer --model dubins --radius-m abc --from 0,0,0 --to 1,0,0",
            &["--radius-m", "abc"],
        ),
        row(
            "steer --model dubins --radius-m 1 --from 0,0 --to 1,0,0",
            &["--from", "0,0"],
        ),
        row(
            "steer --model dubins --radius-m 1 --from 0,0,0 --to a,b,c",
            &["--to", "a,b,c"],
        ),
        row(
            "steer --model boat --radius-m 1 --from 0,0,0 --to 1,0,0",
            &["--model", "boat"],
        ),
        row("steer --radius-m 1 --from 0,0,0 --to 1,0,0", &["--model"]),
        row(
            "steer --batch batch.jsonl --model dubins",
            &["--batch", "--model"],
        ),
        row(
            "steer --model dubins --radius-m 1 --from 0,0,0 --to 1,0,0 --sample-step-m 0",
            &["--sample-step-m", "0"],
        ),
        row(
            "steer --model dubins --radius-m 1 --from 0,0,0 --to 1e300,0,0 --sample-step-m 1e-6",
            &["sample_step_m"],
        ),
        row("steer --model dubins --radius-m", &["--radius-m"]),
    ]);

    // Bench panels and flags.
    let panel = |text: &[u8], expect: &[&str]| {
        let mut e = vec!["panel.jsonl"];
        e.extend(expect.iter().copied());
        row("bench --panel panel.jsonl", &e).file("panel.jsonl", text)
    };
    rows.extend([
        panel(b"", &["empty"]),
        panel(b"{\"schema\":\"kinoplan/panel/v9\"}\n{\"scenario\":\"scen.toml\"}\n", &["v9"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n", &["no problem"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"scenario\":\"scen.toml\",\"colour\":1}\n", &["line 2", "colour"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"map.yaml\",\"start\":[1,1,0],\"goal\":[2,1,0]}\n", &["line 2", "robot"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"map.yaml\",\"robot\":\"robot.toml\",\"start\":[1,\"a\",0],\"goal\":[2,1,0]}\n", &["line 2"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"map.yaml\",\"robot\":\"robot.toml\",\"start\":[1,1e999,0],\"goal\":[2,1,0]}\n", &["line 2"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"scenario\":\"scen.toml\",\"map\":\"map.yaml\"}\n", &["line 2"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"none.yaml\",\"robot\":\"robot.toml\",\"start\":[1,1,0],\"goal\":[2,1,0]}\n", &["none.yaml"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"scenario\":\"none.toml\"}\n", &["none.toml"]),
        panel(b"{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"map.yaml\",\"robot\":\"robot.toml\",\"start\":[1,1,0],\"goal\":[2,1,0]}\n\xff\n", &["UTF-8"]),
        row("bench --panel pdir.jsonl", &["pdir.jsonl", "directory"]).dir("pdir.jsonl"),
        row("bench --panel none.jsonl", &["none.jsonl"]),
        row("bench --panel panel.jsonl scen.toml", &["--panel", "scenario"]),
        row("bench", &["nothing to run"]),
        row("bench --panel panel.jsonl --shard 0/2", &["--shard", "0/2"]),
        row("bench --panel panel.jsonl --shard 3/2", &["--shard", "3/2"]),
        row("bench --panel panel.jsonl --shard x", &["--shard", "x"]),
        row("bench --panel panel.jsonl --time-budget-ms nan", &["time_budget_ms", "NaN"]),
        row("bench --panel panel.jsonl --time-budget-ms -1", &["time_budget_ms", "-1"]),
        row("bench --generate --map map.yaml --robot robot.toml --pairs 1000000000000", &["--pairs", "1000000000000"]),
        row("bench --generate --map map.yaml --robot robot.toml --pairs 0", &["pairs", "0"]),
        row("bench --generate --map map.yaml --robot robot.toml --min-distance-m nan", &["min_distance_m", "NaN"]),
        row("bench --generate --map map.yaml --robot robot.toml --min-distance-m -1", &["min_distance_m", "-1"]),
        row("bench --generate --map map.yaml", &["--generate", "--robot"]),
        row("bench --generate --map map.yaml --robot robot.toml --panel panel.jsonl", &["--generate", "--panel"]),
    ]);

    // Flags of every command: bad numbers, conflicts, unknown flags, missing values.
    rows.extend([
        row("frobnicate", &["frobnicate", "--help"]),
        row(
            "plan scen.toml --bogus",
            &["--bogus", "kinoplan plan --help"],
        ),
        row("check --bogus", &["--bogus", "kinoplan check --help"]),
        row("render --map", &["--map", "kinoplan render --help"]),
        row(
            "profile --robot robot.toml",
            &["--path", "kinoplan profile --help"],
        ),
        row(
            "rollout --robot robot.toml --commands cmds.csv --dt-s",
            &["--dt-s"],
        ),
        row(
            "plan scen.toml --max-map-cells 0",
            &["--max-map-cells", "0"],
        ),
        row(
            "plan scen.toml --max-map-cells -5",
            &["--max-map-cells", "-5"],
        ),
        row(
            "plan scen.toml --max-map-cells lots",
            &["--max-map-cells", "lots"],
        ),
        row(
            "plan scen.toml --max-map-cells nan",
            &["--max-map-cells", "nan"],
        ),
        row(
            "plan scen.toml --max-map-cells 1.5",
            &["--max-map-cells", "1.5"],
        ),
        row("plan scen.toml --start nan,0,0", &["--start", "nan"]),
        row("plan scen.toml --goal 1,2", &["--goal", "1,2"]),
        row(
            "plan scen.toml --time-budget-ms nan",
            &["time_budget_ms", "NaN"],
        ),
        row(
            "plan scen.toml --time-budget-ms -5",
            &["time_budget_ms", "-5"],
        ),
        row(
            "plan scen.toml --max-expansions -1",
            &["--max-expansions", "-1"],
        ),
        row(
            "plan scen.toml --max-expansions 0",
            &["max_expansions", "0"],
        ),
        row(
            "plan --robot robot.toml --start 1,1,0 --goal 2,1,0",
            &["--map"],
        ),
        row("plan scen.toml --map-resolution-m 1", &["map_resolution_m"]),
        row("render", &["nothing to draw"]),
        row("render --map map.yaml --size-px 10", &["--size-px", "10"]),
        row("render --map map.yaml --size-px nan", &["--size-px", "NaN"]),
        row("render --map map.yaml --crop-m -1", &["--crop-m", "-1"]),
        row(
            "render --map map.yaml --footprints -1",
            &["--footprints", "-1"],
        ),
        row(
            "profile --robot robot.toml --path path.json --jerk-weight nan",
            &["jerk_weight", "NaN"],
        ),
        row(
            "profile --robot robot.toml --path path.json --jerk-weight -1",
            &["jerk_weight", "-1"],
        ),
        row(
            "profile --robot robot.toml --path path.json --max-spacing-m 0",
            &["max_spacing_m", "0"],
        ),
        row(
            "profile --robot robot.toml --path path.json --max-spacing-m 1e-12",
            &["samples"],
        ),
        row(
            "profile --robot robot.toml --path path.json --objective fastest",
            &["--objective", "fastest"],
        ),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --max-step-m -1",
            &["max_step_m", "-1"],
        ),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --lateral-tolerance-m nan",
            &["lateral_tolerance_m", "NaN"],
        ),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --heading-noise-rad inf",
            &["heading_noise_rad", "inf"],
        ),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --start 2,2,0",
            &["--start", "--goal"],
        ),
        row("check --map map.yaml --path path.json", &["--robot"]),
        row("check --robot robot.toml --path path.json", &["--map"]),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --format yaml",
            &["--format", "yaml"],
        ),
    ]);

    // Outputs: atomic, never over an input, nothing left on failure.
    rows.extend([
        row("plan scen.toml --out nodir/plan.json", &["nodir/plan.json"]).absent(&["nodir"]),
        row("plan scen.toml --out scen.toml", &["scen.toml", "input"]).unchanged(&["scen.toml"]),
        row("plan scen.toml --out robot.toml", &["robot.toml", "input"]).unchanged(&["robot.toml"]),
        row("plan scen.toml --out map.yaml", &["map.yaml", "input"]).unchanged(&["map.yaml"]),
        row("plan scen.toml --out map.pgm", &["map.pgm", "input"]).unchanged(&["map.pgm"]),
        row("plan scen.toml --out ./map.pgm", &["map.pgm", "input"]).unchanged(&["map.pgm"]),
        row(
            "plan scen.toml --out plan.json --svg plan.json",
            &["plan.json", "input"],
        )
        .absent(&["plan.json"]),
        row(
            "plan scen.toml --out plan.json --svg nodir/plan.svg",
            &["nodir/plan.svg"],
        )
        .absent(&["nodir", "plan.json"]),
        row(
            "plan case.csv --robot car.toml --out case.csv",
            &["case.csv", "input"],
        )
        .unchanged(&["case.csv"]),
        row("plan scen.toml --out odir", &["odir", "directory"]).dir("odir"),
        // A failing plan (start outside the map) after the output was opened: no file.
        row(
            "plan scen.toml --out plan.json --max-map-cells 100",
            &["map.pgm"],
        )
        .absent(&["plan.json"]),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --out map.pgm",
            &["map.pgm", "input"],
        )
        .unchanged(&["map.pgm"]),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --out path.json",
            &["path.json", "input"],
        )
        .unchanged(&["path.json"]),
        row(
            "check --scenario scen.toml --path path.json --out map.yaml",
            &["map.yaml", "input"],
        )
        .unchanged(&["map.yaml"]),
        row(
            "check --robot robot.toml --map map.yaml --path path.json --out nodir/r.json",
            &["nodir/r.json"],
        )
        .absent(&["nodir"]),
        row(
            "profile --robot robot.toml --path path.json --out path.json",
            &["path.json", "input"],
        )
        .unchanged(&["path.json"]),
        row(
            "profile --robot robot.toml --path path.json --out nodir/t.json",
            &["nodir/t.json"],
        )
        .absent(&["nodir"]),
        row("render --map map.yaml -o map.yaml", &["map.yaml", "input"]).unchanged(&["map.yaml"]),
        row("render --map map.yaml -o map.pgm", &["map.pgm", "input"]).unchanged(&["map.pgm"]),
        row("render --map map.yaml -o nodir/m.svg", &["nodir/m.svg"]).absent(&["nodir"]),
        row(
            "rollout --robot robot.toml --commands cmds.csv --out cmds.csv",
            &["cmds.csv", "input"],
        )
        .unchanged(&["cmds.csv"]),
        row(
            "rollout --robot robot.toml --commands cmds.csv --out nodir/p.csv",
            &["nodir/p.csv"],
        )
        .absent(&["nodir"]),
        row(
            "steer --batch batch.jsonl --out batch.jsonl",
            &["batch.jsonl", "input"],
        )
        .unchanged(&["batch.jsonl"]),
        row(
            "steer --model dubins --radius-m 1 --from 0,0,0 --to 1,0,0 --out nodir/s.json",
            &["nodir/s.json"],
        )
        .absent(&["nodir"]),
        row(
            "bench --panel panel.jsonl --csv panel.jsonl",
            &["panel.jsonl", "input"],
        )
        .unchanged(&["panel.jsonl"]),
        row(
            "bench --panel panel.jsonl --csv map.yaml",
            &["map.yaml", "input"],
        )
        .unchanged(&["map.yaml"]),
        row(
            "bench --panel panel.jsonl --json robot.toml",
            &["robot.toml", "input"],
        )
        .unchanged(&["robot.toml"]),
        row("bench scen.toml --csv map.pgm", &["map.pgm", "input"]).unchanged(&["map.pgm"]),
        row(
            "bench --panel panel.jsonl --json nodir/b.json",
            &["nodir/b.json"],
        )
        .absent(&["nodir"]),
        row(
            "bench --panel panel.jsonl --csv same.txt --json same.txt",
            &["same.txt"],
        )
        .absent(&["same.txt"]),
        row(
            "bench --generate --map map.yaml --robot robot.toml -o map.pgm",
            &["map.pgm", "input"],
        )
        .unchanged(&["map.pgm"]),
        row(
            "bench --generate --map map.yaml --robot robot.toml -o nodir/p.jsonl",
            &["nodir/p.jsonl"],
        )
        .absent(&["nodir"]),
    ]);
    // An empty argument where a file is expected.
    rows.push(row("profile --robot robot.toml --path", &["--path"]).arg(""));
    rows
}

/// Runs `kinoplan args` in `dir` with a timeout; returns (exit code, stderr).
fn run(dir: &Path, args: &[String]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kinoplan"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the kinoplan binary starts");
    let mut err_pipe = child.stderr.take().expect("stderr is piped");
    let reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err_pipe.read_to_end(&mut s);
        s
    });
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait on the child") {
            break Some(s);
        }
        if t0.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let err = String::from_utf8_lossy(&reader.join().unwrap_or_default()).into_owned();
    match status {
        Some(s) => (s.code(), err),
        None => (
            None,
            format!("TIMEOUT after {TIMEOUT:?}; stderr so far: {err}"),
        ),
    }
}

fn prepare(dir: &Path, r: &Row) {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).expect("temp dir");
    for (name, bytes) in base_files() {
        std::fs::write(dir.join(name), bytes).expect("write base file");
    }
    for (name, bytes) in &r.files {
        let p = dir.join(name.trim_end_matches('/'));
        match bytes {
            Some(b) => std::fs::write(&p, b).expect("write row file"),
            None if name.ends_with('/') => std::fs::create_dir_all(&p).expect("mkdir"),
            None => {
                let _ = std::fs::remove_file(&p);
            }
        }
    }
}

fn snapshot(dir: &Path, names: &[String]) -> Vec<Vec<u8>> {
    names
        .iter()
        .map(|n| std::fs::read(dir.join(n)).unwrap_or_else(|e| panic!("read {n}: {e}")))
        .collect()
}

fn tmp_leftovers(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.to_string_lossy().ends_with(".tmp") {
                out.push(p);
            }
        }
    }
    out
}

#[test]
fn every_bad_input_exits_2_with_one_line_naming_the_file_and_the_problem() {
    let rows = rows();
    let root = std::env::temp_dir().join(format!("kinoplan-bad-inputs-{}", std::process::id()));
    let mut failures = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let dir = root.join(format!("row{i:03}"));
        prepare(&dir, r);
        let before = snapshot(&dir, &r.unchanged);
        let (code, err) = run(&dir, &r.args);
        let line = err.trim_end_matches('\n');
        let cmd = format!("row {i}: kinoplan {}", r.args.join(" "));
        if std::env::var_os("KINOPLAN_SHOW_ROWS").is_some() {
            eprintln!("{cmd}\n    -> {line}");
        }
        let mut problems = Vec::new();
        if code != Some(2) {
            problems.push(format!("exit code {code:?}, expected 2"));
        }
        if line.trim().is_empty() || line.contains('\n') {
            problems.push("stderr is not exactly one non-empty line".to_string());
        }
        if line.len() > 400 {
            problems.push(format!(
                "the message is {} bytes long (at most 400)",
                line.len()
            ));
        }
        for e in &r.expect {
            if !line.contains(e.as_str()) {
                problems.push(format!("message lacks {e:?}"));
            }
        }
        if snapshot(&dir, &r.unchanged) != before {
            problems.push(format!("an input changed: {:?}", r.unchanged));
        }
        for a in &r.absent {
            if dir.join(a).exists() {
                problems.push(format!("{a} exists"));
            }
        }
        let left = tmp_leftovers(&dir);
        if !left.is_empty() {
            problems.push(format!("temporary files left: {left:?}"));
        }
        if problems.is_empty() {
            let _ = std::fs::remove_dir_all(&dir);
        } else {
            failures.push(format!(
                "{cmd}\n    {}\n    stderr: {err}",
                problems.join("; ")
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&root);
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        rows.len(),
        failures.join("\n")
    );
}

#[test]
fn help_and_version_still_exit_0_with_their_text() {
    let dir = std::env::temp_dir();
    for args in [vec!["--help"], vec!["plan", "--help"], vec!["-h"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_kinoplan"))
            .args(&args)
            .current_dir(&dir)
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("Usage:"), "{args:?}: {text}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_kinoplan"))
        .arg("--version")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("kinoplan {}", env!("CARGO_PKG_VERSION"))
    );
}

/// `kinoplan ... | head -c1`: the reader goes away; the writer must not panic.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    let dir = std::env::temp_dir().join(format!("kinoplan-pipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut batch = String::new();
    for k in 0..20_000 {
        batch.push_str(&format!(
            "{{\"model\":\"reeds-shepp\",\"radius_m\":1.0,\"from\":[0,0,0],\"to\":[{},1,0]}}\n",
            k % 50
        ));
    }
    std::fs::write(dir.join("batch.jsonl"), batch).expect("write");
    for (name, bytes) in base_files() {
        std::fs::write(dir.join(name), bytes).expect("write base file");
    }
    for args in [
        vec!["steer", "--batch", "batch.jsonl"],
        vec![
            "rollout",
            "--robot",
            "robot.toml",
            "--commands",
            "cmds.csv",
            "--dt-s",
            "1e-5",
        ],
        vec!["render", "--map", "map.yaml"],
        vec!["bench", "scen.toml"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_kinoplan"))
            .args(&args)
            .current_dir(&dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("starts");
        {
            let mut out = child.stdout.take().expect("piped");
            let mut one = [0u8; 1];
            let _ = out.read(&mut one);
            // dropped here: the pipe's read end closes
        }
        let mut err = String::new();
        let _ = child.stderr.take().expect("piped").read_to_string(&mut err);
        let status = child.wait().expect("waits");
        let code = status.code();
        assert!(
            code == Some(0) || code == Some(2),
            "{args:?}: exit {code:?} (101 = panic), stderr: {err}"
        );
        assert!(
            err.trim().lines().count() <= 1,
            "{args:?}: more than one line on stderr: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The library side of the limit: the `_with` loaders refuse a map above their limit from its
/// header, naming the cells, the bytes and the limit, and accept it at the limit.
#[test]
fn map_limits_refuse_from_the_header_and_accept_at_the_limit() {
    use kinoplan::map::{
        MAP_BYTES_PER_CELL, MapError, MapLimits, load_ros_map_with, parse_movingai_with,
    };
    let dir = std::env::temp_dir().join(format!("kinoplan-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("map.pgm"), room_pgm()).expect("write");
    std::fs::write(dir.join("map.yaml"), yaml("map.pgm", "0.25")).expect("write");
    let yaml_path = dir.join("map.yaml");
    match load_ros_map_with(&yaml_path, &MapLimits::with_max_cells(1599)) {
        Err(e @ MapError::TooLarge { .. }) => {
            let m = e.to_string();
            assert!(
                m.contains("40 x 40 = 1600 cells") && m.contains("1599 cells"),
                "{m}"
            );
            let bytes = 1600 * MAP_BYTES_PER_CELL;
            assert!(m.contains(&format!("{:.1} kB", bytes as f64 / 1e3)), "{m}");
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
    let (grid, _) =
        load_ros_map_with(&yaml_path, &MapLimits::with_max_cells(1600)).expect("at the limit");
    assert_eq!((grid.width(), grid.height()), (40, 40));
    // A MovingAI header claiming 10^9 cells over an empty body: refused before allocation.
    let e = parse_movingai_with(
        "type octile\nheight 31623\nwidth 31623\nmap\n",
        1.0,
        "big.map",
        &MapLimits::default(),
    )
    .expect_err("too large");
    assert!(
        matches!(e, MapError::TooLarge { width: 31623, height: 31623, max_cells, .. } if max_cells == kinoplan::map::MAX_MAP_CELLS),
        "{e}"
    );
    assert!(e.to_string().contains("24.0 GB"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
