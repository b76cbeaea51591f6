//! The soundness campaign on real maps (issue 14): at least 10^6 random motions per family,
//! spread over the Willow Garage map (5 cm), the Nav2 warehouse (3 cm), the Nav2 depot and the
//! one-cell map, for a diff-drive rectangle, a car and a disk, each world also shifted by 1e9 m.
//! The planner's swept check and the checker's own method must agree within their guarantees
//! (see `tests/it/common/campaign.rs`). Built with `--features shared-data` and run in release
//! mode by `.ci/run` (`KINOPLAN_CAMPAIGN_MOTIONS` sets the motions per family; default
//! 1,000,000). Missing data is a failure, never a skip.
#![cfg(feature = "shared-data")]

#[path = "it/common/campaign.rs"]
mod campaign;
#[path = "it/common/cli.rs"]
mod cli;

use kinoplan::map::{World, load_ros_map};

#[test]
fn campaign_on_real_maps_agrees_with_the_checker() {
    let per_family: usize = std::env::var("KINOPLAN_CAMPAIGN_MOTIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let dir = cli::shared_dir().join("maps");
    let mut worlds: Vec<(String, World)> = [
        "willow/willow-full-0.05.yaml",
        "nav2/warehouse.yaml",
        "nav2/depot.yaml",
    ]
    .iter()
    .map(|m| {
        let (grid, _) = load_ros_map(&dir.join(m)).unwrap_or_else(|e| panic!("{m}: {e}"));
        (m.to_string(), World::from_grid(grid))
    })
    .collect();
    worlds.push(("one-cell".to_string(), campaign::one_cell_world()));
    let fps = campaign::footprints();
    let runs = worlds.len() * fps.len();
    let each = per_family.div_ceil(runs);
    let mut total = campaign::Counts::default();
    for (wi, (name, world)) in worlds.iter().enumerate() {
        for (fi, (fp_name, fp, r_min)) in fps.iter().enumerate() {
            println!("{name}, {fp_name}:");
            let seed = 0x5EED_0014 ^ ((wi as u64) << 8) ^ fi as u64;
            let c = campaign::run(world, fp, *r_min, each, seed, 1e9);
            println!("{}", c.line(&format!("{name}, {fp_name}")));
            total.add(&c);
        }
    }
    println!(
        "{}",
        total.line(&format!(
            "campaign ({} motions per family, {} families)",
            each * runs,
            campaign::FAMILIES.len()
        ))
    );
    assert!(total.failures.is_empty(), "{:#?}", total.failures);
    assert!(total.motions >= (per_family * campaign::FAMILIES.len()) as u64);
    assert!(total.both_hit > 0 && total.both_free > 0);
}
