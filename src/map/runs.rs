//! Run-length rows of a grid's blocked cells: per grid row, the maximal runs of equally
//! blocking cells, sorted by column. The independent feasibility checker ([`crate::check`])
//! decides collisions on this view of the map, so that its verdict shares nothing with the
//! collision module's distance field and obstacle shapes beyond the loaded grid itself.

use std::ops::Range;

use super::{Cell, OccupancyGrid};

/// What a run of cells blocks as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RunTag {
    /// Occupied cells.
    Occupied,
    /// Unknown cells, unknown space not being allowed.
    Unknown,
}

/// A maximal run `[col0, col1)` of cells of one row that block with the same tag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// First column of the run.
    pub col0: u32,
    /// One past the last column of the run.
    pub col1: u32,
    /// What the cells are.
    pub tag: RunTag,
}

/// The blocked cells of a grid as sorted runs per row (row 0 at the bottom, as in
/// [`OccupancyGrid`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RowRuns {
    width: usize,
    allow_unknown: bool,
    rows: Vec<Vec<Run>>,
}

fn tag_of(cell: Cell, allow_unknown: bool) -> Option<RunTag> {
    match cell {
        Cell::Free => None,
        Cell::Occupied => Some(RunTag::Occupied),
        Cell::Unknown if allow_unknown => None,
        Cell::Unknown => Some(RunTag::Unknown),
    }
}

fn runs_of(cells: &[Cell], allow_unknown: bool) -> Vec<Run> {
    let mut out = Vec::new();
    let mut col = 0;
    while col < cells.len() {
        let Some(tag) = tag_of(cells[col], allow_unknown) else {
            col += 1;
            continue;
        };
        let c0 = col;
        while col < cells.len() && tag_of(cells[col], allow_unknown) == Some(tag) {
            col += 1;
        }
        out.push(Run {
            col0: c0 as u32,
            col1: col as u32,
            tag,
        });
    }
    out
}

impl RowRuns {
    /// The runs of every row of `grid`; unknown cells block unless `allow_unknown`.
    pub fn new(grid: &OccupancyGrid, allow_unknown: bool) -> Self {
        let w = grid.width();
        let rows = grid
            .cells()
            .chunks(w)
            .map(|row| runs_of(row, allow_unknown))
            .collect();
        RowRuns {
            width: w,
            allow_unknown,
            rows,
        }
    }

    /// Recomputes the runs of `rows` from `grid` (after cells there changed). The grid must
    /// have the size this was built from.
    pub fn update_rows(&mut self, grid: &OccupancyGrid, rows: Range<usize>) {
        let w = self.width;
        for r in rows.start..rows.end.min(self.rows.len()) {
            self.rows[r] = runs_of(&grid.cells()[r * w..(r + 1) * w], self.allow_unknown);
        }
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.rows.len()
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The runs of row `row`, sorted by column (empty outside the grid).
    pub fn row(&self, row: usize) -> &[Run] {
        self.rows.get(row).map_or(&[], |r| r.as_slice())
    }

    /// The runs of row `row` that meet the column range `[c0, c1)` (by binary search).
    pub fn runs_meeting(&self, row: usize, c0: u32, c1: u32) -> &[Run] {
        let runs = self.row(row);
        let first = runs.partition_point(|r| r.col1 <= c0);
        let last = first + runs[first..].partition_point(|r| r.col0 < c1);
        &runs[first..last]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_maximal_and_found_by_range() {
        let mut g = OccupancyGrid::new(10, 2, 1.0, [0.0, 0.0], Cell::Free).unwrap();
        for c in [1, 2, 3, 6] {
            g.set_cell(c, 0, Cell::Occupied);
        }
        g.set_cell(4, 0, Cell::Unknown);
        g.set_cell(9, 1, Cell::Unknown);
        let r = RowRuns::new(&g, false);
        assert_eq!(
            r.row(0),
            &[
                Run {
                    col0: 1,
                    col1: 4,
                    tag: RunTag::Occupied
                },
                Run {
                    col0: 4,
                    col1: 5,
                    tag: RunTag::Unknown
                },
                Run {
                    col0: 6,
                    col1: 7,
                    tag: RunTag::Occupied
                },
            ]
        );
        assert_eq!(r.runs_meeting(0, 4, 6).len(), 1);
        assert_eq!(r.runs_meeting(0, 3, 7).len(), 3);
        assert_eq!(r.runs_meeting(0, 7, 10).len(), 0);
        assert_eq!(RowRuns::new(&g, true).row(1), &[]);
        g.set_cell(5, 1, Cell::Occupied);
        let mut r2 = r.clone();
        r2.update_rows(&g, 1..2);
        assert_eq!(r2.row(1).len(), 2);
    }
}
