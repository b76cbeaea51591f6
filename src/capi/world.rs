//! Worlds: [`kp_world_from_ros_yaml`], [`kp_world_from_occupancy`], [`kp_world_free`].

use std::ffi::c_char;

use super::args::{boxed, free_handle, handle, out_slot, slice_arg, str_arg};
use super::labels::{kind, label};
use super::status::{Failure, boundary};
use super::types::classify;
use super::*;
use crate::map::{Cell, OccupancyGrid, World, load_ros_map};

/// A world: occupancy grid and/or polygons, with bounds (opaque).
pub struct KpWorld {
    pub(super) world: World,
}

/// Loads a ROS map_server map (YAML + PGM/PNG, DESIGN §4) as a world. Unknown cells are
/// obstacles.
///
/// # Safety
/// `yaml_path` is a NUL-terminated string; `out` is valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_world_from_ros_yaml(
    yaml_path: *const c_char,
    out: *mut *mut KpWorld,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let path = unsafe { str_arg(yaml_path, "yaml_path") }?;
        let (grid, _) = load_ros_map(std::path::Path::new(path)).map_err(|e| {
            Failure::new(
                KpStatus::KP_ERR_MAP,
                label::PERCEPTION_ERROR,
                kind::INVALID_MAP,
                e.to_string(),
            )
        })?;
        boxed(
            slot,
            KpWorld {
                world: World::from_grid(grid),
            },
        );
        Ok(())
    })
}

/// A world from an in-memory occupancy buffer of `data_len == width * height` bytes, shaped as
/// `*spec` says (see [`KpGridSpec`] for the row order and the classification of values).
///
/// # Safety
/// `data` is valid for reading `data_len` bytes; `spec` is readable; `out` is valid for one
/// pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_world_from_occupancy(
    data: *const u8,
    data_len: usize,
    spec: *const KpGridSpec,
    out: *mut *mut KpWorld,
) -> KpStatus {
    boundary(|| {
        // SAFETY: the caller's contract.
        let slot = unsafe { out_slot(out, "out") }?;
        let spec = *unsafe { handle(spec, "spec") }?;
        let data = unsafe { slice_arg(data, data_len, "data") }?;
        let (w, h) = (spec.width as usize, spec.height as usize);
        if w.checked_mul(h) != Some(data_len) {
            return Err(Failure::invalid(
                kind::BAD_SIZE,
                format!(
                    "data_len = {data_len} bytes but width x height = {} x {} = {} cells",
                    spec.width,
                    spec.height,
                    w.saturating_mul(h)
                ),
            ));
        }
        if spec.origin_yaw_rad != 0.0 {
            return Err(Failure::invalid(
                kind::UNSUPPORTED_ROTATION,
                format!(
                    "origin_yaw_rad = {} rad: only grids aligned with the world frame (yaw 0) are supported",
                    spec.origin_yaw_rad
                ),
            ));
        }
        let cells: Vec<Cell> = data.iter().map(|&v| classify(v, &spec)).collect();
        let grid = OccupancyGrid::from_cells(
            w,
            h,
            spec.resolution_m,
            [spec.origin_x_m, spec.origin_y_m],
            cells,
        )
        .map_err(|e| {
            Failure::new(
                KpStatus::KP_ERR_MAP,
                label::PERCEPTION_ERROR,
                kind::INVALID_MAP,
                e.to_string(),
            )
        })?;
        let world = World::from_grid(grid).with_allow_unknown(spec.allow_unknown != 0);
        boxed(slot, KpWorld { world });
        Ok(())
    })
}

/// Frees a world (NULL is ignored).
///
/// # Safety
/// `world` is NULL or a live world not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kp_world_free(world: *mut KpWorld) {
    free_handle(world);
}
