//! Building the checker from a world, and updating it after cells changed.

use std::f64::consts::FRAC_1_SQRT_2;

use super::esdf::{self, DistanceField};
use super::footprint::FootprintModel;
use super::shapes::{self, Obstacles, PartTag};
use super::{CheckerUpdate, CollisionChecker, CollisionError, CollisionOptions};
use crate::map::polygon::{boundary_distance, contains_point};
use crate::map::runs::RowRuns;
use crate::map::{Cell, CellRegion, World};
use crate::robot::Footprint;

/// The shape of the grid a checker was built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct GridInfo {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) resolution_m: f64,
    pub(super) origin_m: [f64; 2],
    /// Field cells per grid cell along each axis.
    pub(super) k: usize,
    pub(super) allow_unknown: bool,
}

/// Whether a grid cell blocks, and as what.
#[inline]
pub(super) fn blocked_tag(c: Cell, allow_unknown: bool) -> Option<PartTag> {
    match c {
        Cell::Free => None,
        Cell::Occupied => Some(PartTag::Occupied),
        Cell::Unknown if allow_unknown => None,
        Cell::Unknown => Some(PartTag::Unknown),
    }
}

/// True when row `row` has the maximal run `[c0, c1)` of `tag` (same tag in every cell, a
/// different one, or the grid edge, on both sides).
pub(super) fn has_run(
    w: usize,
    tag_at: &impl Fn(usize, usize) -> Option<PartTag>,
    row: usize,
    c0: usize,
    c1: usize,
    tag: PartTag,
) -> bool {
    (c0 == 0 || tag_at(c0 - 1, row) != Some(tag))
        && (c1 == w || tag_at(c1, row) != Some(tag))
        && (c0..c1).all(|c| tag_at(c, row) == Some(tag))
}

/// The obstacle decomposition of a grid: every *stack* (a maximal run of equally tagged
/// blocked cells in a row, extended up and down over the rows that have exactly the same
/// maximal run) as grid cells `[col0, row0, col1, row1)`. Returns the stacks that have a run
/// in one of `rows` and whose columns with their two neighbours, `[col0 - 1, col1]`, meet
/// `cols`; with all rows and columns, the whole decomposition.
///
/// A stack is fixed by the cells it covers and their left/right neighbours, and by the rows
/// just below and above it; so after cells of the box `cols x rows'` change, exactly the
/// stacks meeting rows `rows'.start - 1 ..= rows'.end` and columns as above can differ.
pub(super) fn grid_stacks(
    w: usize,
    h: usize,
    tag_at: &impl Fn(usize, usize) -> Option<PartTag>,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
) -> Vec<([usize; 4], PartTag)> {
    let mut out = Vec::new();
    for row in rows.start..rows.end.min(h) {
        let mut col = 0;
        while col < w {
            let Some(tag) = tag_at(col, row) else {
                col += 1;
                continue;
            };
            let c0 = col;
            while col < w && tag_at(col, row) == Some(tag) {
                col += 1;
            }
            let c1 = col;
            if c0 > cols.end || c1 < cols.start {
                continue;
            }
            let below = row > 0 && has_run(w, tag_at, row - 1, c0, c1, tag);
            if below && row > rows.start {
                continue; // found from the row below already
            }
            let mut r0 = row;
            while r0 > 0 && has_run(w, tag_at, r0 - 1, c0, c1, tag) {
                r0 -= 1;
            }
            let mut r1 = row + 1;
            while r1 < h && has_run(w, tag_at, r1, c0, c1, tag) {
                r1 += 1;
            }
            out.push(([c0, r0, c1, r1], tag));
        }
    }
    out
}

/// Half a field cell's diagonal, slightly widened: a polygon blocks every field cell whose
/// centre it comes within this of.
pub(super) fn polygon_reach(res: f64) -> f64 {
    res * FRAC_1_SQRT_2 * (1.0 + 1e-9) + 1e-12
}

/// The field cells `[col0, row0, col1, row1)` a polygon (local frame) can block.
pub(super) fn polygon_raster_box(v: &[[f64; 2]], res: f64, w: usize, h: usize) -> [usize; 4] {
    let pb = crate::map::polygon::bounds_of(v);
    let reach = polygon_reach(res);
    let c0 = (((pb[0] - reach) / res).floor().max(0.0)) as usize;
    let r0 = (((pb[1] - reach) / res).floor().max(0.0)) as usize;
    let c1 = ((((pb[2] + reach) / res).ceil()).max(0.0) as usize).min(w);
    let r1 = ((((pb[3] + reach) / res).ceil()).max(0.0) as usize).min(h);
    [c0, r0, c1, r1]
}

