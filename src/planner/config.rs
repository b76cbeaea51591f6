//! Planner settings with units, documented defaults and a validator.

use super::*;

/// The largest `time_budget_ms` and `cpu_budget_ms`, milliseconds: 1e12 (about 31 years).
/// A larger budget would overflow the clock's deadline arithmetic.
pub const MAX_BUDGET_MS: f64 = 1e12;

/// Planner settings. Every field has a documented default; a scenario's `[planner]` table
/// overrides them by name (unknown names are errors).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerConfig {
    /// Cell size of the search lattice, metres; `None` = automatic: for a car
    /// `clamp(R_min / 8, 0.1, 0.5)`, for a differential drive `clamp(inscribed radius, 0.05,
    /// 0.25)`, never finer than the map.
    pub lattice_cell_m: Option<f64>,
    /// Heading bins of the car lattice. Default 72 (5 degrees).
    pub heading_bins: u32,
    /// Multiplier on reverse length (>= 1). Default 1.5.
    pub reverse_penalty: f64,
    /// Multiplier on arc length (>= 1). Default 1.05.
    pub turn_penalty: f64,
    /// Cost of each gear change, metres. Default 2.0.
    pub gear_change_penalty_m: f64,
    /// Weight of the time cost of in-place rotations (>= 0). A rotation of `a` radians costs
    /// `weight * a / max_yaw_rate * max_speed` metres. Default 1.0.
    pub rotation_penalty: f64,
    /// Weight on the heuristic, >= 1: weighted A*. The heuristic is the max of admissible
    /// bounds and of an estimate that sees passages too narrow for the footprint (see
    /// [`ObstacleHeuristic::estimate_m`]); the weight trades path cost for expansions. Measured
    /// on a 45 m Willow Garage route of the Burger: 1.05 -> 103k expansions, 1.1 -> 11k
    /// (path 0.2 % longer), 1.2 -> 4k (3 % longer). Default 1.1.
    pub heuristic_weight: f64,
    /// Maximum number of gear changes; `None` = unlimited.
    pub max_gear_changes: Option<u32>,
    /// Expansion budget. Default 200,000.
    pub max_expansions: usize,
    /// Wall-time budget of one [`Planner::plan`] call, milliseconds. Default 10,000.
    ///
    /// It counts from the call's entry and covers the heuristic table, the search and, for a
    /// forward-only robot that found no path, the probe that asks whether reverse would help.
    /// The search polls the clock every [`POLL_EVERY_EXPANSIONS`] expansions, so it stops
    /// within one such batch after the deadline (`cargo bench --bench time_budget` measures
    /// how late calls return; README, "Time budget").
    /// The heuristic table build polls the same deadline every
    /// [`crate::lattice::STOP_POLL_CELLS`] cells; a build cut short is not cached.
    /// Building the [`Planner`] (the collision checker's
    /// distance field) and, in the CLI, the profile and re-check afterwards are not counted.
    pub time_budget_ms: f64,
    /// CPU-time budget of one [`Planner::plan`] call, milliseconds of the calling thread's CPU
    /// time ([`crate::problem::thread_cpu_time`]); `None` (the default) = none. Polled with the
    /// wall-time budget; unlike it, it does not run out faster on a loaded machine. (The
    /// expansion budget is the fully reproducible one.)
    pub cpu_budget_ms: Option<f64>,
    /// Try analytic expansions (a Dubins / Reeds-Shepp or rotate-straight-rotate shot to the
    /// exact goal). Default true.
    pub analytic_expansion: bool,
    /// Return the first collision-free analytic shot instead of waiting until no open node
    /// could beat it. Default true (as hybrid A* does); false gives shorter paths in clutter
    /// at the price of more expansions.
    pub accept_first_solution: bool,
    /// Spacing of the output path samples, metres; `None` = half a map cell (at most 0.05).
    pub sample_step_m: Option<f64>,
    /// Seed recorded with the plan. The search itself uses no randomness.
    pub seed: u64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            lattice_cell_m: None,
            heading_bins: 72,
            reverse_penalty: 1.5,
            turn_penalty: 1.05,
            gear_change_penalty_m: 2.0,
            rotation_penalty: 1.0,
            heuristic_weight: 1.1,
            max_gear_changes: None,
            max_expansions: 200_000,
            time_budget_ms: 10_000.0,
            cpu_budget_ms: None,
            analytic_expansion: true,
            accept_first_solution: true,
            sample_step_m: None,
            seed: 0,
        }
    }
}

impl PlannerConfig {
    /// Checks every setting; the error names the field and value.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |field: &'static str, value: String, reason: &'static str| {
            Err(PlanError::InvalidConfig {
                field,
                value,
                reason,
            })
        };
        if let Some(c) = self.lattice_cell_m
            && !(c.is_finite() && c > 0.0)
        {
            return bad(
                "lattice_cell_m",
                c.to_string(),
                "must be a positive number of metres",
            );
        }
        if !(4..=720).contains(&self.heading_bins) {
            return bad(
                "heading_bins",
                self.heading_bins.to_string(),
                "must be between 4 and 720",
            );
        }
        for (field, v) in [
            ("reverse_penalty", self.reverse_penalty),
            ("turn_penalty", self.turn_penalty),
            ("heuristic_weight", self.heuristic_weight),
        ] {
            if !(v.is_finite() && v >= 1.0) {
                return bad(field, v.to_string(), "must be a finite number >= 1");
            }
        }
        for (field, v) in [
            ("gear_change_penalty_m", self.gear_change_penalty_m),
            ("rotation_penalty", self.rotation_penalty),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, v.to_string(), "must be a finite number >= 0");
            }
        }
        if self.max_expansions == 0 {
            return bad("max_expansions", "0".into(), "must be at least 1");
        }
        if !(self.time_budget_ms > 0.0 && self.time_budget_ms <= MAX_BUDGET_MS) {
            return bad(
                "time_budget_ms",
                self.time_budget_ms.to_string(),
                "must be a positive number of milliseconds, at most 1e12 (MAX_BUDGET_MS)",
            );
        }
        if let Some(t) = self.cpu_budget_ms
            && !(t > 0.0 && t <= MAX_BUDGET_MS)
        {
            return bad(
                "cpu_budget_ms",
                t.to_string(),
                "must be a positive number of milliseconds, at most 1e12 (MAX_BUDGET_MS)",
            );
        }
        if let Some(s) = self.sample_step_m
            && !(s.is_finite() && s > 0.0)
        {
            return bad(
                "sample_step_m",
                s.to_string(),
                "must be a positive number of metres",
            );
        }
        Ok(())
    }

    /// Settings from a TOML table (a scenario's `[planner]`), over the defaults.
    pub fn from_toml_table(table: &toml::Table) -> Result<Self, String> {
        let parse = |t: &toml::Table| -> Result<PlannerConfig, String> {
            toml::Value::Table(t.clone())
                .try_into()
                .map_err(|e: toml::de::Error| e.message().trim().to_string())
        };
        let config = parse(table).map_err(|message| {
            // Name the key at fault: the first key that fails on its own.
            let culprit = table.iter().find(|(k, v)| {
                let mut one = toml::Table::new();
                one.insert((*k).clone(), (*v).clone());
                parse(&one).is_err()
            });
            match culprit {
                Some((k, v)) => format!("[planner] `{k}` = {v}: {message}"),
                None => format!("[planner]: {message}"),
            }
        })?;
        config.validate().map_err(|e| format!("[planner]: {e}"))?;
        Ok(config)
    }
}
