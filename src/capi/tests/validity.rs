//! The caller's validity callbacks: arguments, motion and pose callbacks steering the plan,
//! pose sampling along motions, threads.

use std::ffi::c_void;
use std::sync::atomic::{AtomicBool, Ordering};

use super::*;
use crate::capi::types::kp_pose;
use crate::geom::Pose2;
use crate::motion::Primitive;
use crate::motion::poses_along;

/// What the test callbacks see: a call counter and a forbidden box for reference points.
struct Probe {
    calls: std::sync::atomic::AtomicUsize,
    /// [x_min, y_min, x_max, y_max], metres.
    forbidden: [f64; 4],
    /// Set when a motion's `start` argument differs from `motion.start`.
    mismatch: AtomicBool,
}

impl Probe {
    fn new(forbidden: [f64; 4]) -> Self {
        Self {
            calls: std::sync::atomic::AtomicUsize::new(0),
            forbidden,
            mismatch: AtomicBool::new(false),
        }
    }
    fn calls(&self) -> usize {
        self.calls.load(Ordering::Relaxed)
    }
    fn inside(&self, p: &KpPose) -> bool {
        let [x0, y0, x1, y1] = self.forbidden;
        p.x_m >= x0 && p.x_m <= x1 && p.y_m >= y0 && p.y_m <= y1
    }
}

unsafe extern "C" fn pose_outside_box(user_data: *mut c_void, pose: *const KpPose) -> bool {
    // SAFETY: the tests pass a live Probe and a valid pose.
    let (probe, pose) = unsafe { (&*(user_data as *const Probe), &*pose) };
    probe.calls.fetch_add(1, Ordering::Relaxed);
    !probe.inside(pose)
}

unsafe extern "C" fn motion_counted(
    user_data: *mut c_void,
    start: *const KpPose,
    motion: *const KpMotion,
) -> bool {
    // SAFETY: the tests pass a live Probe and valid pointers.
    let (probe, start, motion) = unsafe { (&*(user_data as *const Probe), &*start, &*motion) };
    probe.calls.fetch_add(1, Ordering::Relaxed);
    if *start != motion.start {
        probe.mismatch.store(true, Ordering::Relaxed);
    }
    // The plugin's own sweep: reference points every 1 cm along the motion.
    let prim = match motion.kind {
        KpPrimitiveKind::KP_PRIMITIVE_STRAIGHT => Primitive::Straight {
            length_m: motion.length_m,
        },
        KpPrimitiveKind::KP_PRIMITIVE_ARC => Primitive::Arc {
            curvature_per_m: motion.curvature_per_m,
            length_m: motion.length_m,
        },
        KpPrimitiveKind::KP_PRIMITIVE_ROTATE => Primitive::Rotate {
            angle_rad: motion.angle_rad,
        },
    };
    let from = Pose2::new(start.x_m, start.y_m, start.theta_rad);
    let n = (motion.length_m.abs() / 0.01).ceil().max(1.0) as usize;
    (0..=n).all(|i| {
        let at = prim.pose_at(&from, prim.signed_extent() * i as f64 / n as f64);
        !probe.inside(&kp_pose(&at))
    })
}

unsafe extern "C" fn motion_never(
    user_data: *mut c_void,
    _: *const KpPose,
    _: *const KpMotion,
) -> bool {
    // SAFETY: the tests pass a live Probe.
    let probe = unsafe { &*(user_data as *const Probe) };
    probe.calls.fetch_add(1, Ordering::Relaxed);
    false
}

fn with_validator(planner: *const KpPlanner, v: &KpValidator) -> Result<*mut KpPlanner, KpStatus> {
    let mut out: *mut KpPlanner = ptr::null_mut();
    // SAFETY: valid pointers; the probes outlive the planners in every test.
    let s = unsafe { kp_planner_with_validator(planner, v, &mut out) };
    if s == KpStatus::KP_OK {
        assert!(!out.is_null());
        Ok(out)
    } else {
        assert!(out.is_null());
        Err(s)
    }
}