/// Whether the polygon blocks field cell `(col, row)` (its centre lies inside or within
/// [`polygon_reach`] of it).
pub(super) fn polygon_blocks(v: &[[f64; 2]], res: f64, col: usize, row: usize) -> bool {
    let c = [(col as f64 + 0.5) * res, (row as f64 + 0.5) * res];
    contains_point(v, c) || boundary_distance(v, c) <= polygon_reach(res)
}

pub(super) enum RejectField {
    Same,
    Own(DistanceField),
    None,
}

impl CollisionChecker {
    /// Builds the checker for `footprint` in `world`.
    ///
    /// Errors on an out-of-range option or a footprint without area.
    pub fn new(
        world: &World,
        footprint: &Footprint,
        options: CollisionOptions,
    ) -> Result<Self, CollisionError> {
        if !(options.tolerance_m.is_finite() && options.tolerance_m > 0.0) {
            return Err(CollisionError::InvalidOption {
                field: "tolerance_m",
                value: options.tolerance_m,
                reason: "must be a finite positive number of metres",
            });
        }
        if !(options.polygon_field_resolution_m.is_finite()
            && options.polygon_field_resolution_m > 0.0)
        {
            return Err(CollisionError::InvalidOption {
                field: "polygon_field_resolution_m",
                value: options.polygon_field_resolution_m,
                reason: "must be a finite positive number of metres",
            });
        }
        if !(1..=4).contains(&options.field_subdivision) {
            return Err(CollisionError::InvalidOption {
                field: "field_subdivision",
                value: options.field_subdivision as f64,
                reason: "must be 1, 2, 3 or 4",
            });
        }
        if options.max_polygon_field_cells == 0 {
            return Err(CollisionError::InvalidOption {
                field: "max_polygon_field_cells",
                value: 0.0,
                reason: "must be positive",
            });
        }
        let fp = FootprintModel::new(footprint)?;
        let b = world.bounds_m();
        let origin = [b[0], b[1]];
        let size = [b[2] - b[0], b[3] - b[1]];
        let mut parts = Vec::new();
        let (w, h, res, mut blocked) = match world.grid() {
            Some(grid) => {
                let (w, h, res) = (grid.width(), grid.height(), grid.resolution_m());
                let cells = grid.cells();
                let allow = world.allow_unknown;
                let tag_at = |col: usize, row: usize| blocked_tag(cells[row * w + col], allow);
                let blocked: Vec<bool> = cells
                    .iter()
                    .map(|&c| blocked_tag(c, allow).is_some())
                    .collect();
                for (run, tag) in grid_stacks(w, h, &tag_at, 0..h, 0..w) {
                    parts.push(Obstacles::cell_run(run, res, tag));
                }
                (w, h, res, blocked)
            }
            None => {
                let mut res = options.polygon_field_resolution_m;
                let cells = |r: f64| ((size[0] / r).ceil() * (size[1] / r).ceil()).max(1.0);
                while cells(res) > options.max_polygon_field_cells as f64 {
                    res *= 2.0;
                }
                let w = ((size[0] / res).ceil() as usize).max(1);
                let h = ((size[1] / res).ceil() as usize).max(1);
                (w, h, res, vec![false; w * h])
            }
        };
        let blocked_grid_cells = blocked.iter().filter(|&&b| b).count();
        let (gw, gh) = (w, h);
        // Refine the field: k x k field cells per map cell.
        // Polygon-only worlds are rasterised at `polygon_field_resolution_m` directly.
        let mut k = if world.grid().is_some() {
            options.field_subdivision
        } else {
            1
        };
        while k > 1 && w * h * k * k > 16_000_000 {
            k -= 1;
        }
        let (w, h, res) = if k > 1 {
            let (fw, fh) = (w * k, h * k);
            let mut fine = vec![false; fw * fh];
            for row in 0..fh {
                for col in 0..fw {
                    fine[row * fw + col] = blocked[(row / k) * w + col / k];
                }
            }
            blocked = fine;
            (fw, fh, res / k as f64)
        } else {
            (w, h, res)
        };
        let cells_only = blocked.clone();
        let any_cells = blocked_grid_cells > 0;
        let mut polygons_local = Vec::with_capacity(world.polygons().len());
        for (i, poly) in world.polygons().iter().enumerate() {
            let v = poly.translated(origin);
            parts.extend(Obstacles::polygon_parts(&v, PartTag::Polygon(i)));
            let r = polygon_raster_box(&v, res, w, h);
            for row in r[1]..r[3] {
                for col in r[0]..r[2] {
                    if polygon_blocks(&v, res, col, row) {
                        blocked[row * w + col] = true;
                    }
                }
            }
            polygons_local.push(v);
        }
        let field = DistanceField::new(w, h, res, &blocked);
        let reject_field = if world.polygons().is_empty() {
            RejectField::Same
        } else if any_cells {
            RejectField::Own(DistanceField::new(w, h, res, &cells_only))
        } else {
            RejectField::None
        };
        shapes::sort_canonical(&mut parts);
        let grid = world.grid().map(|g| GridInfo {
            width: gw,
            height: gh,
            resolution_m: g.resolution_m(),
            origin_m: g.origin_m(),
            k,
            allow_unknown: world.allow_unknown,
        });
        Ok(CollisionChecker {
            world: world.clone(),
            runs: world.grid().map(|g| RowRuns::new(g, world.allow_unknown)),
            origin,
            size,
            field,
            reject_field,
            obstacles: Obstacles::new(parts),
            fp,
            options,
            grid,
            polygons_local,
            blocked_grid_cells,
        })
    }

