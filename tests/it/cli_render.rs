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
    // the cells the frame shows (the whole 8 m x 5 m room: the 2 m margin reaches its walls)
    let raster = by_id(&doc, "raster").expect("the map cells");
    assert_eq!(raster.attribute("data-cells"), Some("80x50"));
    assert_eq!(raster.attribute("data-drawn"), Some("rects"));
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
    // a margin with the whole-map frame, or not a number of metres
    let map = room(dir.path());
    for (args, want) in [
        (
            &["--frame", "map", "--crop-m", "2"][..],
            "--crop-m 2: a margin",
        ),
        (
            &["--crop-m", "nan"][..],
            "--crop-m NaN: must be a finite number",
        ),
        (
            &["--frame", "whole"][..],
            "invalid value 'whole' for '--frame",
        ),
    ] {
        let mut a = vec!["render", "--map", map.to_str().unwrap()];
        a.extend_from_slice(args);
        let out = kinoplan(&a, None);
        assert_eq!(code(&out), 2);
        assert!(stderr(&out).contains(want), "{}", stderr(&out));
    }
    // refuses to overwrite its input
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

// ---- issue 20, "Pictures": what a user sees in `plan --svg` and `render` ----

/// A 30 m x 20 m hall at 0.1 m, walls all round, a wall at x = 15 m from y = 0 to 12 m, and
/// an unknown block at x 25..30, y 15..20; written as `hall.yaml` + `hall.pgm`.
fn hall(dir: &Path) -> std::path::PathBuf {
    let mut g = OccupancyGrid::new(300, 200, 0.1, [0.0, 0.0], Cell::Free).unwrap();
    g.fill_rect_m(0.0, 0.0, 30.0, 0.2, Cell::Occupied);
    g.fill_rect_m(0.0, 19.8, 30.0, 20.0, Cell::Occupied);
    g.fill_rect_m(0.0, 0.0, 0.2, 20.0, Cell::Occupied);
    g.fill_rect_m(29.8, 0.0, 30.0, 20.0, Cell::Occupied);
    g.fill_rect_m(14.95, 0.0, 15.05, 12.0, Cell::Occupied);
    g.fill_rect_m(25.0, 15.0, 30.0, 20.0, Cell::Unknown);
    let yaml = dir.join("hall.yaml");
    write_ros_map(&g, &yaml, "hall.pgm").unwrap();
    // write_ros_map writes unknown as 205 (p = 0.196) with free_thresh 0.25, which reads back
    // as free; ROS map_saver's 0.196 keeps it unknown
    let text = std::fs::read_to_string(&yaml).unwrap();
    std::fs::write(
        &yaml,
        text.replace("free_thresh: 0.25", "free_thresh: 0.196"),
    )
    .unwrap();
    yaml
}

