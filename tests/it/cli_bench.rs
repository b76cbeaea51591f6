//! `kinoplan bench` as a user runs it: generated panels, results order independent of
//! threads and of the order files are given, shards that add up to the whole, exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::cli::{self, code, stderr, stdout};
use kinoplan::map::{Cell, OccupancyGrid, write_ros_map};

fn run(args: &[&str], threads: usize, cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinoplan"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .current_dir(cwd)
        .output()
        .expect("the kinoplan binary runs")
}

/// A 6 m x 4 m room at 0.1 m with a box in the middle, `room.yaml`.
fn room(dir: &Path) -> PathBuf {
    let mut g = OccupancyGrid::new(60, 40, 0.1, [0.0, 0.0], Cell::Free).unwrap();
    g.fill_rect_m(2.5, 1.5, 3.5, 2.5, Cell::Occupied);
    let yaml = dir.join("room.yaml");
    write_ros_map(&g, &yaml, "room.pgm").unwrap();
    yaml
}

fn robot() -> String {
    cli::root()
        .join("maps/robots/warehouse-amr.toml")
        .display()
        .to_string()
}

fn generate(dir: &Path, seed: &str, out: &str) -> Output {
    run(
        &[
            "bench",
            "--generate",
            "--map",
            "room.yaml",
            "--robot",
            &robot(),
            "--pairs",
            "6",
            "--seed",
            seed,
            "--min-distance-m",
            "2.0",
            "-o",
            out,
        ],
        1,
        dir,
    )
}

fn results(path: &Path) -> Vec<serde_json::Value> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(v["schema"], "kinoplan/bench/v1");
    v["results"].as_array().unwrap().clone()
}

/// The deterministic part of a result row (everything except wall-clock timings).
fn key(r: &serde_json::Value) -> String {
    let mut r = r.clone();
    let o = r.as_object_mut().unwrap();
    o.retain(|k, _| !k.ends_with("_ms"));
    serde_json::to_string(&r).unwrap()
}

#[test]
fn generated_panels_are_seeded_valid_and_far_enough_apart() {
    let dir = tempfile::tempdir().unwrap();
    room(dir.path());
    let out = generate(dir.path(), "7", "a.jsonl");
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let out = generate(dir.path(), "7", "b.jsonl");
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let out = generate(dir.path(), "8", "c.jsonl");
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let a = std::fs::read_to_string(dir.path().join("a.jsonl")).unwrap();
    let b = std::fs::read_to_string(dir.path().join("b.jsonl")).unwrap();
    let c = std::fs::read_to_string(dir.path().join("c.jsonl")).unwrap();
    assert_eq!(a, b, "same seed, different panel");
    assert_ne!(a.lines().nth(1), c.lines().nth(1), "seed ignored");
    let panel = kinoplan::panel::Panel::parse(&a, "a.jsonl").unwrap();
    assert_eq!(panel.problems.len(), 6);
    assert_eq!(panel.header.generator.as_ref().unwrap().seed, 7);
    // paths relative to the panel; poses free for the robot and >= 2 m apart
    let grid = kinoplan::map::load_ros_map(&dir.path().join("room.yaml"))
        .unwrap()
        .0;
    let planner = kinoplan::planner::Planner::new(
        kinoplan::robot::load_robot(Path::new(&robot())).unwrap(),
        kinoplan::map::World::from_grid(grid),
        Default::default(),
    )
    .unwrap();
    for p in &panel.problems {
        assert_eq!(p.map.as_deref(), Some("room.yaml"));
        let (s, g) = (p.start.unwrap(), p.goal.unwrap());
        let (s, g) = (
            kinoplan::Pose2::new(s[0], s[1], s[2]),
            kinoplan::Pose2::new(g[0], g[1], g[2]),
        );
        assert!(s.distance_m(&g) >= 2.0);
        assert!(planner.pose_problem(&s).is_none(), "{s:?}");
        assert!(planner.pose_problem(&g).is_none(), "{g:?}");
    }
    // an impossible distance is a clear error
    let out = run(
        &[
            "bench",
            "--generate",
            "--map",
            "room.yaml",
            "--robot",
            &robot(),
            "--pairs",
            "2",
            "--min-distance-m",
            "50",
        ],
        1,
        dir.path(),
    );
    assert_eq!(code(&out), 2);
    assert!(stderr(&out).contains("min_distance_m"), "{}", stderr(&out));
}

