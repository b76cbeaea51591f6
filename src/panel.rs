//! Benchmark panels: many planning problems over one or more maps and robots, in one
//! versioned JSON Lines file, and a seeded generator of random panels for a map.
//!
//! Entry points: [`Panel`], [`Panel::parse`], [`Panel::to_jsonl`], [`PanelProblem`],
//! [`generate_pairs`], [`GenerateOptions`], and [`Panel::from_movingai_scen`], which reads a
//! MovingAI scenario file (`.scen`) as a panel.
//!
//! Format (`kinoplan/panel/v1`): the first non-blank line is the header, every other
//! non-blank line one problem, in problem-index order (0-based). Paths are relative to the
//! panel file. Unknown keys are errors.
//!
//! ```text
//! {"schema":"kinoplan/panel/v1","description":"office pairs","generator":{...}}
//! {"id":"p0","map":"office.yaml","robot":"amr.toml","start":[1.0,2.0,0.0],"goal":[8.0,3.0,1.57]}
//! {"id":"p1","map":"den520d.map","map_resolution_m":0.5,"robot":"car.toml","start":[..],"goal":[..]}
//! {"id":"s0","scenario":"parking.toml"}
//! {"id":"c1","scenario":"Case1.csv","robot":"tpcap-car.toml"}
//! ```
//!
//! A problem is either a `scenario` (a scenario TOML, or a TPCAP `CaseN.csv` with `robot`;
//! `start`/`goal` given beside it override the file's), or `map` + `robot` + `start` + `goal`
//! (optional `map_resolution_m` for MovingAI grids, `goal_tolerance`, `allow_unknown`).
//!
//! The generator draws poses uniformly in the map bounds (x, y) and in (-pi, pi] (heading)
//! from the project's SplitMix64 stream
//! ([`crate::map::synthetic::SplitMix64`], Steele, Lea & Flood 2014) seeded with the panel seed, keeps a pose when the planner's
//! [`crate::planner::Planner::pose_problem`] finds nothing wrong with it, and pairs each
//! start with the next goal at least `min_distance_m` away: same seed, same map, same robot
//! -> the same panel, on any machine.

use serde::{Deserialize, Serialize};

mod scen;

pub use scen::MAX_SCEN_PROBLEMS;

use crate::geom::Pose2;
use crate::map::synthetic::SplitMix64;
use crate::planner::Planner;
use crate::problem::GoalTolerance;

/// The schema name of panel files.
pub const PANEL_SCHEMA: &str = "kinoplan/panel/v1";

/// The most start/goal pairs [`generate_pairs`] makes in one panel (one million): a larger
/// count is refused before anything is allocated.
pub const MAX_GENERATED_PAIRS: usize = 1_000_000;

/// Why a panel could not be read or generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PanelError {
    /// A line is not valid JSON or has a wrong or unknown key.
    #[error("{file}: line {line}: {message}")]
    Line {
        /// The panel file.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The header is missing or names another schema.
    #[error(
        "{file}: the first line must be the header {{\"schema\":\"{PANEL_SCHEMA}\"}}, got {found}"
    )]
    Header {
        /// The panel file.
        file: String,
        /// What the first line held.
        found: String,
    },
    /// A panel with no problem.
    #[error("{file}: the panel lists no problem")]
    Empty {
        /// The panel file.
        file: String,
    },
    /// A generator setting is out of range.
    #[error("generator setting `{field}` = {value}: {reason}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: String,
        /// Why it is wrong.
        reason: &'static str,
    },
    /// Not enough valid pairs within the attempt budget.
    #[error(
        "found only {found} of {wanted} start/goal pairs in free space at least {min_distance_m} m apart after {attempts} sampled poses; lower --min-distance-m or check the map"
    )]
    NotEnoughPairs {
        /// Pairs found.
        found: usize,
        /// Pairs asked for.
        wanted: usize,
        /// The minimum start-goal distance, metres.
        min_distance_m: f64,
        /// Poses drawn.
        attempts: usize,
    },
}