/// Runs `plan` from flags on `map` and returns the record and the SVG text.
fn plan_svg(
    dir: &Path,
    map: &Path,
    robot: &Path,
    start: &str,
    goal: &str,
    extra: &[&str],
) -> (serde_json::Value, String) {
    let (rec, svg) = (dir.join("plan.json"), dir.join("plan.svg"));
    let mut args = vec![
        "plan",
        "--map",
        map.to_str().unwrap(),
        "--robot",
        robot.to_str().unwrap(),
        "--start",
        start,
        "--goal",
        goal,
        "--out",
        rec.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = kinoplan(&args, None);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let record = serde_json::from_str(&std::fs::read_to_string(&rec).unwrap()).unwrap();
    (record, std::fs::read_to_string(&svg).unwrap())
}

fn num(node: roxmltree::Node<'_, '_>, attr: &str) -> f64 {
    node.attribute(attr)
        .unwrap_or_else(|| panic!("no {attr} on {node:?}"))
        .parse()
        .unwrap()
}

/// The map panel's frame `[x, y, w, h]`, pixels: the first rect of `<g id="map">`.
fn map_rect(doc: &roxmltree::Document<'_>) -> [f64; 4] {
    let r = by_id(doc, "map")
        .unwrap()
        .children()
        .find(|n| n.tag_name().name() == "rect")
        .unwrap();
    [num(r, "x"), num(r, "y"), num(r, "width"), num(r, "height")]
}

/// The world -> pixel map of the picture `(scale px/m, x0, y0)` with px = x0 + x * scale and
/// py = y0 - y * scale, from the path samples farthest apart in x.
fn world_to_px(doc: &roxmltree::Document<'_>, record: &serde_json::Value) -> (f64, f64, f64) {
    let pts = points(by_id(doc, "path").unwrap());
    let path = record["path"].as_array().unwrap();
    let x = |i: usize| path[i]["x_m"].as_f64().unwrap();
    let y = |i: usize| path[i]["y_m"].as_f64().unwrap();
    let by_x = |a: &usize, b: &usize| x(*a).total_cmp(&x(*b));
    let (a, b) = (
        (0..path.len()).min_by(by_x).unwrap(),
        (0..path.len()).max_by(by_x).unwrap(),
    );
    assert!(x(b) - x(a) > 0.5, "the path must move in x");
    let scale = (pts[b].0 - pts[a].0) / (x(b) - x(a));
    (scale, pts[a].0 - x(a) * scale, pts[a].1 + y(a) * scale)
}

fn legend_labels(doc: &roxmltree::Document<'_>) -> Vec<String> {
    with_class(doc, "legend")
        .iter()
        .map(|g| {
            g.descendants()
                .find(|n| n.tag_name().name() == "text")
                .and_then(|t| t.text())
                .unwrap_or_default()
                .to_string()
        })
        .collect()
}

/// The warehouse AMR's footprint radius (half its diagonal), metres.
const AMR_RADIUS_M: f64 = 0.531_224;

/// Issue 20: `plan --svg` framed the whole map, so a short manoeuvre was tiny. It frames the
/// path and footprints plus the 2 m margin; `--svg-frame map` shows the whole map.
#[test]
fn plan_svg_frames_the_manoeuvre_unless_asked_for_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (record, svg) = plan_svg(dir.path(), &map, &robot, "5,5,0", "9,6,0", &[]);
    let doc = parse(&svg);
    let (scale, x0, y0) = world_to_px(&doc, &record);
    let [rx, ry, rw, rh] = map_rect(&doc);
    // the frame in metres
    let frame = [
        (rx - x0) / scale,
        (y0 - (ry + rh)) / scale,
        (rx + rw - x0) / scale,
        (y0 - ry) / scale,
    ];
    let path = record["path"].as_array().unwrap();
    let xs = path.iter().map(|s| s["x_m"].as_f64().unwrap());
    let ys = path.iter().map(|s| s["y_m"].as_f64().unwrap());
    let (min_x, max_x) = (
        xs.clone().fold(f64::MAX, f64::min),
        xs.fold(f64::MIN, f64::max),
    );
    let (min_y, max_y) = (
        ys.clone().fold(f64::MAX, f64::min),
        ys.fold(f64::MIN, f64::max),
    );
    let g = AMR_RADIUS_M + 2.0;
    let want = [min_x - g, min_y - g, max_x + g, max_y + g];
    for k in 0..4 {
        assert!(
            (frame[k] - want[k]).abs() < 0.02,
            "frame {frame:?}, want the path box grown by {g} m: {want:?}"
        );
    }
    // the manoeuvre fills the panel: about 900 px for about 9 m
    assert!(scale > 80.0, "{scale} px/m");
    // every footprint lies inside the frame
    for f in with_class(&doc, "footprint") {
        if f.tag_name().name() == "polygon" {
            for (x, y) in points(f) {
                assert!(x > rx && x < rx + rw && y > ry && y < ry + rh, "{x},{y}");
            }
        }
    }
    // the whole map on request: 30 m x 20 m
    let (record, svg) = plan_svg(
        dir.path(),
        &map,
        &robot,
        "5,5,0",
        "9,6,0",
        &["--svg-frame", "map"],
    );
    let doc = parse(&svg);
    let (scale, _, _) = world_to_px(&doc, &record);
    let [_, _, rw, rh] = map_rect(&doc);
    assert!((rw / scale - 30.0).abs() < 0.01 && (rh / scale - 20.0).abs() < 0.01);
}