#[test]
fn results_are_in_index_order_on_any_thread_count_and_shards_add_up() {
    let dir = tempfile::tempdir().unwrap();
    room(dir.path());
    let out = generate(dir.path(), "3", "panel.jsonl");
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let mut rows = Vec::new();
    for threads in [1, 2] {
        let (json, csv) = (format!("r{threads}.json"), format!("r{threads}.csv"));
        let out = run(
            &[
                "bench",
                "--panel",
                "panel.jsonl",
                "--json",
                &json,
                "--csv",
                &csv,
            ],
            threads,
            dir.path(),
        );
        let c = code(&out);
        assert!(c == 0 || c == 1, "{}", stderr(&out));
        let table = stdout(&out);
        assert!(table.contains("6 problems"), "{table}");
        assert_eq!(
            stderr(&out),
            "",
            "no progress bar when stderr is not a terminal"
        );
        assert!(table.contains("planning time (ms)") && table.contains("expansions"));
        let r = results(&dir.path().join(&json));
        let idx: Vec<u64> = r.iter().map(|x| x["index"].as_u64().unwrap()).collect();
        assert_eq!(idx, vec![0, 1, 2, 3, 4, 5]);
        let csv_text = std::fs::read_to_string(dir.path().join(&csv)).unwrap();
        assert_eq!(csv_text.lines().count(), 7);
        assert!(csv_text.starts_with("index,id,status,"));
        let planned = r.iter().filter(|x| x["status"] == "planned").count();
        assert_eq!(c == 0, planned == 6);
        rows.push(r.iter().map(key).collect::<Vec<_>>());
    }
    assert_eq!(rows[0], rows[1], "results depend on the thread count");
    let mut union = Vec::new();
    for shard in ["1/3", "2/3", "3/3"] {
        let out = run(
            &[
                "bench",
                "--panel",
                "panel.jsonl",
                "--shard",
                shard,
                "--json",
                "s.json",
            ],
            2,
            dir.path(),
        );
        assert!(code(&out) <= 1, "{}", stderr(&out));
        let r = results(&dir.path().join("s.json"));
        assert_eq!(r.len(), 2);
        union.extend(r);
    }
    union.sort_by_key(|r| r["index"].as_u64().unwrap());
    assert_eq!(union.iter().map(key).collect::<Vec<_>>(), rows[0]);
}

#[test]
fn scenario_files_run_in_path_order_and_failures_are_labelled() {
    let dir = tempfile::tempdir().unwrap();
    room(dir.path());
    let r = robot();
    let write = |name: &str, start: &str, goal: &str| {
        std::fs::write(
            dir.path().join(name),
            format!("map = \"room.yaml\"\nrobot = \"{r}\"\nstart = {start}\ngoal = {goal}\n"),
        )
        .unwrap();
    };
    write("a.toml", "[1.0, 1.0, 0.0]", "[5.0, 1.0, 0.0]");
    write("b.toml", "[1.0, 3.0, 0.0]", "[5.0, 3.0, 3.14]");
    // start inside the box: a state_error
    write("c.toml", "[3.0, 2.0, 0.0]", "[5.0, 3.0, 0.0]");
    let mut outs = Vec::new();
    for order in [
        ["c.toml", "a.toml", "b.toml"],
        ["b.toml", "c.toml", "a.toml"],
    ] {
        let mut args = vec!["bench"];
        args.extend(order);
        args.extend(["--json", "o.json"]);
        let out = run(&args, 2, dir.path());
        assert_eq!(code(&out), 1, "{}", stderr(&out));
        let table = stdout(&out);
        assert!(
            table.contains("2 planned") && table.contains("state_error 1"),
            "{table}"
        );
        let rows = results(&dir.path().join("o.json"));
        let ids: Vec<&str> = rows.iter().map(|x| x["id"].as_str().unwrap()).collect();
        assert_eq!(ids, ["a", "b", "c"]);
        assert_eq!(rows[2]["label"], "state_error");
        assert!(rows[0]["length_m"].as_f64().unwrap() >= 4.0);
        outs.push(rows.iter().map(key).collect::<Vec<_>>());
    }
    assert_eq!(outs[0], outs[1]);
    // the two planned problems alone: exit 0
    let out = run(&["bench", "a.toml", "b.toml"], 1, dir.path());
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(stdout(&out).contains("failures: none"));
}

#[test]
fn bad_usage_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    room(dir.path());
    for (args, needle) in [
        (vec!["bench"], "nothing to run"),
        (vec!["bench", "x.toml", "--shard", "0/2"], "--shard `0/2`"),
        (vec!["bench", "x.toml", "--shard", "3/2"], "--shard `3/2`"),
        (vec!["bench", "missing.toml"], "missing.toml"),
        (vec!["bench", "--panel", "room.yaml"], "room.yaml"),
        (vec!["bench", "--generate", "--map", "room.yaml"], "--robot"),
    ] {
        let out = run(&args, 1, dir.path());
        assert_eq!(code(&out), 2, "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
    }
    // a panel line with an unknown key names the line
    std::fs::write(
        dir.path().join("p.jsonl"),
        "{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"room.yaml\",\"robot\":\"r\",\"start\":[1,1,0],\"goal\":[2,2,0],\"speed_mps\":1}\n",
    )
    .unwrap();
    let out = run(&["bench", "--panel", "p.jsonl"], 1, dir.path());
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("line 2") && stderr(&out).contains("speed_mps"),
        "{}",
        stderr(&out)
    );
}

