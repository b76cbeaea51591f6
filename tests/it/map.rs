//! Map loaders: ROS YAML + PGM (P5/P2, 8/16 bit) and PNG with every YAML field, MovingAI,
//! TPCAP cases, scenarios, and the errors for broken inputs.

use std::io::Write;
use std::path::{Path, PathBuf};

use kinoplan::map::{
    Cell, MapError, OccupancyGrid, load_movingai, load_ros_map, parse_movingai, parse_pgm,
    parse_tpcap_case,
};
use kinoplan::scenario::{Scenario, ScenarioError, load_scenario};

fn tmp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kinoplan-map-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::File::create(&p)
        .and_then(|mut f| f.write_all(bytes))
        .expect("write");
    p
}

fn yaml(image: &str, extra: &str) -> String {
    format!(
        "image: {image}\nresolution: 0.5\norigin: [10.0, -2.0, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}"
    )
}

/// An asymmetric 3 x 2 image (row 0 = top): black top-left, grey 205 top-right, white
/// elsewhere.
const ASYM: [u8; 6] = [0, 254, 205, 254, 254, 254];

fn p5(w: usize, h: usize, data: &[u8]) -> Vec<u8> {
    let mut v = format!("P5\n# a comment\n{w} {h}\n255\n").into_bytes();
    v.extend_from_slice(data);
    v
}

fn png_bytes(w: u32, h: u32, color: png::ColorType, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(color);
        enc.set_depth(depth);
        let mut wr = enc.write_header().expect("header");
        wr.write_image_data(data).expect("data");
    }
    out
}

fn assert_asymmetric(g: &OccupancyGrid) {
    assert_eq!((g.width(), g.height()), (3, 2));
    assert_eq!(g.origin_m(), [10.0, -2.0]);
    // Image row 0 is the top: grid row 1.
    assert_eq!(g.cell(0, 1), Some(Cell::Occupied));
    assert_eq!(g.cell(2, 1), Some(Cell::Unknown));
    assert_eq!(g.cell(1, 1), Some(Cell::Free));
    assert_eq!(g.cell(0, 0), Some(Cell::Free));
    assert_eq!(g.cell(2, 0), Some(Cell::Free));
    // World point in the top-left cell: x in [10, 10.5], y in [-1.5, -1.0].
    assert_eq!(g.cell_at([10.2, -1.2]), Some(Cell::Occupied));
    assert_eq!(g.cell_at([11.2, -1.2]), Some(Cell::Unknown));
    assert_eq!(g.cell_at([10.2, -1.7]), Some(Cell::Free));
    assert_eq!(g.cell_at([9.9, -1.7]), None);
    assert_eq!(g.world_to_cell([11.2, -1.2]), (2, 1));
    assert_eq!(g.cell_center_m(2, 1), [11.25, -1.25]);
}

