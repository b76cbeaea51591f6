//! `kinoplan render` and `kinoplan bench` on the real public maps of ../shared. Built only
//! with `--features shared-data`; missing data is a failure, not a skip.

use crate::cli::{self, code, kinoplan, stderr, stdout};

#[test]
fn willow_garage_map_renders_downsampled_and_small() {
    let map = cli::shared_dir().join("maps/willow/willow-full-0.05.yaml");
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("willow.svg");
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
    let grid = kinoplan::map::load_ros_map(&map).unwrap().0;
    let (occupied, free, unknown) = grid.counts();
    assert!(text.contains(&format!(
        "free {free} · occupied {occupied} · unknown {unknown}"
    )));
    let r = kinoplan::render::Raster::from_grid(&grid, 1600);
    assert!(text.contains(&format!("data-cells=\"{}x{}\"", r.width, r.height)));
    assert!(text.len() < 400_000, "{} bytes", text.len());
}

#[test]
fn tpcap_cases_bench_and_render_with_reverse_runs() {
    let shared = cli::shared_dir();
    let case = |n: u32| {
        shared
            .join(format!("maps/tpcap/Case{n}.csv"))
            .display()
            .to_string()
    };
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("b.json");
    let (c1, c4) = (case(1), case(4));
    let out = kinoplan(
        &[
            "bench",
            &c4,
            &c1,
            "--robot",
            "maps/robots/tpcap-car.toml",
            "--json",
            json.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(stdout(&out).contains("2 planned (100.0 %)"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let ids: Vec<&str> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["Case1", "Case4"]);
    // the Case4 picture: the record's cusps show as reverse runs
    let (rec, svg) = (dir.path().join("c4.json"), dir.path().join("c4.svg"));
    let out = kinoplan(
        &[
            "plan",
            &c4,
            "--robot",
            "maps/robots/tpcap-car.toml",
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
    let cusps = record["metrics"]["cusps"].as_u64().unwrap() as usize;
    assert!(cusps >= 1);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text.matches("data-cusp=\"true\"").count(), cusps);
    assert!(text.contains("class=\"run reverse\""));
    assert_eq!(
        text.matches("class=\"obstacle\"").count(),
        record["inputs"]["map"]["obstacles_m"]
            .as_array()
            .unwrap()
            .len()
    );
}