/// Issue 20: the scale bar's translucent box sat on the map and hid what was under it. It is
/// drawn outside the map frame.
#[test]
fn the_scale_bar_covers_nothing_on_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    for extra in [&[][..], &["--svg-frame", "map"][..]] {
        let (_, svg) = plan_svg(dir.path(), &map, &robot, "5,5,0", "9,6,0", extra);
        let doc = parse(&svg);
        let [rx, ry, rw, rh] = map_rect(&doc);
        let bar = by_id(&doc, "scale-bar").expect("a scale bar");
        let mut n = 0;
        for e in bar.descendants().filter(|n| n.is_element() && *n != bar) {
            // every coordinate the bar's parts use, as (x, y) pixels
            let mut pts: Vec<(f64, f64)> = Vec::new();
            match e.tag_name().name() {
                "rect" => {
                    let (x, y) = (num(e, "x"), num(e, "y"));
                    pts.extend([(x, y), (x + num(e, "width"), y + num(e, "height"))]);
                }
                "text" => pts.push((num(e, "x"), num(e, "y") - 12.0)),
                "path" => {
                    let d = e.attribute("d").unwrap();
                    let (mut x, mut y) = (0.0, 0.0);
                    for tok in d.split_whitespace() {
                        let (c, rest) = tok.split_at(1);
                        match c {
                            "M" => {
                                let (a, b) = rest.split_once(',').unwrap();
                                (x, y) = (a.parse().unwrap(), b.parse().unwrap());
                            }
                            "V" => y = rest.parse().unwrap(),
                            "H" => x = rest.parse().unwrap(),
                            _ => panic!("unexpected path command {tok}"),
                        }
                        pts.push((x, y));
                    }
                }
                _ => {}
            }
            for (x, y) in pts {
                n += 1;
                let inside = x > rx && x < rx + rw && y > ry && y < ry + rh;
                assert!(!inside, "scale bar part at ({x}, {y}) is on the map");
            }
        }
        assert!(n >= 3);
    }
}

/// Issue 20: the first violation's text ran off the right edge. Every line of text stays
/// within the picture (at a generous 0.55 em a character), and the long message is all there.
#[test]
fn a_long_violation_text_is_wrapped_inside_the_picture() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    let path = dir.path().join("p.csv");
    std::fs::write(
        &path,
        "x_m,y_m,theta_rad\n1.0,1.0,0\n2.0,1.0,0\n3.0,1.0,0\n",
    )
    .unwrap();
    let message = format!(
        "the motion from pose 0 to pose 1 overlaps an occupied map cell at (1.000, 1.000, 0.0000), \
s = 0.000 m, and then a much longer explanation follows {} with a path /{}",
        "word ".repeat(40),
        "very-long-segment/".repeat(8)
    );
    let report = dir.path().join("check.json");
    let v = serde_json::json!({"feasible": false, "violations": [
        {"kind": "collision", "index": 1, "s_m": 1.0, "message": message}]});
    std::fs::write(&report, v.to_string()).unwrap();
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
    let width = num(doc.root_element(), "width");
    let mut all = String::new();
    for t in doc.descendants().filter(|n| n.tag_name().name() == "text") {
        let s = t.text().unwrap_or_default();
        all.push_str(s);
        if t.attribute("text-anchor").is_some() {
            continue; // short labels placed by their middle or end
        }
        let size = t
            .attribute("font-size")
            .or_else(|| t.ancestors().find_map(|a| a.attribute("font-size")))
            .unwrap()
            .parse::<f64>()
            .unwrap();
        let right = num(t, "x") + 0.55 * size * s.chars().count() as f64;
        assert!(right <= width, "text runs to {right} px of {width}: {s}");
    }
    // nothing of the message is lost (lines join at spaces or inside a long word)
    let squeeze = |s: &str| s.replace(' ', "");
    assert!(squeeze(&all).contains(&squeeze(&message)));
}