/// A 12 x 8-cell MovingAI map with a wall in column 5 (rows 2-5 from the top), and a
/// scenario file naming it `map_name`: two free problems and one that starts in the wall.
fn movingai_room(dir: &Path, map_name: &str) -> PathBuf {
    let rows = [
        "............",
        "............",
        ".....@......",
        ".....@......",
        ".....@......",
        ".....@......",
        "............",
        "............",
    ];
    std::fs::write(
        dir.join("room.map"),
        format!(
            "type octile\nheight 8\nwidth 12\nmap\n{}\n",
            rows.join("\n")
        ),
    )
    .unwrap();
    let scen = dir.join("room.scen");
    std::fs::write(
        &scen,
        format!(
            "version 1\n0\t{map_name}\t12\t8\t1\t4\t10\t4\t9.8\n1\t{map_name}\t12\t8\t5\t3\t0\t0\t5.8\n\
             2\t{map_name}\t12\t8\t0\t0\t11\t7\t13.9\n"
        ),
    )
    .unwrap();
    scen
}

/// Issue 20: MovingAI `.scen` files, the standard problem sets for MovingAI maps, had no
/// reader; `bench --panel X.scen --robot R --map-resolution-m H` runs them.
#[test]
fn movingai_scenario_files_run_as_panels() {
    let dir = tempfile::tempdir().unwrap();
    movingai_room(dir.path(), "room.map");
    let burger = cli::root().join("maps/robots/turtlebot3-burger.toml");
    let burger = burger.to_str().unwrap();
    let bench = |extra: &[&str]| {
        let mut args = vec!["bench", "--panel", "room.scen", "--json", "out.json"];
        args.extend_from_slice(extra);
        run(&args, 1, dir.path())
    };
    let out = bench(&["--robot", burger, "--map-resolution-m", "0.5"]);
    // One problem starts in the wall: exit 1, the others planned.
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    let rows = results(&dir.path().join("out.json"));
    let summary: Vec<(String, String)> = rows
        .iter()
        .map(|r| {
            (
                r["id"].as_str().unwrap().into(),
                r["status"].as_str().unwrap().into(),
            )
        })
        .collect();
    assert_eq!(
        summary,
        [
            ("b0-0".to_string(), "planned".to_string()),
            ("b1-1".to_string(), "rejected".to_string()),
            ("b2-2".to_string(), "planned".to_string()),
        ]
    );
    assert_eq!(rows[1]["label"], "state_error");
    // Around the wall: longer than the straight 4.5 m between the cell centres.
    assert!(rows[0]["length_m"].as_f64().unwrap() > 4.5);
    // --map replaces the file the scenario names.
    movingai_room(dir.path(), "elsewhere/room.map");
    let out = bench(&[
        "--robot",
        burger,
        "--map-resolution-m",
        "0.5",
        "--map",
        "room.map",
    ]);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert_eq!(results(&dir.path().join("out.json")).len(), 3);
    // Without the robot or the resolution: exit 2 naming the flag.
    for (extra, needle) in [
        (vec!["--map-resolution-m", "0.5"], "needs --robot"),
        (vec!["--robot", burger], "needs --map-resolution-m"),
        (
            vec!["--robot", burger, "--map-resolution-m", "0"],
            "--map-resolution-m 0",
        ),
    ] {
        let out = bench(&extra);
        let err = stderr(&out);
        assert_eq!(code(&out), 2, "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

/// Regression (issue 18): an id holding a CR was written unquoted, so a CSV reader saw a
/// ragged row. The CSV is RFC 4180: every record has the header's columns and the id comes
/// back whole.
#[test]
fn csv_ids_with_cr_comma_and_quote_read_back_whole() {
    let dir = tempfile::tempdir().unwrap();
    room(dir.path());
    let ids = ["a\rb", "c,d", "e\"f", "g\r\nh"];
    let mut panel = String::from("{\"schema\":\"kinoplan/panel/v1\"}\n");
    for id in ids {
        panel.push_str(&format!(
            "{{\"id\":{},\"map\":\"room.yaml\",\"robot\":{:?},\"start\":[1,1,0],\"goal\":[1.5,1,0]}}\n",
            serde_json::to_string(id).unwrap(),
            robot()
        ));
    }
    std::fs::write(dir.path().join("p.jsonl"), panel).unwrap();
    let out = run(
        &["bench", "--panel", "p.jsonl", "--csv", "out.csv"],
        1,
        dir.path(),
    );
    assert!(code(&out) <= 1, "{}", stderr(&out));
    let text = std::fs::read(dir.path().join("out.csv")).unwrap();
    let mut reader = csv::ReaderBuilder::new()
        .flexible(false)
        .from_reader(text.as_slice());
    let header = reader.headers().unwrap().clone();
    assert_eq!(&header[1], "id");
    let got: Vec<String> = reader
        .records()
        .map(|r| {
            let r = r.unwrap_or_else(|e| panic!("a ragged CSV row: {e}"));
            assert_eq!(r.len(), header.len());
            r[1].to_string()
        })
        .collect();
    assert_eq!(got, ids);
}