#[test]
fn validator_arguments_are_checked() {
    let planner = disk_planner();
    let probe = Probe::new([0.0; 4]);
    let mut v = kp_validator_default();
    assert!(v.motion_valid.is_none() && v.pose_valid.is_none());
    assert_eq!(
        with_validator(planner, &v),
        Err(KpStatus::KP_ERR_INVALID_ARGUMENT)
    );
    assert_eq!(last_kind(), "no_callback");
    v.user_data = &probe as *const Probe as *mut c_void;
    v.pose_valid = Some(pose_outside_box);
    for bad in [f64::NAN, 0.0, -0.1, f64::INFINITY, 1e-5] {
        v.pose_step_m = bad;
        assert_eq!(
            with_validator(planner, &v),
            Err(KpStatus::KP_ERR_INVALID_ARGUMENT),
            "{bad}"
        );
        assert_eq!(last_kind(), "bad_step");
    }
    v.pose_step_m = 0.05;
    v.pose_step_rad = f64::NAN;
    assert_eq!(
        with_validator(planner, &v),
        Err(KpStatus::KP_ERR_INVALID_ARGUMENT)
    );
    // A motion callback alone ignores the pose steps.
    v.pose_valid = None;
    v.motion_valid = Some(motion_counted);
    let ok = with_validator(planner, &v).expect("a valid validator");
    let mut out: *mut KpPlanner = ptr::null_mut();
    // SAFETY: NULL arguments one at a time; live handles freed once.
    unsafe {
        assert_eq!(
            kp_planner_with_validator(ptr::null(), &v, &mut out),
            KpStatus::KP_ERR_NULL_POINTER
        );
        assert_eq!(
            kp_planner_with_validator(planner, ptr::null(), &mut out),
            KpStatus::KP_ERR_NULL_POINTER
        );
        assert!(out.is_null());
        assert_eq!(
            kp_planner_with_validator(planner, &v, ptr::null_mut()),
            KpStatus::KP_ERR_NULL_POINTER
        );
        kp_planner_free(ok);
        kp_planner_free(planner);
    }
    assert_eq!(probe.calls(), 0, "no callback runs before kp_plan");
}

#[test]
fn the_motion_callback_is_called_and_steers_the_plan() {
    let planner = disk_planner();
    let (start, goal) = (pose(0.5, 2.0, 0.0), pose(3.5, 2.0, 0.0));
    let free = plan_path(planner, start, goal).expect("an unconstrained plan");
    let forbidden = [1.7, 1.7, 2.3, 2.3];
    let probe = Probe::new(forbidden);
    assert!(
        free.iter().any(|s| probe.inside(&s.pose)),
        "the straight plan crosses the box"
    );
    let v = KpValidator {
        motion_valid: Some(motion_counted),
        user_data: &probe as *const Probe as *mut c_void,
        ..kp_validator_default()
    };
    let constrained = with_validator(planner, &v).expect("validator planner");
    let path = plan_path(constrained, start, goal).expect("a plan around the box");
    assert!(probe.calls() > 0);
    assert!(
        !probe.mismatch.load(Ordering::Relaxed),
        "start != motion.start"
    );
    let last = path.last().expect("samples").pose;
    assert!(
        (last.x_m - goal.x_m).hypot(last.y_m - goal.y_m) <= 0.05 + 1e-9,
        "{last:?}"
    );
    // The path samples lie on the accepted motions.
    assert!(
        path.iter().all(|s| !probe.inside(&s.pose)),
        "a pose in the box"
    );
    // The original planner is unchanged: still the straight plan.
    let again = plan_path(planner, start, goal).expect("unconstrained again");
    assert_eq!(again.len(), free.len());
    // SAFETY: live planners, freed once.
    unsafe {
        kp_planner_free(constrained);
        kp_planner_free(planner);
    }
}

#[test]
fn the_pose_callback_keeps_every_sample_out_of_the_box() {
    let planner = disk_planner();
    let (start, goal) = (pose(0.5, 2.0, 0.0), pose(3.5, 2.0, 0.0));
    let probe = Probe::new([1.7, 1.5, 2.3, 2.5]);
    let v = KpValidator {
        pose_valid: Some(pose_outside_box),
        pose_step_m: 0.02,
        pose_step_rad: 0.05,
        user_data: &probe as *const Probe as *mut c_void,
        ..kp_validator_default()
    };
    let constrained = with_validator(planner, &v).expect("validator planner");
    let path = plan_path(constrained, start, goal).expect("a plan around the box");
    assert!(probe.calls() > 0);
    assert!(
        path.iter().all(|s| !probe.inside(&s.pose)),
        "a sample in the box"
    );
    assert!(
        path.iter().any(|s| (s.pose.y_m - 2.0).abs() > 0.4),
        "the plan goes around"
    );
    // A start inside the box is refused before the search, as a state error.
    let calls = probe.calls();
    assert_eq!(
        plan_path(constrained, pose(2.0, 2.0, 0.0), goal),
        Err(KpStatus::KP_ERR_START_INVALID)
    );
    assert_eq!(last_kind(), "start_rejected_by_validator");
    assert_eq!(last_label(), "state_error");
    assert_eq!(probe.calls(), calls + 1, "one call for the start");
    assert_eq!(
        plan_path(constrained, start, pose(2.0, 2.2, 0.0)),
        Err(KpStatus::KP_ERR_GOAL_INVALID)
    );
    assert_eq!(last_kind(), "goal_rejected_by_validator");
    // The world's verdict comes first: a start outside the map is not the callback's.
    assert_eq!(
        plan_path(constrained, pose(-1.0, 2.0, 0.0), goal),
        Err(KpStatus::KP_ERR_START_INVALID)
    );
    assert_eq!(last_kind(), "start_out_of_map");
    // SAFETY: live planners, freed once.
    unsafe {
        kp_planner_free(constrained);
        kp_planner_free(planner);
    }
}