    /// Brings the checker to the state [`CollisionChecker::new`] would build for `world`,
    /// which must be the world this checker was built from (same grid shape, resolution,
    /// origin, polygons and unknown-space policy) with changes only to the grid cells inside
    /// `region` (for example after [`World::set_cells`]). Cells outside `region` are not
    /// read; if they differ, the checker no longer matches `world` (this is not detected).
    ///
    /// Work done, and why the result equals a rebuild:
    /// - Distance field: the columns under `region` are re-run in full (the column pass
    ///   depends on its own column only), and the row pass is re-run on exactly the rows where
    ///   a column value changed (the row pass depends on its own row only). Values are
    ///   bit-equal to a rebuild; see `esdf.rs`. The same for the obstacle-cells-only field
    ///   used when polygons are present.
    /// - Exact shapes: the grid decomposition into stacks of row runs changes only for
    ///   stacks meeting rows `row0 - 1 ..= row_end` and columns `col0 - 1 ..= col_end`; those
    ///   are removed and recomputed from `world`, and the BVH is rebuilt over the parts in the
    ///   canonical order `new` uses, so every query visits the same parts in the same order.
    ///
    /// Errors, changing nothing, when the world is not compatible with the checker or
    /// `region` leaves the grid.
    pub fn update_cells(
        &mut self,
        world: &World,
        region: CellRegion,
    ) -> Result<CheckerUpdate, CollisionError> {
        let bad = |reason: String| Err(CollisionError::Update { reason });
        let Some(info) = self.grid else {
            return bad("the checker was built for a world without a grid".into());
        };
        let Some(grid) = world.grid() else {
            return bad("the world has no grid".into());
        };
        if grid.width() != info.width
            || grid.height() != info.height
            || grid.resolution_m().to_bits() != info.resolution_m.to_bits()
            || grid.origin_m() != info.origin_m
        {
            return bad(format!(
                "the world's grid ({} x {} cells of {} m at {:?}) is not the one the checker \
                 was built from ({} x {} cells of {} m at {:?})",
                grid.width(),
                grid.height(),
                grid.resolution_m(),
                grid.origin_m(),
                info.width,
                info.height,
                info.resolution_m,
                info.origin_m
            ));
        }
        if world.allow_unknown != info.allow_unknown {
            return bad(format!(
                "allow_unknown changed from {} to {}; build a new checker",
                info.allow_unknown, world.allow_unknown
            ));
        }
        if world.polygons().len() != self.polygons_local.len()
            || world.bounds_m() != self.bounds_m()
        {
            return bad("the world's polygons or bounds differ from the checker's".into());
        }
        if let Err(e) = grid.check_region(region) {
            return bad(e.to_string());
        }
        let (gw, gh, k) = (info.width, info.height, info.k);
        let allow = info.allow_unknown;
        let cells = grid.cells();
        let tag_at = |col: usize, row: usize| blocked_tag(cells[row * gw + col], allow);
        let (uc0, ur0, uc1, ur1) = (region.col0, region.row0, region.col_end(), region.row_end());
        let mut out = CheckerUpdate::default();

        // Blocked grid cells before and after (for the choice of reject field, and stats).
        let cells_field = match &self.reject_field {
            RejectField::Same => Some(&self.field),
            RejectField::Own(f) => Some(f),
            RejectField::None => None,
        };
        let mut flips = 0usize;
        let mut now_blocked = 0usize;
        let mut was_blocked = 0usize;
        for row in ur0..ur1 {
            for col in uc0..uc1 {
                let was = cells_field.is_some_and(|f| f.is_blocked(col * k, row * k));
                let now = tag_at(col, row).is_some();
                was_blocked += usize::from(was);
                now_blocked += usize::from(now);
                flips += usize::from(was != now);
            }
        }
        out.blocked_cells_changed = flips;
        let blocked_after = self.blocked_grid_cells - was_blocked + now_blocked;

        // Distance fields over the field cells under the region.
        let res = self.field.h_m;
        let (fc0, fr0, fc1, fr1) = (uc0 * k, ur0 * k, uc1 * k, ur1 * k);
        let fw = fc1 - fc0;
        let mut poly = vec![false; fw * (fr1 - fr0)];
        for v in &self.polygons_local {
            let r = polygon_raster_box(v, res, self.field.width, self.field.height);
            for row in r[1].max(fr0)..r[3].min(fr1) {
                for col in r[0].max(fc0)..r[2].min(fc1) {
                    let i = (row - fr0) * fw + col - fc0;
                    if !poly[i] && polygon_blocks(v, res, col, row) {
                        poly[i] = true;
                    }
                }
            }
        }
        let cell_blocked = |col: usize, row: usize| tag_at(col / k, row / k).is_some();
        let mut changed_box: Option<[usize; 4]> = None;
        let mut merge = |c: esdf::FieldChange, out: &mut CheckerUpdate| {
            out.field_rows_recomputed += c.rows_recomputed;
            out.field_cells_changed += c.cells_changed;
            if let Some(b) = c.changed_box {
                changed_box = Some(match changed_box {
                    None => b,
                    Some(a) => [
                        a[0].min(b[0]),
                        a[1].min(b[1]),
                        a[2].max(b[2]),
                        a[3].max(b[3]),
                    ],
                });
            }
        };
        let c = self.field.update(fc0, fr0, fc1, fr1, |col, row| {
            cell_blocked(col, row) || poly[(row - fr0) * fw + col - fc0]
        });
        merge(c, &mut out);
        let fresh_reject = match std::mem::replace(&mut self.reject_field, RejectField::None) {
            RejectField::Same => RejectField::Same,
            _ if blocked_after == 0 => RejectField::None,
            RejectField::Own(mut f) => {
                // Only the inscribed-disk reject reads this field, not the distance bounds:
                // its changes count in the stats, not in `changed_bounds_m`.
                let c = f.update(fc0, fr0, fc1, fr1, cell_blocked);
                out.field_rows_recomputed += c.rows_recomputed;
                out.field_cells_changed += c.cells_changed;
                RejectField::Own(f)
            }
            RejectField::None => {
                // The first blocked cells of a polygon world: build the cells-only field.
                let (w, h) = (self.field.width, self.field.height);
                let mut mask = vec![false; w * h];
                for row in 0..h {
                    for col in 0..w {
                        mask[row * w + col] = cell_blocked(col, row);
                    }
                }
                out.field_rows_recomputed += h;
                RejectField::Own(DistanceField::new(w, h, res, &mask))
            }
        };
        self.reject_field = fresh_reject;
        self.blocked_grid_cells = blocked_after;
        out.changed_bounds_m = changed_box.map(|b| {
            // One field cell wider on each side: covers every point whose (clamped) lookup
            // cell changed, whatever the rounding of the cell index.
            let o = self.origin;
            [
                o[0] + (b[0] as f64 - 1.0) * res,
                o[1] + (b[1] as f64 - 1.0) * res,
                o[0] + (b[2] as f64 + 1.0) * res,
                o[1] + (b[3] as f64 + 1.0) * res,
            ]
        });

        // Exact shapes.
        let rows = ur0.saturating_sub(1)..(ur1 + 1).min(gh);
        let stacks = grid_stacks(gw, gh, &tag_at, rows, uc0..uc1);
        let gres = info.resolution_m;
        let added: Vec<_> = stacks
            .into_iter()
            .map(|(run, tag)| Obstacles::cell_run(run, gres, tag))
            .collect();
        out.parts_added = added.len();
        out.parts_removed = self.obstacles.replace_grid_parts(
            |c| c[3] >= ur0 && c[1] <= ur1 && c[0] <= uc1 && c[2] >= uc0,
            added,
        );
        // The loaded map the independent checker reads: the region's cells and rows.
        let cells: Vec<Cell> = (region.row0..region.row_end())
            .flat_map(|r| (region.col0..region.col_end()).map(move |c| (c, r)))
            .map(|(c, r)| grid.cell(c, r).unwrap_or(Cell::Free))
            .collect();
        // The world's grid was checked above to have this shape, so the region fits.
        self.world
            .set_cells(region, &cells)
            .map_err(|e| CollisionError::Update {
                reason: e.to_string(),
            })?;
        if let (Some(runs), Some(g)) = (self.runs.as_mut(), self.world.grid()) {
            runs.update_rows(g, region.row0..region.row_end());
        }
        Ok(out)
    }
}