/// Issue 20: the legend listed "rotate in place" for cars and "unknown" without unknown cells.
/// It lists what the picture draws.
#[test]
fn the_legend_lists_what_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    // a car: forward (and maybe reverse), never a rotation; no unknown cells near x 5..9
    let car = cli::root().join("maps/robots/compact-car.toml");
    let (record, svg) = plan_svg(dir.path(), &map, &car, "5,5,0", "10,5,0", &[]);
    let doc = parse(&svg);
    let labels = legend_labels(&doc);
    assert!(!labels.iter().any(|l| l == "rotate in place"), "{labels:?}");
    assert!(!labels.iter().any(|l| l == "unknown"), "{labels:?}");
    let unknown_rects = |doc: &roxmltree::Document<'_>| {
        with_class(doc, "unknown")
            .iter()
            .flat_map(|g| g.children().filter(|n| n.tag_name().name() == "rect"))
            .count()
    };
    assert_eq!(unknown_rects(&doc), 0);
    for l in ["forward", "start", "goal", "occupied"] {
        assert!(labels.iter().any(|x| x == l), "{l} missing from {labels:?}");
    }
    let motions: Vec<&str> = record["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["motion"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels.iter().any(|l| l == "reverse"),
        motions[..motions.len() - 1].contains(&"reverse")
    );
    // the whole hall holds unknown cells: listed, and drawn
    let (_, svg) = plan_svg(
        dir.path(),
        &map,
        &car,
        "5,5,0",
        "10,5,0",
        &["--svg-frame", "map"],
    );
    let doc = parse(&svg);
    assert!(legend_labels(&doc).iter().any(|l| l == "unknown"));
    assert!(unknown_rects(&doc) > 0);
    // a diff-drive robot turning in place: listed
    let amr = cli::root().join("maps/robots/warehouse-amr.toml");
    let (_, svg) = plan_svg(dir.path(), &map, &amr, "5,5,0", "5,5,1.5", &[]);
    let doc = parse(&svg);
    assert!(!with_class(&doc, "rotate").is_empty());
    assert!(legend_labels(&doc).iter().any(|l| l == "rotate in place"));
}

/// Issue 20: plans from flags were titled "plan · robot" with no map name.
#[test]
fn a_plan_from_flags_names_its_map_in_the_title() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (_, svg) = plan_svg(dir.path(), &map, &robot, "5,5,0", "9,6,0", &[]);
    let doc = parse(&svg);
    let title = doc
        .descendants()
        .find(|n| n.tag_name().name() == "text")
        .and_then(|t| t.text())
        .unwrap();
    assert_eq!(title, "hall.yaml · warehouse-amr · planned");
}

/// Issue 20: on straights the left wheel's line hid the right one. The left is drawn wide and
/// pale, the right thin and dashed over it, in their own colours.
#[test]
fn both_wheel_tracks_show_on_straights() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (_, svg) = plan_svg(dir.path(), &map, &robot, "5,5,0", "10,5,0", &[]);
    let doc = parse(&svg);
    let cmd = by_id(&doc, "command-plot").unwrap();
    let series: Vec<_> = cmd
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .collect();
    let labels: Vec<_> = series.iter().map(|s| s.attribute("data-label")).collect();
    // document order: the left wheel first, so the right one is drawn over it
    assert_eq!(
        labels,
        vec![Some("wheel_left_radps"), Some("wheel_right_radps")]
    );
    let (l, r) = (series[0], series[1]);
    // on a straight the two lines are the same points
    assert_eq!(points(l), points(r));
    assert_ne!(l.attribute("stroke"), r.attribute("stroke"));
    let w = |n: roxmltree::Node<'_, '_>| num(n, "stroke-width");
    assert!(
        w(l) >= w(r) + 2.0,
        "the lower line must show around the upper one"
    );
    assert!(r.attribute("stroke-dasharray").is_some());
}