/// How a generated panel was made (recorded in its header).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorRecord {
    /// The map file, as given.
    pub map: String,
    /// The robot file, as given.
    pub robot: String,
    /// Pairs asked for.
    pub pairs: usize,
    /// RNG seed (SplitMix64).
    pub seed: u64,
    /// Minimum start-goal distance, metres.
    pub min_distance_m: f64,
    /// Poses drawn to find the pairs.
    pub attempts: usize,
}

/// The header line of a panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelHeader {
    /// [`PANEL_SCHEMA`].
    pub schema: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// How the panel was generated, when it was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generator: Option<GeneratorRecord>,
}

/// One problem of a panel (see the module docs for the two forms).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelProblem {
    /// A name for tables (default: the problem index).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// A scenario TOML or TPCAP case file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// The map file (ROS YAML or MovingAI `.map`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    /// Cell size of a MovingAI map, metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map_resolution_m: Option<f64>,
    /// The robot file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// Start `[x_m, y_m, theta_rad]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<[f64; 3]>,
    /// Goal `[x_m, y_m, theta_rad]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f64; 3]>,
    /// Goal tolerance (default: the scenario default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_tolerance: Option<GoalTolerance>,
    /// Whether unknown cells count as free.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allow_unknown: Option<bool>,
}

impl PanelProblem {
    /// Checks that the problem has one of the two forms; the error says what is missing.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |k: &str, v: &Option<[f64; 3]>| match v {
            Some(p) if !p.iter().all(|x| x.is_finite()) => {
                Err(format!("`{k}` {p:?} must hold finite numbers"))
            }
            _ => Ok(()),
        };
        finite("start", &self.start)?;
        finite("goal", &self.goal)?;
        match (&self.scenario, &self.map) {
            (Some(_), Some(_)) => Err("give either `scenario` or `map`, not both".into()),
            (None, None) => {
                Err("a problem needs `scenario`, or `map` + `robot` + `start` + `goal`".into())
            }
            (Some(s), None) => {
                if s.to_ascii_lowercase().ends_with(".csv") && self.robot.is_none() {
                    Err(format!("`scenario` {s} is a TPCAP case: it needs `robot`"))
                } else if self.map_resolution_m.is_some() || self.allow_unknown.is_some() {
                    Err("`map_resolution_m` and `allow_unknown` belong to the scenario file".into())
                } else {
                    Ok(())
                }
            }
            (None, Some(_)) => {
                for (k, given) in [
                    ("robot", self.robot.is_some()),
                    ("start", self.start.is_some()),
                    ("goal", self.goal.is_some()),
                ] {
                    if !given {
                        return Err(format!("a `map` problem needs `{k}`"));
                    }
                }
                Ok(())
            }
        }
    }
}

/// A panel: header and problems in index order.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The header.
    pub header: PanelHeader,
    /// The problems; problem `i` is the `i`-th problem line.
    pub problems: Vec<PanelProblem>,
}

impl Panel {
    /// Parses panel text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Panel, PanelError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let header_err = |found: String| PanelError::Header {
            file: crate::text::one_line(file),
            found: crate::text::one_line(&found),
        };
        let (hl, first) = lines
            .next()
            .ok_or_else(|| header_err("an empty file".into()))?;
        let header: PanelHeader = serde_json::from_str(first).map_err(|e| PanelError::Line {
            file: file.to_string(),
            line: hl + 1,
            message: format!("header: {}", crate::text::one_line(&e.to_string())),
        })?;
        if header.schema != PANEL_SCHEMA {
            return Err(header_err(format!("schema \"{}\"", header.schema)));
        }
        let mut problems = Vec::new();
        for (i, l) in lines {
            let line_err = |message: String| PanelError::Line {
                file: file.to_string(),
                line: i + 1,
                message: crate::text::one_line(&message),
            };
            let p: PanelProblem = serde_json::from_str(l).map_err(|e| line_err(e.to_string()))?;
            p.validate().map_err(line_err)?;
            problems.push(p);
        }
        if problems.is_empty() {
            return Err(PanelError::Empty {
                file: file.to_string(),
            });
        }
        Ok(Panel { header, problems })
    }

    /// The panel as JSON Lines (header first), ending with a newline.
    pub fn to_jsonl(&self) -> String {
        let mut out = String::new();
        let line =
            |v: serde_json::Result<String>| v.unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"));
        out.push_str(&line(serde_json::to_string(&self.header)));
        out.push('\n');
        for p in &self.problems {
            out.push_str(&line(serde_json::to_string(p)));
            out.push('\n');
        }
        out
    }
}