#[test]
fn p5_p2_png_load_the_same_asymmetric_map() {
    let d = tmp_dir("asym");
    write(&d, "a.pgm", &p5(3, 2, &ASYM));
    let p2 = "P2\n3 2\n# comment inside\n255\n0 254 205\n254 254 254\n";
    write(&d, "b.pgm", p2.as_bytes());
    write(
        &d,
        "c.png",
        &png_bytes(3, 2, png::ColorType::Grayscale, png::BitDepth::Eight, &ASYM),
    );
    let rgb: Vec<u8> = ASYM.iter().flat_map(|&v| [v, v, v]).collect();
    write(
        &d,
        "d.png",
        &png_bytes(3, 2, png::ColorType::Rgb, png::BitDepth::Eight, &rgb),
    );
    // 16 bit: values scaled by 257.
    let mut p16 = b"P5\n3 2\n65535\n".to_vec();
    for v in ASYM {
        p16.extend_from_slice(&(v as u16 * 257).to_be_bytes());
    }
    write(&d, "e.pgm", &p16);
    let g16: Vec<u8> = ASYM
        .iter()
        .flat_map(|&v| (v as u16 * 257).to_be_bytes())
        .collect();
    write(
        &d,
        "f.png",
        &png_bytes(
            3,
            2,
            png::ColorType::Grayscale,
            png::BitDepth::Sixteen,
            &g16,
        ),
    );
    for img in ["a.pgm", "b.pgm", "c.png", "d.png", "e.pgm", "f.pgm"] {
        let img = if img == "f.pgm" { "f.png" } else { img };
        let y = write(&d, &format!("{img}.yaml"), yaml(img, "").as_bytes());
        let (g, meta) = load_ros_map(&y).unwrap_or_else(|e| panic!("{img}: {e}"));
        assert_eq!(meta.resolution_m, 0.5);
        assert_asymmetric(&g);
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn negate_modes_and_thresholds() {
    let d = tmp_dir("modes");
    // Values: 0, 89 (p = 0.651), 91 (p = 0.643), 205 (p = 0.196), 206 (p = 0.192), 255.
    let data = [0u8, 89, 91, 205, 206, 255];
    write(&d, "m.pgm", &p5(6, 1, &data));
    let load = |extra: &str| {
        let y = write(&d, "m.yaml", yaml("m.pgm", extra).as_bytes());
        load_ros_map(&y).expect("loads").0.cells().to_vec()
    };
    use Cell::{Free as F, Occupied as O, Unknown as U};
    assert_eq!(load(""), vec![O, O, U, U, F, F]);
    assert_eq!(load("mode: trinary\n"), vec![O, O, U, U, F, F]);
    assert_eq!(load("mode: scale\n"), vec![O, O, U, U, F, F]);
    // Raw: the value is the occupancy in percent; above 100 unknown.
    assert_eq!(load("mode: raw\n"), vec![F, O, O, U, U, U]);
    // negate: p = value / 255.
    let y = write(
        &d,
        "n.yaml",
        yaml("m.pgm", "")
            .replace("negate: 0", "negate: 1")
            .as_bytes(),
    );
    let cells = load_ros_map(&y).expect("loads").0.cells().to_vec();
    assert_eq!(cells, vec![F, U, U, O, O, O]);
    // Scale mode: a transparent pixel is unknown; trinary averages alpha in (see
    // `trinary_averages_alpha_in_like_nav2_map_io`).
    let ga = [0u8, 255, 254, 128, 254, 255];
    write(
        &d,
        "t.png",
        &png_bytes(
            3,
            1,
            png::ColorType::GrayscaleAlpha,
            png::BitDepth::Eight,
            &ga,
        ),
    );
    let y = write(&d, "t.yaml", yaml("t.png", "mode: scale\n").as_bytes());
    assert_eq!(load_ros_map(&y).expect("loads").0.cells(), &[O, U, F]);
    let y = write(&d, "t2.yaml", yaml("t.png", "").as_bytes());
    assert_eq!(load_ros_map(&y).expect("loads").0.cells(), &[O, F, F]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Regression (issue 18): trinary mode ignored alpha, so a transparent white pixel was free;
/// Nav2's `map_io` averages the opacity in as a fourth channel, which makes it unknown.
#[test]
fn trinary_averages_alpha_in_like_nav2_map_io() {
    let d = tmp_dir("alpha");
    use Cell::{Free as F, Occupied as O, Unknown as U};
    // (grey, alpha): transparent white (3*255 + 0) / 4 = 191.25 -> p = 0.25: unknown;
    // opaque white: free; half-transparent black (0 + 128) / 4 = 32 -> p = 0.87: occupied;
    // transparent black (0 + 0) / 4 -> p = 1: occupied.
    let ga = [255u8, 0, 255, 255, 0, 128, 0, 0];
    write(
        &d,
        "a.png",
        &png_bytes(
            4,
            1,
            png::ColorType::GrayscaleAlpha,
            png::BitDepth::Eight,
            &ga,
        ),
    );
    let y = write(&d, "a.yaml", yaml("a.png", "").as_bytes());
    assert_eq!(load_ros_map(&y).expect("loads").0.cells(), &[U, F, O, O]);
    // RGBA: (r + g + b + a) / 4; transparent white unknown, opaque white free.
    let rgba = [255u8, 255, 255, 0, 255, 255, 255, 255];
    write(
        &d,
        "c.png",
        &png_bytes(2, 1, png::ColorType::Rgba, png::BitDepth::Eight, &rgba),
    );
    let y = write(&d, "c.yaml", yaml("c.png", "mode: trinary\n").as_bytes());
    assert_eq!(load_ros_map(&y).expect("loads").0.cells(), &[U, F]);
    // Raw mode takes the colour alone (as map_io does): 255 > 100 is unknown either way.
    let y = write(&d, "r.yaml", yaml("c.png", "mode: raw\n").as_bytes());
    assert_eq!(load_ros_map(&y).expect("loads").0.cells(), &[U, U]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Regression (issue 18): a UTF-8 byte order mark before a map YAML was refused ("more than one
/// document"); it is skipped, as the robot TOML loader does.
#[test]
fn a_byte_order_mark_before_the_yaml_is_skipped() {
    let d = tmp_dir("bom");
    write(&d, "ok.pgm", &p5(3, 2, &ASYM));
    let text = format!("\u{feff}{}", yaml("ok.pgm", ""));
    let y = write(&d, "bom.yaml", text.as_bytes());
    let (g, meta) = load_ros_map(&y).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(meta.resolution_m, 0.5);
    assert_asymmetric(&g);
    let _ = std::fs::remove_dir_all(&d);
}

fn err_of(d: &Path, name: &str, yaml_text: &str) -> String {
    let y = write(d, name, yaml_text.as_bytes());
    match load_ros_map(&y) {
        Ok(_) => panic!("{name} should fail"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn ros_map_errors_name_file_field_and_value() {
    let d = tmp_dir("errs");
    write(&d, "ok.pgm", &p5(3, 2, &ASYM));
    let e = err_of(&d, "missing.yaml", &yaml("nope.pgm", ""));
    assert!(e.contains("nope.pgm"), "{e}");
    let e = err_of(&d, "res.yaml", &yaml("ok.pgm", "").replace("0.5", "-0.5"));
    assert!(e.contains("`resolution`") && e.contains("-0.5"), "{e}");
    let e = err_of(
        &d,
        "zero.yaml",
        &yaml("ok.pgm", "").replace("resolution: 0.5", "resolution: 0"),
    );
    assert!(e.contains("`resolution`"), "{e}");
    let e = err_of(&d, "occ.yaml", &yaml("ok.pgm", "").replace("0.65", "1.5"));
    assert!(e.contains("occupied_thresh") && e.contains("1.5"), "{e}");
    let e = err_of(
        &d,
        "order.yaml",
        &yaml("ok.pgm", "").replace("0.196", "0.7"),
    );
    assert!(e.contains("free_thresh") && e.contains("0.7"), "{e}");
    let e = err_of(&d, "mode.yaml", &yaml("ok.pgm", "mode: fancy\n"));
    assert!(e.contains("`mode`") && e.contains("fancy"), "{e}");
    let e = err_of(
        &d,
        "yaw.yaml",
        &yaml("ok.pgm", "").replace("-2.0, 0.0]", "-2.0, 0.3]"),
    );
    assert!(e.contains("origin[2]") && e.contains("0.3"), "{e}");
    let e = err_of(&d, "key.yaml", &yaml("ok.pgm", "resolutoin: 1\n"));
    assert!(e.contains("resolutoin"), "{e}");
    let e = err_of(
        &d,
        "nokey.yaml",
        &yaml("ok.pgm", "").replace("free_thresh: 0.196\n", ""),
    );
    assert!(e.contains("free_thresh") && e.contains("missing"), "{e}");
    let e = err_of(
        &d,
        "neg.yaml",
        &yaml("ok.pgm", "").replace("negate: 0", "negate: 2"),
    );
    assert!(e.contains("negate"), "{e}");
    // Images that disagree with their headers, or are broken.
    write(&d, "trunc.pgm", &p5(3, 2, &ASYM[..5]));
    let e = err_of(&d, "trunc.yaml", &yaml("trunc.pgm", ""));
    assert!(e.contains("truncated") && e.contains("trunc.pgm"), "{e}");
    write(&d, "long.pgm", &p5(3, 2, &[0; 7]));
    assert!(err_of(&d, "long.yaml", &yaml("long.pgm", "")).contains("longer"));
    write(&d, "p2.pgm", b"P2\n2 1\n255\n0 1 2\n");
    assert!(err_of(&d, "p2.yaml", &yaml("p2.pgm", "")).contains("more samples"));
    write(&d, "max.pgm", b"P2\n2 1\n100\n0 101\n");
    assert!(err_of(&d, "max.yaml", &yaml("max.pgm", "")).contains("maxval"));
    write(&d, "hdr.pgm", b"P5\n3 x\n255\n");
    assert!(err_of(&d, "hdr.yaml", &yaml("hdr.pgm", "")).contains("height"));
    write(&d, "big.pgm", b"P5\n70000 1\n255\n");
    let e = err_of(&d, "big.yaml", &yaml("big.pgm", ""));
    assert!(
        e.contains("exceeds the limit") && e.contains("70000"),
        "{e}"
    );
    let mut png = png_bytes(3, 2, png::ColorType::Grayscale, png::BitDepth::Eight, &ASYM);
    png.truncate(png.len() - 20);
    write(&d, "t.png", &png);
    assert!(err_of(&d, "tpng.yaml", &yaml("t.png", "")).contains("PNG"));
    write(&d, "what.bmp", b"BM\0\0");
    assert!(err_of(&d, "bmp.yaml", &yaml("what.bmp", "")).contains("unsupported image"));
    assert!(err_of(&d, "notyaml.yaml", "image: [unclosed").contains("YAML"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn pgm_parser_reports_sizes_and_values() {
    let (w, h, max, s) = parse_pgm(b"P2 2 2 7 0 7 3 1", "x").expect("parses");
    assert_eq!((w, h, max), (2, 2, 7));
    assert_eq!(s, vec![0, 7, 3, 1]);
    assert!(matches!(
        parse_pgm(b"P6\n1 1\n255\n\0\0\0", "x"),
        Err(MapError::Image { .. })
    ));
    assert!(parse_pgm(b"P5\n0 3\n255\n", "x").is_err());
}

#[test]
fn movingai_grids_orientation_and_errors() {
    let text = "type octile\nheight 2\nwidth 4\nmap\n@.GT\n..S.\n";
    let g = parse_movingai(text, 2.0, "m.map").expect("parses");
    assert_eq!((g.width(), g.height(), g.resolution_m()), (4, 2, 2.0));
    assert_eq!(g.cell(0, 1), Some(Cell::Occupied)); // top-left '@'
    assert_eq!(g.cell(3, 1), Some(Cell::Occupied)); // 'T'
    assert_eq!(g.cell(2, 1), Some(Cell::Free)); // 'G'
    assert_eq!(g.cell(2, 0), Some(Cell::Free)); // 'S'
    assert_eq!(g.cell_at([1.0, 3.0]), Some(Cell::Occupied));
    // The header line `type` is optional (lak503d lacks it).
    assert!(parse_movingai("height 1\nwidth 1\nmap\n.\n", 1.0, "m").is_ok());
    let e = parse_movingai("height 2\nwidth 2\nmap\n..\n.\n", 1.0, "m.map").expect_err("short row");
    assert!(
        e.to_string().contains("line 5") && e.to_string().contains("width 2"),
        "{e}"
    );
    let e = parse_movingai("height 2\nwidth 2\nmap\n..\n", 1.0, "m.map").expect_err("few rows");
    assert!(e.to_string().contains("truncated"), "{e}");
    let e = parse_movingai("height 1\nwidth 2\nmap\n.x\n", 1.0, "m.map").expect_err("bad char");
    assert!(e.to_string().contains("'x'"), "{e}");
    assert!(parse_movingai("width 2\nmap\n..\n", 1.0, "m").is_err());
    assert!(parse_movingai("height 1\nwidth 1\nmap\n.\n", 0.0, "m").is_err());
    let e = load_movingai(Path::new("/nonexistent/x.map"), 1.0).expect_err("missing");
    assert!(e.to_string().contains("/nonexistent/x.map"), "{e}");
}

#[test]
fn tpcap_cases_parse_and_reject_inconsistent_counts() {
    let text = "1.0,2.0,0.5,8.0,9.0,-1.0,2,3,4,0,0,1,0,0,1,5,5,6,5,6,6,5,6\n";
    let c = parse_tpcap_case(text).expect("parses");
    assert_eq!((c.start.x, c.start.y, c.start.theta), (1.0, 2.0, 0.5));
    assert_eq!((c.goal.x, c.goal.y, c.goal.theta), (8.0, 9.0, -1.0));
    assert_eq!(c.obstacles.len(), 2);
    assert_eq!(c.obstacles[0].vertices_m().len(), 3);
    assert_eq!(c.obstacles[1].vertices_m().len(), 4);
    let b = c.bounds_m();
    assert_eq!(b, [-10.0, -10.0, 18.0, 19.0]);
    let w = c.world().expect("world");
    assert_eq!(w.polygons().len(), 2);
    // Headings are normalised.
    let c = parse_tpcap_case("0,0,7,0,0,-7,0").expect("no obstacles");
    assert!((c.start.theta - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-12);
    let e = parse_tpcap_case("0,0,0,1,1,0,1,3,0,0,1,0").expect_err("too few vertices");
    assert!(e.to_string().contains("exactly 14"), "{e}");
    assert!(parse_tpcap_case("0,0,0,1,1,0,1.5,3").is_err());
    assert!(
        parse_tpcap_case("0,0,abc,1,1,0,0")
            .expect_err("nan")
            .to_string()
            .contains("abc")
    );
}

#[test]
fn scenarios_resolve_paths_and_reject_unknown_keys() {
    let d = tmp_dir("scen");
    write(&d, "m.pgm", &p5(3, 2, &ASYM));
    write(&d, "m.yaml", yaml("m.pgm", "").as_bytes());
    write(
        &d,
        "g.map",
        b"type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n",
    );
    let robot = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/maps/robots/turtlebot3-burger.toml"
    );
    let base =
        format!("robot = \"{robot}\"\nstart = [10.5, -1.5, 0.0]\ngoal = [11.0, -1.8, 7.0]\n");
    let scen = |name: &str, text: &str| {
        let p = write(&d, name, text.as_bytes());
        load_scenario(&p)
    };
    let s = scen(
        "a.toml",
        &format!(
            "map = \"m.yaml\"\n{base}[[obstacles]]\npolygon_m = [[10, -2], [10.4, -2], [10.4, -1.6]]\n\
             [planner]\nheading_bins = 72\n"
        ),
    )
    .expect("loads");
    assert_eq!(s.name, "a");
    assert_eq!(s.world.grid().expect("grid").width(), 3);
    assert_eq!(s.world.polygons().len(), 1);
    assert_eq!(
        s.planner.get("heading_bins").and_then(|v| v.as_integer()),
        Some(72)
    );
    assert!((s.goal.theta - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-12);
    assert_eq!(s.goal_tolerance.position_m, 0.05);
    assert!(!s.world.allow_unknown);
    let s = scen(
        "b.toml",
        &format!("map = \"g.map\"\nmap_resolution_m = 0.25\nallow_unknown = true\n{base}"),
    )
    .expect("movingai scenario");
    assert_eq!(s.world.grid().expect("grid").resolution_m(), 0.25);
    assert!(s.world.allow_unknown);
    let e = scen("c.toml", &format!("map = \"g.map\"\n{base}")).expect_err("no resolution");
    assert!(e.to_string().contains("map_resolution_m"), "{e}");
    let e = scen("d.toml", &format!("map = \"m.yaml\"\nspeed = 3\n{base}")).expect_err("unknown");
    assert!(
        matches!(e, ScenarioError::Parse { .. }) && e.to_string().contains("speed"),
        "{e}"
    );
    let e = scen("e.toml", &format!("map = \"nope.yaml\"\n{base}")).expect_err("missing map");
    assert!(e.to_string().contains("nope.yaml"), "{e}");
    let e = scen("f.toml", &base).expect_err("no map");
    assert!(e.to_string().contains("`map`"), "{e}");
    let s = scen("g.toml", &format!("bounds_m = [0, 0, 5, 5]\n{base}")).expect("polygon world");
    assert!(s.world.grid().is_none());
    let e = scen(
        "h.toml",
        &format!("map = \"m.yaml\"\n{base}[[obstacles]]\npolygon_m = [[0, 0], [1, 1]]\n"),
    )
    .expect_err("degenerate polygon");
    assert!(e.to_string().contains("obstacles[0].polygon_m"), "{e}");
    // TPCAP case + robot.
    let case = write(&d, "Case0.csv", b"1,1,0,5,5,0,1,4,2,2,3,2,3,3,2,3\n");
    let tp = concat!(env!("CARGO_MANIFEST_DIR"), "/maps/robots/tpcap-car.toml");
    let s = Scenario::from_tpcap(&case, Path::new(tp)).expect("tpcap scenario");
    assert_eq!(s.name, "Case0");
    assert_eq!(s.robot.name, "tpcap-car");
    assert_eq!(s.world.polygons().len(), 1);
    assert_eq!(s.world.bounds_m(), [-9.0, -9.0, 15.0, 15.0]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn grids_reject_bad_sizes_and_keep_far_origins_exact() {
    assert!(OccupancyGrid::new(0, 5, 1.0, [0.0, 0.0], Cell::Free).is_err());
    assert!(matches!(
        OccupancyGrid::new(10_000, 10_000, 1.0, [0.0, 0.0], Cell::Free),
        Err(MapError::TooLarge { .. })
    ));
    assert!(OccupancyGrid::new(5, 5, f64::NAN, [0.0, 0.0], Cell::Free).is_err());
    let g = OccupancyGrid::new(100, 100, 0.05, [4.2e8, 1.0e9], Cell::Free).expect("grid");
    // A point 2.5 mm inside cell (37, 81), far from zero.
    let p = [4.2e8 + 37.0 * 0.05 + 0.0025, 1.0e9 + 81.0 * 0.05 + 0.0025];
    assert_eq!(g.world_to_cell(p), (37, 81));
    let c = g.cell_center_m(37, 81);
    assert!((c[0] - p[0] - 0.0225).abs() < 1e-6 && (c[1] - p[1] - 0.0225).abs() < 1e-6);
}

#[test]
fn tpcap_polygons_with_repeated_vertices_load_and_degenerate_ones_are_refused() {
    // Issue 14, hole 3: real TPCAP cases repeat vertices (one has 353 vertices, 163 distinct).
    // Obstacle 1: a 2 x 1 rectangle given with two repeats and a closing vertex (7 vertices,
    // 4 distinct); obstacle 2: a triangle whose closing repeat is itself repeated.
    let d = tmp_dir("tpcap-repeats");
    let case = write(
        &d,
        "Case7.csv",
        b"0,0,0,6,0,0,2,7,5,\
          2,2,4,2,4,2,4,3,2,3,2,3,2,2,\
          8,8,9,8,8,9,8,8,8,8\n",
    );
    let c = kinoplan::map::load_tpcap_case(&case).expect("repeats are dropped, not refused");
    assert_eq!(c.obstacles[0].vertices_m().len(), 4);
    assert_eq!(c.obstacles[1].vertices_m().len(), 3);
    assert_eq!(c.obstacles[0].repeated_vertices_dropped(), 3);
    assert_eq!(c.obstacles[1].repeated_vertices_dropped(), 2);
    assert_eq!(c.obstacles[0].area_m2(), 2.0);
    // The plan record reports the total.
    let tp = concat!(env!("CARGO_MANIFEST_DIR"), "/maps/robots/tpcap-car.toml");
    let s = Scenario::from_tpcap(&case, Path::new(tp)).expect("tpcap scenario");
    let planner = kinoplan::planner::Planner::new(
        s.robot.clone(),
        s.world.clone(),
        kinoplan::planner::PlannerConfig::default(),
    )
    .expect("planner");
    let record = kinoplan::evidence::plan_and_record(
        &planner,
        &kinoplan::evidence::Sources::default(),
        s.start,
        s.goal,
        s.goal_tolerance,
        &kinoplan::problem::Budget::default(),
    );
    assert_eq!(record.inputs.map.polygon_vertices_dropped, 5);
    let json = serde_json::to_value(&record).expect("json");
    assert_eq!(json["inputs"]["map"]["polygon_vertices_dropped"], 5);
    assert_eq!(
        json["inputs"]["map"]["obstacles_m"][0]
            .as_array()
            .map(Vec::len),
        Some(4)
    );
    // After dropping repeats only two distinct vertices remain: still refused, naming the file
    // and the obstacle.
    let bad = write(&d, "Case8.csv", b"0,0,0,6,0,0,1,5,2,2,2,2,4,2,4,2,2,2\n");
    let e = kinoplan::map::load_tpcap_case(&bad)
        .expect_err("degenerate after dropping repeats")
        .to_string();
    assert!(e.contains("Case8.csv") && e.contains("obstacle 1"), "{e}");
    assert!(e.contains("2 distinct vertices"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
