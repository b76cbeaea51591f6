//! Worlds from occupancy buffers.

use super::*;
use crate::map::Cell;

#[test]
fn occupancy_size_mismatch_is_an_error() {
    let data = [0u8; 6];
    let spec = kp_grid_spec_default(4, 2, 0.1, 0.0, 0.0);
    let mut world: *mut KpWorld = ptr::null_mut();
    // SAFETY: valid buffers.
    let s = unsafe { kp_world_from_occupancy(data.as_ptr(), data.len(), &spec, &mut world) };
    assert_eq!(s, KpStatus::KP_ERR_INVALID_ARGUMENT);
    assert_eq!(last_kind(), "bad_size");
    assert!(world.is_null());
    let spec = kp_grid_spec_default(3, 2, 0.1, 0.0, 0.0);
    // SAFETY: valid buffers.
    let s = unsafe { kp_world_from_occupancy(data.as_ptr(), data.len(), &spec, &mut world) };
    assert_eq!(s, KpStatus::KP_OK);
    assert!(!world.is_null());
    // SAFETY: a live world, freed once.
    unsafe { kp_world_free(world) };
}

#[test]
fn occupancy_values_are_classified_with_row_zero_at_the_bottom() {
    // 2 x 2: bottom row (row 0) free | occupied, top row unknown (-1) | 64 (free).
    let data = [0u8, 100, 255, 64];
    let spec = kp_grid_spec_default(2, 2, 1.0, -1.0, 0.0);
    let mut world: *mut KpWorld = ptr::null_mut();
    // SAFETY: valid buffers.
    let s = unsafe { kp_world_from_occupancy(data.as_ptr(), data.len(), &spec, &mut world) };
    assert_eq!(s, KpStatus::KP_OK);
    // SAFETY: a live world.
    let grid = unsafe { &*world }.world.grid().cloned();
    let grid = grid.expect("a grid world");
    assert_eq!(grid.cell_at([-0.5, 0.5]), Some(Cell::Free));
    assert_eq!(grid.cell_at([0.5, 0.5]), Some(Cell::Occupied));
    assert_eq!(grid.cell_at([-0.5, 1.5]), Some(Cell::Unknown));
    assert_eq!(grid.cell_at([0.5, 1.5]), Some(Cell::Free));
    // SAFETY: a live world, freed once.
    unsafe { kp_world_free(world) };
}
