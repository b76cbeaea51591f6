//! What `kinoplan bench` reports: the summary (order statistics, counts by status and label),
//! its table for the terminal, and the per-problem rows as RFC 4180 CSV.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use kinoplan::evidence::PlanStatus;

use super::Row;
use crate::cli_err;
use crate::common::CliError;

/// Order statistics of one column.
#[derive(Debug, Clone, Serialize)]
struct Spread {
    median: f64,
    p95: f64,
    max: f64,
}

fn spread(mut v: Vec<f64>) -> Option<Spread> {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    // nearest rank
    let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
    Some(Spread {
        median: rank(0.5),
        p95: rank(0.95),
        max: v[v.len() - 1],
    })
}

/// The summary table's numbers.
#[derive(Debug, Clone, Serialize)]
pub(super) struct Summary {
    pub(super) problems: usize,
    pub(super) planned: usize,
    success_rate: f64,
    total_ms: Option<Spread>,
    search_ms: Option<Spread>,
    expansions: Option<Spread>,
    length_m: Option<Spread>,
    cusps: Option<Spread>,
    duration_s: Option<Spread>,
    failures_by_label: BTreeMap<String, usize>,
    /// Problems per status (DESIGN §6), every status listed.
    by_status: BTreeMap<&'static str, usize>,
}

pub(super) fn summarize(rows: &[Row]) -> Summary {
    let planned: Vec<&Row> = rows.iter().filter(|r| r.status == "planned").collect();
    let mut failures_by_label = BTreeMap::new();
    for r in rows.iter().filter(|r| r.status != "planned") {
        *failures_by_label
            .entry(r.label.clone().unwrap_or_else(|| "unlabelled".into()))
            .or_insert(0) += 1;
    }
    let by_status = PlanStatus::ALL
        .iter()
        .map(|s| {
            let name = s.name();
            (name, rows.iter().filter(|r| r.status == name).count())
        })
        .collect();
    Summary {
        problems: rows.len(),
        planned: planned.len(),
        success_rate: if rows.is_empty() {
            0.0
        } else {
            planned.len() as f64 / rows.len() as f64
        },
        total_ms: spread(rows.iter().map(|r| r.total_ms).collect()),
        search_ms: spread(rows.iter().map(|r| r.search_ms).collect()),
        expansions: spread(rows.iter().map(|r| r.expansions as f64).collect()),
        length_m: spread(planned.iter().filter_map(|r| r.length_m).collect()),
        cusps: spread(
            planned
                .iter()
                .filter_map(|r| r.cusps.map(|c| c as f64))
                .collect(),
        ),
        duration_s: spread(planned.iter().filter_map(|r| r.duration_s).collect()),
        failures_by_label,
        by_status,
    }
}

pub(super) fn table(s: &Summary, shard: Option<(usize, usize)>) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "kinoplan bench: {} problems{}, {} planned ({:.1} %)",
        s.problems,
        shard.map_or(String::new(), |(i, n)| format!(" (shard {i}/{n})")),
        s.planned,
        100.0 * s.success_rate
    );
    let _ = writeln!(
        t,
        "{:<22} {:>12} {:>12} {:>12}",
        "metric", "median", "p95", "max"
    );
    for (name, sp, digits) in [
        ("planning time (ms)", &s.total_ms, 1),
        ("  of it search (ms)", &s.search_ms, 1),
        ("expansions", &s.expansions, 0),
        ("length (m)", &s.length_m, 2),
        ("cusps", &s.cusps, 0),
        ("duration (s)", &s.duration_s, 2),
    ] {
        match sp {
            Some(sp) => {
                let _ = writeln!(
                    t,
                    "{name:<22} {:>12.digits$} {:>12.digits$} {:>12.digits$}",
                    sp.median, sp.p95, sp.max
                );
            }
            None => {
                let _ = writeln!(t, "{name:<22} {:>12} {:>12} {:>12}", "-", "-", "-");
            }
        }
    }
    let statuses: Vec<String> = PlanStatus::ALL
        .iter()
        .map(|st| format!("{} {}", st.name(), s.by_status.get(st.name()).unwrap_or(&0)))
        .collect();
    let _ = writeln!(t, "status: {}", statuses.join(", "));
    if s.failures_by_label.is_empty() {
        let _ = writeln!(t, "failures: none");
    } else {
        let f: Vec<String> = s
            .failures_by_label
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        let _ = writeln!(t, "failures: {}", f.join(", "));
    }
    t
}

fn opt<T: std::fmt::Display>(v: &Option<T>) -> String {
    v.as_ref().map_or(String::new(), |x| x.to_string())
}

/// The results as RFC 4180 CSV (the `csv` crate): a field holding a comma, a quote, CR or LF
/// is quoted, so every row has the header's columns whatever a problem's id holds.
pub(super) fn to_csv(rows: &[Row]) -> Result<String, CliError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "index",
        "id",
        "status",
        "label",
        "kind",
        "expansions",
        "generated",
        "motion_checks",
        "search_ms",
        "profile_ms",
        "total_ms",
        "length_m",
        "cusps",
        "rotation_rad",
        "duration_s",
        "min_clearance_m",
        "goal_position_error_m",
    ])
    .map_err(|e| cli_err!("cannot write the CSV: {e}"))?;
    for r in rows {
        w.write_record([
            r.index.to_string(),
            r.id.clone(),
            r.status.to_string(),
            opt(&r.label),
            opt(&r.kind),
            r.expansions.to_string(),
            r.generated.to_string(),
            r.motion_checks.to_string(),
            format!("{:.3}", r.search_ms),
            format!("{:.3}", r.profile_ms),
            format!("{:.3}", r.total_ms),
            opt(&r.length_m),
            opt(&r.cusps),
            opt(&r.rotation_rad),
            opt(&r.duration_s),
            opt(&r.min_clearance_m),
            opt(&r.goal_position_error_m),
        ])
        .map_err(|e| cli_err!("cannot write the CSV: {e}"))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| cli_err!("cannot write the CSV: {e}"))?;
    String::from_utf8(bytes).map_err(|e| cli_err!("cannot write the CSV: {e}"))
}
