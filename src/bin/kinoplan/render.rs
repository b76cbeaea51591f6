//! `kinoplan render`: SVG pictures of a plan record, a map alone, or a path with its check
//! report.
//!
//! Inputs, combined as given: a plan record (positional), `--map` (replaces the record's map,
//! or draws a map alone), `--robot` (footprint and limits), `--path` (a path file: replaces
//! the record's path), `--check` (a check report, or a plan record whose `check` is filled:
//! its first violation is marked).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use kinoplan::evidence::MapInputs;
use kinoplan::map::OccupancyGrid;
use kinoplan::path::{Path as KPath, load_path};
use kinoplan::render::{self, CheckReport, Raster, RenderOptions, Scene};
use kinoplan::robot::load_robot;

use crate::cli_err;
use crate::common::{CliError, Output, read_text};
use crate::problem::{MapArgs, flag_error, load_grid};

/// Arguments of `kinoplan render`.
#[derive(clap::Args)]
pub struct Args {
    /// Plan record (JSON, DESIGN §6) written by `kinoplan plan`.
    plan: Option<PathBuf>,
    #[command(flatten)]
    map: MapArgs,
    /// Robot file: footprint outlines and the limits in the plots.
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Path file (plan record, JSON array or CSV of x_m,y_m,theta_rad) to draw.
    #[arg(long)]
    path: Option<PathBuf>,
    /// Check report (or a plan record with `check`): marks the first violation.
    #[arg(long)]
    check: Option<PathBuf>,
    /// Footprint outlines along the path besides start, goal and cusps.
    #[arg(long, default_value_t = 10, allow_hyphen_values = true)]
    footprints: usize,
    /// Largest side of the map panel, pixels.
    #[arg(long, default_value_t = 900.0, allow_hyphen_values = true)]
    size_px: f64,
    /// What the map panel shows: the box around the path, start and goal with their
    /// footprints (manoeuvre), or the whole map. A map alone is shown whole either way.
    #[arg(long, value_enum, default_value_t = Frame::Manoeuvre)]
    frame: Frame,
    /// Margin around the manoeuvre, metres (with --frame manoeuvre) [default: 2].
    #[arg(long, allow_hyphen_values = true)]
    crop_m: Option<f64>,
    /// Write the SVG here (atomically) instead of stdout.
    #[arg(short = 'o', long)]
    out: Option<PathBuf>,
}

/// What the map panel of a picture shows (`--frame`, `plan --svg-frame`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Frame {
    /// The box around the path, start and goal with their footprints, plus a margin.
    Manoeuvre,
    /// The whole map.
    Map,
}

impl Frame {
    /// The picture's [`RenderOptions::crop_margin_m`] for this frame, with the margin `crop_m`
    /// (`flag` names it in the error) when given.
    pub fn crop_margin_m(self, crop_m: Option<f64>, flag: &str) -> Result<Option<f64>, CliError> {
        match (self, crop_m) {
            (_, Some(m)) if !(m.is_finite() && m >= 0.0) => Err(cli_err!(
                "{flag} {m}: must be a finite number of metres >= 0"
            )),
            (Frame::Map, Some(m)) => Err(cli_err!(
                "{flag} {m}: a margin around the manoeuvre needs --frame manoeuvre, not map"
            )),
            (Frame::Map, None) => Ok(None),
            (Frame::Manoeuvre, m) => Ok(Some(m.unwrap_or(render::DEFAULT_FRAME_MARGIN_M))),
        }
    }
}

fn read_json(path: &Path, what: &str) -> Result<serde_json::Value, CliError> {
    let text = read_text(path, what)?;
    serde_json::from_str(&text).map_err(|e| cli_err!("{what} {}: {e}", path.display()))
}

/// The SVG of a plan record (as JSON) over `grid`.
pub fn svg_of_record(
    record: &serde_json::Value,
    grid: Option<&OccupancyGrid>,
    options: &RenderOptions,
) -> Result<String, CliError> {
    let mut scene = Scene::from_record(record)?;
    // the full grid: the picture downsamples the part it shows
    scene.raster = grid.map(|g| Raster::from_grid(g, usize::MAX));
    Ok(render::render_svg(&scene, options)?)
}

