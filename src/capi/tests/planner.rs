//! Map updates of a planner.

use super::*;

#[test]
fn a_costmap_update_moves_the_plan_and_bad_updates_change_nothing() {
    let planner = disk_planner();
    let (start, goal) = (pose(0.5, 2.0, 0.0), pose(3.5, 2.0, 0.0));
    let before = plan_path(planner, start, goal).expect("a straight plan");
    assert!(before.iter().all(|p| (p.pose.y_m - 2.0).abs() < 1e-6));
    // A wall x in [1.9, 2.1], y in [0, 3.0]: columns 19-20, rows 0-29, lethal (100).
    let wall = [100u8; 2 * 30];
    let spec = kp_grid_spec_default(40, 40, 0.1, 0.0, 0.0);
    let mut update = KpMapUpdate::default();
    // SAFETY: a live planner used by this thread only; valid buffers.
    let s = unsafe {
        kp_planner_update_cells(
            planner,
            19,
            0,
            2,
            30,
            wall.as_ptr(),
            wall.len(),
            &spec,
            &mut update,
        )
    };
    assert_eq!(s, KpStatus::KP_OK, "{}", last_kind());
    assert_eq!(update.cells_changed, 60);
    assert!(update.field_rows_recomputed > 0);
    let after = plan_path(planner, start, goal).expect("a plan over the wall's end");
    // The disk (radius 0.1) passes above the wall: some reference point lies above
    // y = 3.1, and none within 0.1 m of the wall.
    assert!(after.iter().any(|p| p.pose.y_m >= 3.1 - 1e-9));
    for p in &after {
        let (x, y) = (p.pose.x_m, p.pose.y_m);
        let dx = (1.9 - x).max(x - 2.1).max(0.0);
        let dy = (y - 3.0).max(0.0);
        assert!(
            dx.hypot(dy) >= 0.1 - 1e-3,
            "sample ({x}, {y}) touches the wall"
        );
    }
    // Bad updates: wrong length, outside the grid, NULL planner; the map is unchanged.
    // SAFETY: as above.
    unsafe {
        let s = kp_planner_update_cells(
            planner,
            0,
            0,
            3,
            3,
            wall.as_ptr(),
            8,
            &spec,
            ptr::null_mut(),
        );
        assert_eq!(s, KpStatus::KP_ERR_INVALID_ARGUMENT);
        let s = kp_planner_update_cells(
            planner,
            39,
            39,
            2,
            1,
            wall.as_ptr(),
            2,
            &spec,
            ptr::null_mut(),
        );
        assert_eq!(s, KpStatus::KP_ERR_MAP, "{}", last_kind());
        let s = kp_planner_update_cells(
            ptr::null_mut(),
            0,
            0,
            1,
            1,
            wall.as_ptr(),
            1,
            &spec,
            ptr::null_mut(),
        );
        assert_eq!(s, KpStatus::KP_ERR_NULL_POINTER);
    }
    let again = plan_path(planner, start, goal).expect("still the detour");
    assert_eq!(again.len(), after.len());
    // Clearing the wall gives the straight plan back.
    let free = [0u8; 60];
    // SAFETY: as above.
    let s = unsafe {
        kp_planner_update_cells(
            planner,
            19,
            0,
            2,
            30,
            free.as_ptr(),
            free.len(),
            &spec,
            ptr::null_mut(),
        )
    };
    assert_eq!(s, KpStatus::KP_OK);
    let cleared = plan_path(planner, start, goal).expect("straight again");
    assert_eq!(cleared.len(), before.len());
    assert!(cleared.iter().all(|p| (p.pose.y_m - 2.0).abs() < 1e-6));
    // SAFETY: freed once.
    unsafe { kp_planner_free(planner) };
}
