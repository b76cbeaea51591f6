//! `kinoplan render` and `kinoplan plan --svg` as a user runs them: valid SVG with the
//! elements the picture promises.

use std::path::Path;

use crate::common::cli::{self, code, kinoplan, stderr};
use kinoplan::map::{Cell, OccupancyGrid, write_ros_map};

/// A 8 m x 5 m room at 0.1 m with a wall from the bottom (x = 4 m, y < 3 m), a block of
/// unknown cells in the top right corner; written as `room.yaml` + `room.pgm`.
fn room(dir: &Path) -> std::path::PathBuf {
    let mut g = OccupancyGrid::new(80, 50, 0.1, [0.0, 0.0], Cell::Free).unwrap();
    g.fill_rect_m(3.95, 0.0, 4.05, 3.0, Cell::Occupied);
    g.fill_rect_m(7.0, 4.0, 8.0, 5.0, Cell::Unknown);
    let yaml = dir.join("room.yaml");
    write_ros_map(&g, &yaml, "room.pgm").unwrap();
    yaml
}

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("invalid SVG: {e}"))
}

fn points(node: roxmltree::Node<'_, '_>) -> Vec<(f64, f64)> {
    node.attribute("points")
        .unwrap()
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

fn by_id<'a>(doc: &'a roxmltree::Document<'a>, id: &str) -> Option<roxmltree::Node<'a, 'a>> {
    doc.descendants().find(|n| n.attribute("id") == Some(id))
}

fn with_class<'a>(doc: &'a roxmltree::Document<'a>, class: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split_whitespace().any(|w| w == class))
        })
        .collect()
}

