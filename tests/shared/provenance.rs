//! The suite that reads ../shared (real public maps and their provenance). Built only with
//! `--features shared-data`, which `.ci/run` turns on; missing data is a failure, not a skip.

use crate::cli;

/// The number after `label` in `text` (for example "wheelbase 2.8 m" -> 2.8).
fn number_after(text: &str, label: &str) -> f64 {
    let at = text
        .find(label)
        .unwrap_or_else(|| panic!("`{label}` not found in the shared maps README"));
    text[at + label.len()..]
        .split_whitespace()
        .next()
        .and_then(|w| w.trim_end_matches([',', ')']).parse().ok())
        .unwrap_or_else(|| panic!("no number after `{label}`"))
}

#[test]
fn tpcap_car_matches_the_benchmark_vehicle() {
    let readme = std::fs::read_to_string(cli::shared_dir().join("maps/README.md")).unwrap();
    let robot =
        kinoplan::robot::load_robot(&cli::root().join("maps/robots/tpcap-car.toml")).unwrap();
    let car = robot.as_car().expect("the TPCAP vehicle is a car");
    let wheelbase = number_after(&readme, "wheelbase");
    let front = number_after(&readme, "front overhang");
    let rear = number_after(&readme, "rear overhang");
    let width = number_after(&readme, "m, width");
    let steer = number_after(&readme, "max steering angle");
    let v_max = number_after(&readme, "v_max");
    assert_eq!(car.wheelbase_m, wheelbase);
    assert_eq!(car.max_steer_rad, steer);
    assert_eq!(car.max_speed_mps, v_max);
    let [min_x, min_y, max_x, max_y] = robot.footprint.bounds_m();
    assert!((min_x + rear).abs() < 1e-12);
    assert!((max_x - (wheelbase + front)).abs() < 1e-12);
    assert!((max_y - min_y - width).abs() < 1e-12);
    // The README's derived radius.
    let r_min = number_after(&readme, "R_min = 2.8 / tan 0.75 =");
    assert!((robot.min_turn_radius_m() - r_min).abs() < 5e-4);
}
