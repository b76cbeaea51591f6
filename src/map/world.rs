//! The world the collision checker checks against: a grid, polygons and bounds.

use super::*;

/// What the collision checker checks against: an optional grid, polygon obstacles, and the
/// rectangular bounds of the world. Everything outside the bounds is out of the map.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    grid: Option<OccupancyGrid>,
    polygons: Vec<PolygonObstacle>,
    bounds_m: [f64; 4],
    /// When true, [`Cell::Unknown`] cells are treated as free space; when false (the default)
    /// they are obstacles.
    pub allow_unknown: bool,
}

impl World {
    /// A world made of a grid; its bounds are the grid's extent.
    pub fn from_grid(grid: OccupancyGrid) -> Self {
        let bounds_m = grid.bounds_m();
        World {
            grid: Some(grid),
            polygons: Vec::new(),
            bounds_m,
            allow_unknown: false,
        }
    }

    /// A polygon-only world inside `bounds_m = [min_x, min_y, max_x, max_y]`.
    ///
    /// Errors when the bounds are not finite or empty.
    pub fn from_polygons(
        bounds_m: [f64; 4],
        polygons: Vec<PolygonObstacle>,
    ) -> Result<Self, MapError> {
        if !bounds_m.iter().all(|v| v.is_finite())
            || bounds_m[2] <= bounds_m[0]
            || bounds_m[3] <= bounds_m[1]
        {
            return Err(MapError::invalid(
                "<input>",
                "bounds_m",
                format!("{bounds_m:?}"),
                "bounds must be finite with min < max",
            ));
        }
        Ok(World {
            grid: None,
            polygons,
            bounds_m,
            allow_unknown: false,
        })
    }

    /// Adds a polygon obstacle on top of the world (builder style).
    pub fn with_polygon(mut self, polygon: PolygonObstacle) -> Self {
        self.polygons.push(polygon);
        self
    }

    /// Sets the unknown-space policy (builder style).
    pub fn with_allow_unknown(mut self, allow_unknown: bool) -> Self {
        self.allow_unknown = allow_unknown;
        self
    }

    /// Overwrites the grid cells of `region` (see [`OccupancyGrid::set_region`]); returns how
    /// many changed. Errors when the world has no grid, or as `set_region`.
    pub fn set_cells(&mut self, region: CellRegion, cells: &[Cell]) -> Result<usize, MapError> {
        match self.grid.as_mut() {
            Some(g) => g.set_region(region, cells),
            None => Err(MapError::invalid(
                "<update>",
                "region",
                region,
                "the world has no occupancy grid to update",
            )),
        }
    }

    /// The grid, if any.
    pub fn grid(&self) -> Option<&OccupancyGrid> {
        self.grid.as_ref()
    }

    /// The polygon obstacles, in the order given (their index is reported in collisions).
    pub fn polygons(&self) -> &[PolygonObstacle] {
        &self.polygons
    }

    /// World bounds `[min_x, min_y, max_x, max_y]`, metres.
    pub fn bounds_m(&self) -> [f64; 4] {
        self.bounds_m
    }

    /// The local origin: world coordinates that internal computations subtract first (the
    /// lower-left corner of the bounds).
    pub fn local_origin_m(&self) -> [f64; 2] {
        [self.bounds_m[0], self.bounds_m[1]]
    }

    /// True when the point lies inside the bounds (closed).
    pub fn contains_point(&self, p_m: [f64; 2]) -> bool {
        p_m[0] >= self.bounds_m[0]
            && p_m[0] <= self.bounds_m[2]
            && p_m[1] >= self.bounds_m[1]
            && p_m[1] <= self.bounds_m[3]
    }
}