/// Issue 20: no coordinate axes. The map frame carries metre ticks at the world position they
/// name, for a plan and for `render --map`.
#[test]
fn the_map_frame_has_metre_ticks() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (record, svg) = plan_svg(dir.path(), &map, &robot, "5,5,0", "9,6,0", &[]);
    let doc = parse(&svg);
    let (scale, x0, y0) = world_to_px(&doc, &record);
    let ticks = by_id(&doc, "ticks").expect("ticks");
    let lines: Vec<_> = ticks
        .descendants()
        .filter(|n| n.tag_name().name() == "line")
        .collect();
    let (mut nx, mut ny) = (0, 0);
    for t in &lines {
        let v = num(*t, "data-value-m");
        let class = t.attribute("class").unwrap();
        if class.contains('x') {
            nx += 1;
            assert!((num(*t, "x1") - (x0 + v * scale)).abs() < 0.2, "x tick {v}");
        } else {
            ny += 1;
            assert!((num(*t, "y1") - (y0 - v * scale)).abs() < 0.2, "y tick {v}");
        }
        assert_eq!(v, v.round(), "ticks on whole metres here");
    }
    assert!(nx >= 5 && ny >= 3, "{nx} x ticks, {ny} y ticks");
    // labelled with their values
    let labels: Vec<&str> = ticks.descendants().filter_map(|n| n.text()).collect();
    assert!(labels.contains(&"6") && labels.contains(&"x_m") && labels.contains(&"y_m"));
    // render --map: the whole hall, ticks every 5 m
    let out_svg = dir.path().join("m.svg");
    let out = kinoplan(
        &[
            "render",
            "--map",
            map.to_str().unwrap(),
            "-o",
            out_svg.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let text = std::fs::read_to_string(&out_svg).unwrap();
    let doc = parse(&text);
    let ticks = by_id(&doc, "ticks").expect("ticks on render --map");
    let xs: Vec<f64> = ticks
        .descendants()
        .filter(|n| n.attribute("class") == Some("tick x"))
        .map(|n| num(n, "data-value-m"))
        .collect();
    assert_eq!(xs, vec![0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0]);
}

/// Issue 20: walls turned blurry when cropped (a PNG upscaled). The cells are vector
/// rectangles, so the wall at x 14.95..15.05 m has sharp edges at its cells at any zoom.
#[test]
fn occupied_cells_are_crisp_rectangles() {
    let dir = tempfile::tempdir().unwrap();
    let map = hall(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (record, svg) = plan_svg(dir.path(), &map, &robot, "13,5,0", "17,5,0", &[]);
    let doc = parse(&svg);
    let (scale, x0, y0) = world_to_px(&doc, &record);
    let raster = by_id(&doc, "raster").unwrap();
    assert!(
        !raster.descendants().any(|n| n.tag_name().name() == "image"),
        "the cells are an upscaled image"
    );
    let groups = with_class(&doc, "occupied");
    assert_eq!(groups.len(), 1);
    let wall = groups[0]
        .children()
        .filter(|n| n.tag_name().name() == "rect")
        .map(|r| {
            let (x, y) = ((num(r, "x") - x0) / scale, (y0 - num(r, "y")) / scale);
            (
                x,
                x + num(r, "width") / scale,
                y - num(r, "height") / scale,
                y,
            )
        })
        .find(|&(xa, xb, _, _)| xa > 14.0 && xb < 16.0)
        .expect("the wall's rectangle");
    // one rectangle: whole cells (0.1 m) around x = 15 m, from the frame's bottom to y = 12 m
    let cells = (wall.1 - wall.0) / 0.1;
    assert!((cells - cells.round()).abs() < 0.05 && cells.round() >= 1.0);
    assert!(wall.0 <= 14.95 + 1e-6 && wall.1 >= 15.05 - 1e-6, "{wall:?}");
    assert!((wall.3 - 12.0).abs() < 0.01, "{wall:?}");
}

/// Issue 18 item 7: a robot named with U+FFFE (a character XML forbids) gave an SVG that does
/// not parse. Text is filtered to what XML allows.
#[test]
fn a_robot_name_with_a_noncharacter_gives_valid_svg() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    let toml = std::fs::read_to_string(cli::root().join("maps/robots/warehouse-amr.toml"))
        .unwrap()
        .replace(
            "name = \"warehouse-amr\"",
            r#"name = "amr\uFFFEx\uFFFF\u0007<&>""#,
        );
    assert!(toml.contains(r"\uFFFE"));
    let robot = dir.path().join("odd.toml");
    std::fs::write(&robot, toml).unwrap();
    let (_, svg) = plan_svg(dir.path(), &map, &robot, "1.5,1.5,0", "2.5,1.5,0", &[]);
    let doc = parse(&svg);
    let title = doc
        .descendants()
        .find(|n| n.tag_name().name() == "text")
        .and_then(|t| t.text())
        .unwrap();
    assert!(title.contains("amr\u{FFFD}x\u{FFFD} <&>"), "{title}");
}

/// A plan record's check holds a `path` and a `trajectory` report; render read only a
/// top-level `violations`, so a `self_check_failed` picture lacked its first violation. The
/// path report's first violation is marked at its sample; a trajectory violation alone at its
/// pose.
#[test]
fn a_self_check_failed_record_marks_its_first_violation() {
    let dir = tempfile::tempdir().unwrap();
    let map = room(dir.path());
    let robot = cli::root().join("maps/robots/warehouse-amr.toml");
    let (mut record, _) = plan_svg(dir.path(), &map, &robot, "1.0,1.0,0", "3.0,1.0,0", &[]);
    let n = record["path"].as_array().unwrap().len();
    let k = n / 3;
    let lateral = serde_json::json!({"kind": "lateral_motion", "label": "evaluation_error",
        "index": k, "s_m": record["path"][k]["s_m"], "message": "sideways"});
    // a trajectory violation: its index counts trajectory samples, its pose is given
    let pose = serde_json::json!({"x_m": 2.5, "y_m": 1.0, "theta_rad": 0.0});
    let speed = serde_json::json!({"kind": "speed_exceeded", "label": "evaluation_error",
        "index": 0, "pose": pose, "message": "too fast"});
    record["status"] = "self_check_failed".into();
    record["check"]["feasible"] = false.into();
    record["check"]["path"]["feasible"] = false.into();
    record["check"]["path"]["violations"] = serde_json::json!([lateral]);
    record["check"]["trajectory"]["violations"] = serde_json::json!([speed]);
    let rec = dir.path().join("failed.json");
    std::fs::write(&rec, record.to_string()).unwrap();
    let render = |rec: &Path| {
        let svg = dir.path().join("f.svg");
        let out = kinoplan(
            &["render", rec.to_str().unwrap(), "-o", svg.to_str().unwrap()],
            None,
        );
        assert_eq!(code(&out), 0, "{}", stderr(&out));
        std::fs::read_to_string(&svg).unwrap()
    };
    let text = render(&rec);
    let doc = parse(&text);
    let v = by_id(&doc, "violation").expect("the first violation is marked");
    assert_eq!(v.attribute("data-kind"), Some("lateral_motion"));
    let ring = v
        .descendants()
        .find(|n| n.tag_name().name() == "circle")
        .unwrap();
    let (px, py) = points(by_id(&doc, "path").unwrap())[k];
    assert!((num(ring, "cx") - px).abs() < 0.2 && (num(ring, "cy") - py).abs() < 0.2);
    assert!(text.contains("first violation: lateral_motion"));
    // only the trajectory's violation: marked at its pose, not at trajectory index 0
    record["check"]["path"]["violations"] = serde_json::json!([]);
    std::fs::write(&rec, record.to_string()).unwrap();
    let text = render(&rec);
    let doc = parse(&text);
    let v = by_id(&doc, "violation").expect("the trajectory violation is marked");
    assert_eq!(v.attribute("data-kind"), Some("speed_exceeded"));
    let (scale, x0, y0) = world_to_px(&doc, &record);
    let ring = v
        .descendants()
        .find(|n| n.tag_name().name() == "circle")
        .unwrap();
    assert!((num(ring, "cx") - (x0 + 2.5 * scale)).abs() < 0.2);
    assert!((num(ring, "cy") - (y0 - 1.0 * scale)).abs() < 0.2);
}