#[test]
fn plan_svg_has_one_path_point_per_record_sample_and_the_plots() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (rec, svg) = (dir.path().join("plan.json"), dir.path().join("plan.svg"));
    let out = kinoplan(
        &[
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--robot",
            robot.to_str().unwrap(),
            "--start",
            "1.5,1.5,0",
            "--goal",
            "6.5,1.5,0",
            "--out",
            rec.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rec).unwrap()).unwrap();
    let n = record["path"].as_array().unwrap().len();
    assert!(n > 10);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = parse(&text);
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let path = by_id(&doc, "path").expect("the path polyline");
    assert_eq!(points(path).len(), n);
    // the path goes around the wall (top at y = 3 m)
    let max_y = record["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["y_m"].as_f64().unwrap())
        .fold(f64::MIN, f64::max);
    assert!(max_y > 3.0, "path top at {max_y} m");
    // world y up is pixel y down: the northmost sample is the topmost point
    let ys: Vec<f64> = record["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["y_m"].as_f64().unwrap())
        .collect();
    let north = ys
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    let px = points(path);
    let top = px
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
        .unwrap()
        .0;
    assert!(
        (ys[north] - ys[top]).abs() < 1e-9,
        "the picture is mirrored"
    );
    assert!(px[0].0 < px[n - 1].0, "west-east flipped");
    let raster = by_id(&doc, "raster").expect("the map raster");
    assert_eq!(raster.attribute("data-cells"), Some("80x50"));
    assert!(
        raster
            .attribute("href")
            .unwrap()
            .starts_with("data:image/png;base64,")
    );
    // the runs tile the samples: run k covers samples from..=to, the next starts at `to`
    let runs = with_class(&doc, "run");
    assert!(!runs.is_empty());
    let mut next = 0usize;
    for r in &runs {
        let from: usize = r.attribute("data-from").unwrap().parse().unwrap();
        let to: usize = r.attribute("data-to").unwrap().parse().unwrap();
        assert_eq!(from, next);
        assert!(to > from);
        if r.tag_name().name() == "polyline" {
            assert_eq!(points(*r).len(), to - from + 1);
        }
        next = to;
    }
    assert_eq!(next, n - 1);
    // speed and wheel-speed plots with the limits of warehouse-amr: 1.5 m/s, 0.5 m/s
    // reverse, 15 rad/s wheels
    let speed = by_id(&doc, "speed-plot").expect("speed plot");
    let limits: Vec<f64> = speed
        .descendants()
        .filter(|n| n.attribute("class") == Some("limit"))
        .map(|n| n.attribute("data-value").unwrap().parse().unwrap())
        .collect();
    assert_eq!(limits, vec![1.5, -0.5]);
    let cmd = by_id(&doc, "command-plot").expect("wheel plot");
    let limits: Vec<f64> = cmd
        .descendants()
        .filter(|n| n.attribute("class") == Some("limit"))
        .map(|n| n.attribute("data-value").unwrap().parse().unwrap())
        .collect();
    assert_eq!(limits, vec![15.0, -15.0]);
    assert!(text.contains("wheel_left_radps") && text.contains("wheel_right_radps"));
    assert!(by_id(&doc, "start").is_some() && by_id(&doc, "goal").is_some());
    assert!(by_id(&doc, "scale-bar").is_some());

    // render from the record gives the same picture
    let again = dir.path().join("again.svg");
    let out = kinoplan(
        &[
            "render",
            rec.to_str().unwrap(),
            "-o",
            again.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);
}

#[test]
fn reverse_runs_are_coloured_and_the_first_violation_is_marked() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    // forward 1 m along +x, then back 0.6 m: samples 0..=4 forward, 4..=7 reverse
    let path = dir.path().join("p.csv");
    std::fs::write(
        &path,
        "x_m,y_m,theta_rad\n1.0,1.0,0\n1.25,1.0,0\n1.5,1.0,0\n1.75,1.0,0\n2.0,1.0,0\n1.8,1.0,0\n1.6,1.0,0\n1.4,1.0,0\n",
    )
    .unwrap();
    let report = dir.path().join("check.json");
    std::fs::write(
        &report,
        r#"{"feasible":false,"violations":[{"kind":"reverse_forbidden","label":"control_error","index":5,"s_m":1.2,"value":-1.0,"limit":0.0,"message":"this robot cannot reverse"},{"kind":"collision","index":6}]}"#,
    )
    .unwrap();
    let svg = dir.path().join("c.svg");
    let robot = cli::root().join("maps/robots/compact-car.toml");
    let out = kinoplan(
        &[
            "render",
            "--map",
            map.to_str().unwrap(),
            "--path",
            path.to_str().unwrap(),
            "--robot",
            robot.to_str().unwrap(),
            "--check",
            report.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = parse(&text);
    assert_eq!(points(by_id(&doc, "path").unwrap()).len(), 8);
    let fwd = with_class(&doc, "forward");
    let rev = with_class(&doc, "reverse");
    assert_eq!((fwd.len(), rev.len()), (1, 1));
    assert_eq!(points(fwd[0]).len(), 5);
    assert_eq!(points(rev[0]).len(), 4);
    assert_eq!(
        rev[0].attribute("stroke"),
        Some(kinoplan::render::colour::REVERSE)
    );
    assert_ne!(
        fwd[0].attribute("stroke"),
        rev[0].attribute("stroke"),
        "forward and reverse share a colour"
    );
    // one cusp, at sample 4: its footprint is drawn dashed
    let cusps: Vec<_> = with_class(&doc, "footprint")
        .into_iter()
        .filter(|n| n.attribute("data-cusp") == Some("true"))
        .collect();
    assert_eq!(cusps.len(), 1);
    // the violation group sits on sample 5 (x = 1.8 m): its footprint polygon contains the
    // pixel of (1.8, 1.0)
    let v = by_id(&doc, "violation").expect("violation marked");
    assert_eq!(v.attribute("data-kind"), Some("reverse_forbidden"));
    assert!(text.contains("first violation: reverse_forbidden at s = 1.20 m"));
    let path_pts = points(by_id(&doc, "path").unwrap());
    let (px, py) = path_pts[5];
    let ring = v
        .descendants()
        .find(|n| n.tag_name().name() == "circle")
        .unwrap();
    let cx: f64 = ring.attribute("cx").unwrap().parse().unwrap();
    let cy: f64 = ring.attribute("cy").unwrap().parse().unwrap();
    assert!((cx - px).abs() < 0.2 && (cy - py).abs() < 0.2);
}

#[test]
fn map_alone_and_large_maps_are_downsampled() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    let svg = dir.path().join("m.svg");
    let out = kinoplan(
        &[
            "render",
            "--map",
            map.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = parse(&text);
    assert!(by_id(&doc, "path").is_none());
    assert!(text.contains("80 x 50 cells"));
    // a 4000 x 300 grid: downsampled by 3 to 1334 x 100, and the SVG stays small
    let mut g = OccupancyGrid::new(4000, 300, 0.05, [-10.0, 5.0], Cell::Free).unwrap();
    g.fill_rect_m(0.0, 6.0, 150.0, 6.06, Cell::Occupied);
    let big = dir.path().join("big.yaml");
    write_ros_map(&g, &big, "big.pgm").unwrap();
    let svg = dir.path().join("big.svg");
    let out = kinoplan(
        &[
            "render",
            "--map",
            big.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = parse(&text);
    let r = by_id(&doc, "raster").unwrap();
    assert_eq!(r.attribute("data-downsample"), Some("3"));
    assert_eq!(r.attribute("data-cells"), Some("1334x100"));
    assert!(text.len() < 60_000, "SVG of {} bytes", text.len());
}

#[test]
fn bad_inputs_exit_2_with_one_sentence() {
    let dir = tempfile::tempdir().unwrap();
    let out = kinoplan(&["render"], None);
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("nothing to draw"), "{}", stderr(&out));
    let junk = dir.path().join("junk.json");
    std::fs::write(&junk, "{\"schema\": 3").unwrap();
    let out = kinoplan(&["render", junk.to_str().unwrap()], None);
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("junk.json"), "{}", stderr(&out));
    std::fs::write(&junk, "{\"path\": []}").unwrap();
    let out = kinoplan(&["render", junk.to_str().unwrap()], None);
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("not a plan record"),
        "{}",
        stderr(&out)
    );
    let out = kinoplan(
        &[
            "render",
            "--map",
            dir.path().join("none.yaml").to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("none.yaml"), "{}", stderr(&out));
    // refuses to overwrite its input
    let map = room(dir.path());
    let out = kinoplan(
        &[
            "render",
            "--map",
            map.to_str().unwrap(),
            "-o",
            map.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 2);
    assert!(
        std::fs::read_to_string(&map)
            .unwrap()
            .contains("image: room.pgm")
    );
}

#[test]
fn a_plan_record_with_a_filled_check_marks_its_first_violation() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let rec = dir.path().join("plan.json");
    let out = kinoplan(
        &[
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--robot",
            robot.to_str().unwrap(),
            "--start",
            "1.0,1.0,0",
            "--goal",
            "3.0,1.0,0",
            "--out",
            rec.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rec).unwrap()).unwrap();
    let n = record["path"].as_array().unwrap().len();
    let k = n / 2;
    let (x, y) = (
        record["path"][k]["x_m"].as_f64().unwrap(),
        record["path"][k]["y_m"].as_f64().unwrap(),
    );
    record["check"] = serde_json::json!({
        "feasible": false,
        "violations": [{"kind": "speed_exceeded", "label": "control_error", "index": k,
                        "s_m": record["path"][k]["s_m"], "value": 2.0, "limit": 1.5,
                        "message": "2.0 m/s > 1.5 m/s"}]
    });
    let checked = dir.path().join("checked.json");
    std::fs::write(&checked, serde_json::to_string(&record).unwrap()).unwrap();
    let svg = dir.path().join("c.svg");
    let out = kinoplan(
        &[
            "render",
            checked.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = parse(&text);
    let v = by_id(&doc, "violation").expect("violation marked");
    assert_eq!(v.attribute("data-kind"), Some("speed_exceeded"));
    let ring = v
        .descendants()
        .find(|n| n.tag_name().name() == "circle")
        .unwrap();
    let cx: f64 = ring.attribute("cx").unwrap().parse().unwrap();
    let (px, _) = points(by_id(&doc, "path").unwrap())[k];
    assert!(
        (cx - px).abs() < 0.2,
        "marked at {cx}, sample {k} at {px} ({x}, {y})"
    );
    // the same report given with --check over the record without one
    let out = kinoplan(
        &[
            "render",
            rec.to_str().unwrap(),
            "--check",
            checked.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&svg).unwrap(), text);
    // a record whose check passed: no mark
    record["check"] = serde_json::json!({"feasible": true, "violations": []});
    std::fs::write(&checked, serde_json::to_string(&record).unwrap()).unwrap();
    let out = kinoplan(
        &[
            "render",
            checked.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(by_id(&parse(&text), "violation").is_none());
    assert!(text.contains("check: feasible"));
}