#[test]
fn a_callback_refusing_everything_is_no_path() {
    let planner = disk_planner();
    let probe = Probe::new([0.0; 4]);
    let v = KpValidator {
        motion_valid: Some(motion_never),
        user_data: &probe as *const Probe as *mut c_void,
        ..kp_validator_default()
    };
    let constrained = with_validator(planner, &v).expect("validator planner");
    assert_eq!(
        plan_path(constrained, pose(0.5, 2.0, 0.0), pose(3.5, 2.0, 0.0)),
        Err(KpStatus::KP_ERR_NO_PATH)
    );
    assert_eq!(last_label(), "planning_error");
    assert_eq!(last_kind(), "no_path");
    assert!(probe.calls() > 0);
    // SAFETY: live planners, freed once.
    unsafe {
        kp_planner_free(constrained);
        kp_planner_free(planner);
    }
}

#[test]
fn motions_are_sampled_within_both_steps() {
    let start = Pose2::new(1.0, 2.0, 3.0);
    for p in [
        Primitive::Straight { length_m: -1.03 },
        Primitive::Arc {
            curvature_per_m: 0.8,
            length_m: 2.5,
        },
        Primitive::Arc {
            curvature_per_m: -4.0,
            length_m: -0.3,
        },
        Primitive::Rotate { angle_rad: -2.0 },
        Primitive::Straight { length_m: 0.0 },
    ] {
        let (step_m, step_rad) = (0.05, 0.1);
        let poses = poses_along(&start, &p, step_m, step_rad);
        assert!(poses.len() >= 2, "{p:?}");
        assert_eq!(poses[0], start);
        let end = p.end_pose(&start);
        let last = poses.last().expect("two poses");
        assert!((last.x - end.x).hypot(last.y - end.y) < 1e-9, "{p:?}");
        assert!(
            crate::geom::angle_diff(last.theta, end.theta).abs() < 1e-9,
            "{p:?}"
        );
        for w in poses.windows(2) {
            // Chords are no longer than the travel between samples.
            assert!(
                (w[1].x - w[0].x).hypot(w[1].y - w[0].y) <= step_m + 1e-12,
                "{p:?}"
            );
            assert!((w[1].theta - w[0].theta).abs() <= step_rad + 1e-12, "{p:?}");
        }
    }
}

/// Which threads ran the callback.
struct ThreadProbe {
    threads: std::sync::Mutex<Vec<std::thread::ThreadId>>,
}

unsafe extern "C" fn record_thread(user_data: *mut c_void, _: *const KpPose) -> bool {
    // SAFETY: the test passes a live ThreadProbe.
    let probe = unsafe { &*(user_data as *const ThreadProbe) };
    if let Ok(mut t) = probe.threads.lock() {
        let id = std::thread::current().id();
        if !t.contains(&id) {
            t.push(id);
        }
    }
    true
}

#[test]
fn callbacks_run_on_the_planning_threads_only() {
    struct Shared(*mut KpPlanner);
    // SAFETY: KpPlanner is Sync; the probe below is Sync.
    unsafe impl Sync for Shared {}
    let base = disk_planner();
    let probe = ThreadProbe {
        threads: std::sync::Mutex::new(Vec::new()),
    };
    let v = KpValidator {
        pose_valid: Some(record_thread),
        user_data: &probe as *const ThreadProbe as *mut c_void,
        ..kp_validator_default()
    };
    let shared = Shared(with_validator(base, &v).expect("validator planner"));
    let (start, goal) = (pose(0.5, 1.0, 0.0), pose(3.5, 3.0, 1.0));
    let shared = &shared;
    let (lengths, ids): (Vec<usize>, Vec<std::thread::ThreadId>) = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..2)
            .map(|_| {
                scope.spawn(move || {
                    let path = plan_path(shared.0, start, goal).expect("a plan");
                    (path.len(), std::thread::current().id())
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("no panic"))
            .unzip()
    });
    assert_eq!(lengths[0], lengths[1], "same plan on both threads");
    let seen = probe.threads.lock().expect("not poisoned").clone();
    assert_eq!(seen.len(), 2, "{seen:?}");
    assert!(seen.iter().all(|t| ids.contains(t)), "{seen:?} vs {ids:?}");
    // SAFETY: live planners, freed once.
    unsafe {
        kp_planner_free(shared.0);
        kp_planner_free(base);
    }
}
