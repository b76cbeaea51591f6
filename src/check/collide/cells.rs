//! The map's cells as the checker sees them: sorted runs per grid row in the local frame, and
//! the record of what a test found (bounds, a cell, a polygon, unknown space).

use super::Contact;
use crate::map::runs::{RowRuns, RunTag};

/// The map's cells as row runs, placed in the checker's local frame.
pub(super) struct GridView<'a> {
    pub(super) runs: &'a RowRuns,
    /// Grid origin in the local frame.
    pub(super) g: [f64; 2],
    /// Cell size, metres.
    pub(super) h: f64,
}

impl GridView<'_> {
    /// The grid rows whose band meets `[y0, y1]` (local).
    pub(super) fn rows_of(&self, y0: f64, y1: f64) -> std::ops::Range<usize> {
        let h = self.runs.height();
        let r0 = ((y0 - self.g[1]) / self.h).floor();
        let r1 = ((y1 - self.g[1]) / self.h).floor() + 1.0;
        let clamp = |v: f64| v.clamp(0.0, h as f64) as usize;
        clamp(r0)..clamp(r1)
    }

    pub(super) fn band(&self, row: usize) -> (f64, f64) {
        (
            self.g[1] + row as f64 * self.h,
            self.g[1] + (row + 1) as f64 * self.h,
        )
    }

    /// Records the runs of `row` whose cells overlap the open x-interval `(a, b)` by more than
    /// `eps` (the scene's widening of [`super::EPS_M`]).
    pub(super) fn collect(&self, row: usize, a: f64, b: f64, eps: f64, found: &mut Found) {
        if a >= b {
            return;
        }
        let w = self.runs.width() as f64;
        let c0 = ((a - self.g[0]) / self.h).floor().clamp(0.0, w) as u32;
        let c1 = (((b - self.g[0]) / self.h).floor() + 1.0).clamp(0.0, w) as u32;
        for run in self.runs.runs_meeting(row, c0, c1) {
            let x0 = self.g[0] + run.col0 as f64 * self.h;
            let x1 = self.g[0] + run.col1 as f64 * self.h;
            if b > x0 + eps && a < x1 - eps {
                match run.tag {
                    RunTag::Occupied => found.obstacle = true,
                    RunTag::Unknown => found.unknown = true,
                }
                if found.obstacle {
                    return;
                }
            }
        }
    }
}

/// What the tests of one pose or interval found so far.
#[derive(Default)]
pub(super) struct Found {
    pub(super) out: bool,
    pub(super) obstacle: bool,
    pub(super) polygon: Option<usize>,
    pub(super) unknown: bool,
}

impl Found {
    pub(super) fn polygon(&mut self, index: usize) {
        self.obstacle = true;
        self.polygon.get_or_insert(index);
    }

    /// Nothing more can change the reported contact.
    pub(super) fn blocked(&self) -> bool {
        self.out || self.obstacle
    }

    pub(super) fn contact(&self) -> Option<Contact> {
        if self.out {
            Some(Contact::OutOfMap)
        } else if self.obstacle {
            Some(Contact::Obstacle(self.polygon))
        } else if self.unknown {
            Some(Contact::Unknown)
        } else {
            None
        }
    }
}