/// Settings of [`generate_pairs`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenerateOptions {
    /// Start/goal pairs wanted (>= 1).
    pub pairs: usize,
    /// RNG seed.
    pub seed: u64,
    /// Minimum straight-line start-goal distance, metres (>= 0).
    pub min_distance_m: f64,
    /// Poses drawn at most, over all pairs (default 1,000 per pair).
    pub max_attempts: usize,
}

impl GenerateOptions {
    /// Options with the default attempt budget (1,000 poses per pair).
    pub fn new(pairs: usize, seed: u64, min_distance_m: f64) -> Self {
        GenerateOptions {
            pairs,
            seed,
            min_distance_m,
            max_attempts: pairs.saturating_mul(1000),
        }
    }
}

/// Seeded random start/goal pairs in the planner's free space (see the module docs).
/// Returns the pairs and the number of poses drawn.
pub fn generate_pairs(
    planner: &Planner,
    options: &GenerateOptions,
) -> Result<(Vec<(Pose2, Pose2)>, usize), PanelError> {
    if options.pairs == 0 {
        return Err(PanelError::Setting {
            field: "pairs",
            value: "0".into(),
            reason: "must be at least 1",
        });
    }
    if options.pairs > MAX_GENERATED_PAIRS {
        return Err(PanelError::Setting {
            field: "pairs",
            value: options.pairs.to_string(),
            reason: "exceeds MAX_GENERATED_PAIRS (1000000)",
        });
    }
    if !(options.min_distance_m.is_finite() && options.min_distance_m >= 0.0) {
        return Err(PanelError::Setting {
            field: "min_distance_m",
            value: options.min_distance_m.to_string(),
            reason: "must be a finite number of metres >= 0",
        });
    }
    let b = planner.world().bounds_m();
    let diag = (b[2] - b[0]).hypot(b[3] - b[1]);
    if options.min_distance_m >= diag {
        return Err(PanelError::Setting {
            field: "min_distance_m",
            value: options.min_distance_m.to_string(),
            reason: "is not below the diagonal of the map",
        });
    }
    let mut rng = SplitMix64::new(options.seed);
    let mut attempts = 0usize;
    let mut draw = |rng: &mut SplitMix64| -> Option<Pose2> {
        while attempts < options.max_attempts {
            attempts += 1;
            let x = b[0] + rng.next_f64() * (b[2] - b[0]);
            let y = b[1] + rng.next_f64() * (b[3] - b[1]);
            // (-pi, pi]: pi - 2 pi u with u in [0, 1)
            let theta = std::f64::consts::PI - std::f64::consts::TAU * rng.next_f64();
            let p = Pose2::new(x, y, theta);
            if planner.pose_problem(&p).is_none() {
                return Some(p);
            }
        }
        None
    };
    let mut pairs = Vec::with_capacity(options.pairs);
    'outer: while pairs.len() < options.pairs {
        let Some(start) = draw(&mut rng) else { break };
        loop {
            let Some(goal) = draw(&mut rng) else {
                break 'outer;
            };
            if start.distance_m(&goal) >= options.min_distance_m {
                pairs.push((start, goal));
                break;
            }
        }
    }
    if pairs.len() < options.pairs {
        return Err(PanelError::NotEnoughPairs {
            found: pairs.len(),
            wanted: options.pairs,
            min_distance_m: options.min_distance_m,
            attempts,
        });
    }
    Ok((pairs, attempts))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_round_trip_and_errors() {
        let text = "{\"schema\":\"kinoplan/panel/v1\"}\n\n{\"id\":\"a\",\"map\":\"m.yaml\",\"robot\":\"r.toml\",\"start\":[0,0,0],\"goal\":[1,1,0]}\n{\"scenario\":\"s.toml\"}\n";
        let p = Panel::parse(text, "p.jsonl").unwrap();
        assert_eq!(p.problems.len(), 2);
        assert_eq!(p.problems[0].start, Some([0.0, 0.0, 0.0]));
        let again = Panel::parse(&p.to_jsonl(), "q").unwrap();
        assert_eq!(again, p);
        let bad = "{\"schema\":\"kinoplan/panel/v1\"}\n{\"map\":\"m.yaml\",\"robot\":\"r.toml\",\"start\":[0,0,0]}\n";
        let e = Panel::parse(bad, "p.jsonl").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("`goal`"), "{e}");
        let e = Panel::parse("{\"schema\":\"other/v9\"}\n", "p")
            .unwrap_err()
            .to_string();
        assert!(e.contains("other/v9"), "{e}");
        let e = Panel::parse(
            "{\"schema\":\"kinoplan/panel/v1\"}\n{\"scenario\":\"a\",\"speed\":1}",
            "p",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("speed"), "{e}");
        assert!(matches!(
            Panel::parse("{\"schema\":\"kinoplan/panel/v1\"}\n", "p"),
            Err(PanelError::Empty { .. })
        ));
    }

    #[test]
    fn movingai_scenarios_read_as_panels() {
        let text = "version 1\n0\tarena.map\t4\t3\t0\t0\t3\t2\t3.82842712\n\n\
                    1\tarena.map\t4\t3\t2\t1\t2\t1\t0\n";
        let p = Panel::from_movingai_scen(text, "a.scen", "r.toml", 0.5).unwrap();
        assert_eq!(p.problems.len(), 2);
        let q = &p.problems[0];
        assert_eq!(q.id.as_deref(), Some("b0-0"));
        assert_eq!(q.map.as_deref(), Some("arena.map"));
        assert_eq!(q.robot.as_deref(), Some("r.toml"));
        assert_eq!(q.map_resolution_m, Some(0.5));
        // Row 0 is the top row: y = (3 - 0 - 0.5) * 0.5.
        let theta = (-1.0f64).atan2(1.5);
        assert_eq!(q.start, Some([0.25, 1.25, theta]));
        assert_eq!(q.goal, Some([1.75, 0.25, theta]));
        assert!(q.validate().is_ok());
        assert_eq!(p.problems[1].start.map(|s| s[2]), Some(0.0));
        assert_eq!(p.problems[1].id.as_deref(), Some("b1-1"));
        let err = |t: &str| {
            Panel::from_movingai_scen(t, "a.scen", "r.toml", 0.5)
                .unwrap_err()
                .to_string()
        };
        assert!(
            err("version 2\n")
                .contains("a.scen: line 1: a MovingAI scenario starts with `version 1`")
        );
        assert_eq!(err("version 1\n"), "a.scen: the panel lists no problem");
        assert!(err("version 1\n0 m.map 4 3 0 0 3\n").contains("line 2: 7 fields"));
        assert!(
            err("version 1\n0 m.map 4 3 0 -1 3 2 1\n")
                .contains("start y \"-1\" is not a whole number")
        );
        assert!(
            err("version 1\n0 m.map 4 3 4 0 3 2 1\n")
                .contains("start x 4 lies outside the 4 x 3-cell map")
        );
        assert!(err("version 1\n0 m.map 4 3 0 0 3 2 nan\n").contains("optimal length"));
        assert!(
            Panel::from_movingai_scen("version 1\n0 m.map 4 3 0 0 3 2 1\n", "a.scen", "r", 0.0)
                .unwrap_err()
                .to_string()
                .contains("map_resolution_m")
        );
    }
}