/// Runs the subcommand: exit 0 with the picture written, 2 on bad input.
pub fn run(args: Args) -> Result<ExitCode, CliError> {
    let options = RenderOptions {
        footprints: args.footprints,
        map_side_px: if args.size_px.is_finite() && args.size_px >= 100.0 {
            args.size_px
        } else {
            return Err(cli_err!(
                "--size-px {}: must be a number of pixels >= 100",
                args.size_px
            ));
        },
        crop_margin_m: args.frame.crop_margin_m(args.crop_m, "--crop-m")?,
        ..RenderOptions::default()
    };
    if args.plan.is_none() && args.map.map.is_none() && args.path.is_none() {
        return Err(cli_err!(
            "nothing to draw: give a plan record, --map, or --path (see kinoplan render --help)"
        ));
    }
    if let Some(r) = args.map.map_resolution_m
        && !(r.is_finite() && r > 0.0)
    {
        return Err(cli_err!(
            "--map-resolution-m {r}: must be a positive number of metres per cell"
        ));
    }
    let mut scene = Scene::default();
    let mut record_map: Option<(PathBuf, MapInputs)> = None;
    let mut record_res = None;
    if let Some(p) = &args.plan {
        let v = read_json(p, "plan record")?;
        scene = Scene::from_record(&v).map_err(|e| cli_err!("{}: {e}", p.display()))?;
        let (map, res) = render::record_map_source(&v);
        record_res = res;
        if let Some(m) = map {
            let inputs: MapInputs = serde_json::from_value(v["inputs"]["map"].clone())
                .map_err(|e| cli_err!("{}: inputs.map: {e}", p.display()))?;
            match crate::problem::record_map_file(p, &inputs) {
                Some(found) => record_map = Some((found, inputs)),
                None if args.map.map.is_none() => {
                    return Err(cli_err!(
                        "{}: inputs.map.path {m} does not exist (from here or beside the record); give the map with --map",
                        p.display()
                    ));
                }
                None => {}
            }
        }
    }
    let checked = record_map.as_ref().filter(|_| args.map.map.is_none());
    let map_file = args
        .map
        .map
        .clone()
        .or_else(|| record_map.as_ref().map(|(f, _)| f.clone()));
    let inputs: Vec<&Path> = [
        &args.plan,
        &args.map.map,
        &args.robot,
        &args.path,
        &args.check,
        &map_file,
    ]
    .into_iter()
    .flatten()
    .map(|p| p.as_path())
    .collect();
    let output = Output::new(args.out.clone(), &inputs)?;
    if let Some(m) = &map_file {
        let resolution_m = args.map.map_resolution_m.or(record_res);
        let grid = load_grid(m, resolution_m, &args.map.limits()).map_err(|e| flag_error(m, e))?;
        if let (Some(record), Some((_, inputs))) = (&args.plan, checked) {
            crate::problem::check_map_digest(record, inputs, m, &grid)?;
        }
        if args.plan.is_none() {
            scene.bounds_m = grid.bounds_m();
            scene.title = format!("map {}", m.display());
            let (o, f, u) = grid.counts();
            scene.notes.push(format!(
                "{} x {} cells at {} m · free {f} · occupied {o} · unknown {u}",
                grid.width(),
                grid.height(),
                grid.resolution_m()
            ));
        }
        scene.raster = Some(Raster::from_grid(&grid, usize::MAX));
    }
    if let Some(r) = &args.robot {
        let robot = load_robot(r)?;
        let (shape, limits) = render::robot_view(&robot);
        scene.footprint = shape;
        scene.limits = limits;
    }
    if let Some(p) = &args.path {
        let poses: Vec<_> = load_path(p)?.into_iter().map(|t| t.pose).collect();
        let path = KPath::from_poses(&poses).map_err(|e| cli_err!("{}: {e}", p.display()))?;
        scene.path = path.samples;
        if args.plan.is_none() {
            scene.start = scene.path.first().map(|s| s.pose);
            scene.goal = scene.path.last().map(|s| s.pose);
            if scene.title.is_empty() {
                scene.title = format!("path {}", p.display());
            } else {
                scene.title = format!("{} · path {}", scene.title, p.display());
            }
        }
        if map_file.is_none() && args.plan.is_none() {
            // no map: frame the path with a margin
            let (mut b, pad) = (
                [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ],
                1.0,
            );
            for s in &scene.path {
                b = [
                    b[0].min(s.pose.x),
                    b[1].min(s.pose.y),
                    b[2].max(s.pose.x),
                    b[3].max(s.pose.y),
                ];
            }
            scene.bounds_m = [b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad];
        }
    }
    if let Some(c) = &args.check {
        let v = read_json(c, "check report")?;
        let report = if v.get("violations").is_some() {
            v
        } else {
            v.get("check").cloned().unwrap_or(serde_json::Value::Null)
        };
        if report.is_null() {
            return Err(cli_err!(
                "check report {}: no `violations` (and no filled `check` of a plan record)",
                c.display()
            ));
        }
        let report: CheckReport = serde_json::from_value(report)
            .map_err(|e| cli_err!("check report {}: {e}", c.display()))?;
        scene.check = Some(report);
    }
    if let Some((v, _)) = scene.first_violation()
        && let Some(i) = v.index
        && i >= scene.path.len()
    {
        eprintln!(
            "kinoplan: warning: violation index {i} is past the path ({} samples); not marked",
            scene.path.len()
        );
    }
    let svg = render::render_svg(&scene, &options)?;
    output.write(svg.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}
