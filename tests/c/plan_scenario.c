/* C test of the kinoplan C API (include/kinoplan.h): plans shipped scenarios, checks planned
 * and bad paths with the feasibility checker, plans around a keep-out box given by a validity
 * callback, checks timed trajectories against actuator limits, and exercises the error paths.
 * Run by tests/c/run.sh; argument 1 is the repository root. Exit 0 = all passed. */
#include "kinoplan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

#define EXPECT(cond, ...)                                                   \
    do {                                                                    \
        if (!(cond)) {                                                      \
            fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                   \
            fprintf(stderr, " (last error: %s)\n", kp_last_error_message());\
            failures++;                                                     \
        }                                                                   \
    } while (0)

static const double PI = 3.14159265358979323846;

static double angle_diff(double a, double b) {
    double d = fmod(a - b, 2.0 * PI);
    if (d > PI) d -= 2.0 * PI;
    if (d <= -PI) d += 2.0 * PI;
    return d;
}

static void path_of(const char *root, const char *rel, char *buf, size_t cap) {
    snprintf(buf, cap, "%s/%s", root, rel);
}

/* Checks a plan's arrays: the path starts at start and ends within tolerance of goal, the
 * trajectory's times increase, and the counts agree with the summary. Returns the cusps. */
static size_t check_plan(const KpPlan *plan, KpPose start, KpPose goal, KpGoalTolerance tol,
                         int expect_rotate_never) {
    KpPlanSummary sum;
    EXPECT(kp_plan_summary(plan, &sum) == KP_OK, "summary");
    /* kp_plan ran the independent check and hands out only a plan that passes it. */
    KpPlanCheck chk;
    EXPECT(kp_plan_check(plan, &chk) == KP_OK, "check numbers");
    EXPECT(chk.checked == 1 && chk.feasible == 1, "checked %u feasible %u", chk.checked, chk.feasible);
    EXPECT(chk.path_violations == 0 && chk.trajectory_violations == 0, "violations %zu / %zu",
           chk.path_violations, chk.trajectory_violations);
    EXPECT(!(chk.min_clearance_m <= 0.0), "min clearance %f m", chk.min_clearance_m);
    size_t n = 0;
    EXPECT(kp_plan_path(plan, NULL, 0, &n) == KP_OK, "length query");
    EXPECT(n == sum.path_len && n >= 2, "path_len %zu vs %zu", n, sum.path_len);
    KpPathSample *path = calloc(n, sizeof *path);
    size_t got = 0;
    EXPECT(kp_plan_path(plan, path, n, &got) == KP_OK && got == n, "copy path");
    EXPECT(fabs(path[0].pose.x_m - start.x_m) < 1e-9 && fabs(path[0].pose.y_m - start.y_m) < 1e-9,
           "path starts at (%f, %f)", path[0].pose.x_m, path[0].pose.y_m);
    KpPose end = path[n - 1].pose;
    double dpos = hypot(end.x_m - goal.x_m, end.y_m - goal.y_m);
    EXPECT(dpos <= tol.position_m + 1e-9, "goal position error %f m", dpos);
    EXPECT(fabs(angle_diff(end.theta_rad, goal.theta_rad)) <= tol.heading_rad + 1e-9,
           "goal heading error %f rad", angle_diff(end.theta_rad, goal.theta_rad));
    size_t reverse = 0;
    for (size_t i = 0; i < n; i++) {
        if (path[i].motion == KP_MOTION_REVERSE) reverse++;
        if (expect_rotate_never) EXPECT(path[i].motion != KP_MOTION_ROTATE, "a car rotates at %zu", i);
        if (i > 0) EXPECT(path[i].s_m >= path[i - 1].s_m, "s_m decreases at %zu", i);
    }
    EXPECT(fabs(path[n - 1].s_m - sum.length_m) < 1e-6, "length %f vs %f", path[n - 1].s_m, sum.length_m);
    if (sum.cusps > 0) EXPECT(reverse > 0, "cusps without reverse samples");

    size_t m = 0;
    EXPECT(kp_plan_trajectory(plan, NULL, 0, &m) == KP_OK && m == sum.trajectory_len, "traj len");
    KpTrajectorySample *traj = calloc(m, sizeof *traj);
    /* A buffer one too small is an error that reports the needed length. */
    got = 0;
    EXPECT(kp_plan_trajectory(plan, traj, m - 1, &got) == KP_ERR_BUFFER_TOO_SMALL && got == m,
           "small buffer gave len %zu", got);
    EXPECT(strcmp(kp_last_error_kind(), "buffer_too_small") == 0, "kind %s", kp_last_error_kind());
    EXPECT(kp_plan_trajectory(plan, traj, m, &got) == KP_OK && got == m, "copy trajectory");
    EXPECT(traj[0].t_s == 0.0 && fabs(traj[0].v_mps) < 1e-9, "starts at rest");
    EXPECT(fabs(traj[m - 1].t_s - sum.duration_s) < 1e-9, "duration %f", sum.duration_s);
    for (size_t i = 1; i < m; i++) EXPECT(traj[i].t_s > traj[i - 1].t_s, "time at %zu", i);

    size_t k = 0;
    EXPECT(kp_plan_motions(plan, NULL, 0, &k) == KP_OK && k == sum.motion_count && k > 0, "motions");
    printf("  %zu path samples, %zu motions, %zu trajectory samples, %.2f m, %.2f s, %zu cusps\n",
           n, k, m, sum.length_m, sum.duration_s, sum.cusps);
    free(path);
    free(traj);
    return sum.cusps;
}


/* Checks `n` poses (times optional) and returns the report's summary; *report_out keeps it. */
static KpReportSummary check(const KpPlanner *planner, const KpPose *poses, const double *t_s,
                             size_t n, const KpCheckRequest *req, KpReport **report_out) {
    KpReportSummary sum;
    memset(&sum, 0, sizeof sum);
    KpReport *report = NULL;
    KpStatus st = kp_check_path(planner, poses, t_s, n, req, &report);
    EXPECT(st == KP_OK && report != NULL, "check status %d", (int)st);
    if (report) EXPECT(kp_report_summary(report, &sum) == KP_OK, "report summary");
    *report_out = report;
    return sum;
}

/* True when the report has a violation of `kind`; *first gets the first one. */
static int has_violation(const KpReport *report, KpViolationKind kind, KpViolation *first) {
    KpReportSummary sum;
    if (kp_report_summary(report, &sum) != KP_OK) return 0;
    for (size_t i = 0; i < sum.violation_count; i++) {
        KpViolation v;
        if (kp_report_violation(report, i, &v) == KP_OK && v.kind == kind) {
            if (first) *first = v;
            return 1;
        }
    }
    return 0;
}

static void test_check(const KpPlanner *planner, const KpPlan *plan, KpPose start, KpPose goal,
                       KpGoalTolerance tol) {
    KpCheckRequest req = {start, goal, tol};
    KpReport *report = NULL;

    /* The planned path, as poses a navigation stack would hand back: feasible. */
    size_t n = 0;
    kp_plan_path(plan, NULL, 0, &n);
    KpPathSample *path = calloc(n, sizeof *path);
    kp_plan_path(plan, path, n, &n);
    KpPose *poses = calloc(n, sizeof *poses);
    for (size_t i = 0; i < n; i++) poses[i] = path[i].pose;
    KpReportSummary sum = check(planner, poses, NULL, n, &req, &report);
    EXPECT(sum.feasible == 1 && sum.violation_count == 0 && sum.poses == n && sum.timed == 0,
           "planned path: feasible %u, %zu violations", sum.feasible, sum.violation_count);
    EXPECT(sum.cusps >= 1 && sum.min_clearance_m > 0.0, "cusps %zu clearance %f", sum.cusps, sum.min_clearance_m);
    kp_report_free(report);

    /* The planned trajectory with its time stamps: feasible, timed. */
    size_t m = 0;
    kp_plan_trajectory(plan, NULL, 0, &m);
    KpTrajectorySample *traj = calloc(m, sizeof *traj);
    kp_plan_trajectory(plan, traj, m, &m);
    KpPose *tposes = calloc(m, sizeof *tposes);
    double *times = calloc(m, sizeof *times);
    for (size_t i = 0; i < m; i++) {
        tposes[i] = traj[i].pose;
        times[i] = traj[i].t_s;
    }
    sum = check(planner, tposes, times, m, &req, &report);
    EXPECT(sum.feasible == 1 && sum.timed == 1, "timed trajectory: %zu violations", sum.violation_count);
    EXPECT(fabs(sum.duration_s - times[m - 1]) < 1e-9, "duration %f", sum.duration_s);
    if (sum.violation_count > 0) {
        KpViolation v;
        kp_report_violation(report, 0, &v);
        fprintf(stderr, "  first violation: %s: %s\n", v.kind_name, v.message);
    }
    kp_report_free(report);

    /* The same trajectory twice as fast: the car would exceed its speed limit. */
    for (size_t i = 0; i < m; i++) times[i] *= 0.5;
    sum = check(planner, tposes, times, m, &req, &report);
    KpViolation v;
    EXPECT(sum.feasible == 0 && has_violation(report, KP_VIOLATION_SPEED_EXCEEDED, &v),
           "twice as fast is infeasible");
    if (sum.feasible == 0 && has_violation(report, KP_VIOLATION_SPEED_EXCEEDED, &v)) {
        EXPECT(strcmp(v.label, "control_error") == 0 && v.value > v.limit, "%s %f %f", v.label, v.value, v.limit);
        EXPECT(strcmp(v.unit, "m/s") == 0, "unit %s", v.unit);
    }
    kp_report_free(report);

    /* A bad path: forward 1 m, then the heading turns on the spot. A car cannot do that. */
    KpPose spin[4] = {{4.0, 8.75, 0.0}, {4.5, 8.75, 0.0}, {5.0, 8.75, 0.0}, {5.0, 8.75, 0.3}};
    sum = check(planner, spin, NULL, 4, NULL, &report);
    EXPECT(sum.feasible == 0, "rotation in place is infeasible for a car");
    EXPECT(has_violation(report, KP_VIOLATION_ROTATION_IN_PLACE_FORBIDDEN, &v), "rotation kind");
    if (has_violation(report, KP_VIOLATION_ROTATION_IN_PLACE_FORBIDDEN, &v)) {
        EXPECT(v.index == 2 && strcmp(v.label, "planning_error") == 0, "index %zu label %s", v.index, v.label);
        EXPECT(strcmp(v.kind_name, "rotation_in_place_forbidden") == 0, "%s", v.kind_name);
        EXPECT(strlen(v.message) > 10, "a message");
    }
    /* The JSON report, through the length-query protocol. */
    size_t len = 0;
    EXPECT(kp_report_json(report, NULL, 0, &len) == KP_OK && len > 1, "json length");
    char *json = malloc(len);
    EXPECT(kp_report_json(report, json, len, &len) == KP_OK && json[len - 1] == '\0', "json");
    EXPECT(strstr(json, "kinoplan/check/v1") && strstr(json, "rotation_in_place_forbidden"), "json content");
    free(json);
    EXPECT(kp_report_violation(report, sum.violation_count, &v) == KP_ERR_INVALID_ARGUMENT, "past the end");
    EXPECT(strcmp(kp_last_error_kind(), "index_out_of_range") == 0, "%s", kp_last_error_kind());
    kp_report_free(report);

    /* Sideways: the position moves across the heading (the nonholonomic constraint). */
    KpPose slide[3] = {{4.0, 8.75, 0.0}, {4.0, 9.25, 0.0}, {4.0, 9.75, 0.0}};
    sum = check(planner, slide, NULL, 3, NULL, &report);
    EXPECT(sum.feasible == 0 && (has_violation(report, KP_VIOLATION_LATERAL_MOTION, NULL) ||
                                 has_violation(report, KP_VIOLATION_POSE_JUMP, NULL)),
           "sideways motion is infeasible");
    kp_report_free(report);

    /* Straight down into the parked car at x = 8.8 (the goal-in-car scenario's bay). */
    KpPose crash[12];
    for (int i = 0; i < 12; i++) crash[i] = (KpPose){8.8, 8.75 - 0.5 * i, -PI / 2};
    sum = check(planner, crash, NULL, 12, NULL, &report);
    EXPECT(sum.feasible == 0 && has_violation(report, KP_VIOLATION_COLLISION, &v), "collision");
    if (has_violation(report, KP_VIOLATION_COLLISION, &v)) EXPECT(v.value < 0.0, "depth %f", v.value);
    EXPECT(sum.min_clearance_m < 0.0, "clearance %f", sum.min_clearance_m);
    kp_report_free(report);

    /* Inputs the check cannot run on. */
    KpPose nan_pose[2] = {{NAN, 0, 0}, {1, 0, 0}};
    EXPECT(kp_check_path(planner, nan_pose, NULL, 2, NULL, &report) == KP_ERR_CHECK && report == NULL, "NaN");
    EXPECT(kp_check_path(planner, NULL, NULL, 2, NULL, &report) == KP_ERR_NULL_POINTER, "NULL poses");
    EXPECT(kp_check_path(planner, spin, NULL, 0, NULL, &report) == KP_ERR_CHECK, "no poses");
    kp_report_free(NULL);

    free(path);
    free(poses);
    free(traj);
    free(tposes);
    free(times);
}

/* A keep-out box for the reference point, as a navigation stack's own map would hold it. */
typedef struct {
    double x0, y0, x1, y1;
    size_t calls; /* kp_plan is called from this thread only: a plain counter is enough */
} KeepOut;

static int in_box(const KeepOut *box, KpPose p) {
    return p.x_m >= box->x0 && p.x_m <= box->x1 && p.y_m >= box->y0 && p.y_m <= box->y1;
}

static bool pose_outside_box(void *user_data, const KpPose *pose) {
    KeepOut *box = user_data;
    box->calls++;
    return !in_box(box, *pose);
}

static bool refuse_everything(void *user_data, const KpPose *start, const KpMotion *motion) {
    (void)start;
    (void)motion;
    ((KeepOut *)user_data)->calls++;
    return false;
}

/* The caller's validity callback steers the plan around a keep-out box that the unconstrained
 * plan drives through; a timed trajectory that drives too fast is a control_error. */
static void test_validator_and_trajectory(const KpPlanner *planner, const KpPlan *plan, KpPose start,
                                          KpPose goal, KpGoalTolerance tol) {
    size_t n = 0;
    kp_plan_path(plan, NULL, 0, &n);
    KpPathSample *free_path = calloc(n, sizeof *free_path);
    kp_plan_path(plan, free_path, n, &n);
    /* A 0.6 m box on the unconstrained path, a quarter of the way along. */
    size_t mid = 0;
    while (mid + 1 < n && free_path[mid].s_m < 0.25 * free_path[n - 1].s_m) mid++;
    KpPose c = free_path[mid].pose;
    KeepOut box = {c.x_m - 0.3, c.y_m - 0.3, c.x_m + 0.3, c.y_m + 0.3, 0};
    EXPECT(in_box(&box, free_path[mid].pose), "the unconstrained plan passes through the box");

    KpValidator v = kp_validator_default();
    v.pose_valid = pose_outside_box;
    v.pose_step_m = 0.05;
    v.pose_step_rad = 0.02;
    v.user_data = &box;
    KpPlanner *keepout = NULL;
    EXPECT(kp_planner_with_validator(planner, &v, &keepout) == KP_OK && keepout != NULL, "validator planner");
    KpPlan *around = NULL;
    KpStatus st = kp_plan(keepout, start, goal, &tol, 0.0, NULL, &around);
    EXPECT(st == KP_OK && around != NULL, "plan around the box: status %d", (int)st);
    EXPECT(box.calls > 0, "the callback was called");
    if (around) {
        check_plan(around, start, goal, tol, 1);
        size_t m = 0;
        kp_plan_path(around, NULL, 0, &m);
        KpPathSample *path = calloc(m, sizeof *path);
        kp_plan_path(around, path, m, &m);
        size_t inside = 0;
        for (size_t i = 0; i < m; i++) inside += (size_t)in_box(&box, path[i].pose);
        EXPECT(inside == 0, "%zu samples in the box", inside);
        int differs = m != n;
        for (size_t i = 0; !differs && i < m; i++)
            differs = fabs(path[i].pose.x_m - free_path[i].pose.x_m) > 1e-9 ||
                      fabs(path[i].pose.y_m - free_path[i].pose.y_m) > 1e-9;
        EXPECT(differs, "the plan changed");
        printf("  keep-out box around (%.2f, %.2f): %zu callback calls\n", c.x_m, c.y_m, box.calls);
        free(path);
    }
    kp_plan_free(around);

    /* A start in the box is refused by the pose callback, as a state error. */
    KpPlan *none = NULL;
    st = kp_plan(keepout, c, goal, &tol, 0.0, NULL, &none);
    EXPECT(st == KP_ERR_START_INVALID && none == NULL, "start in the box: status %d", (int)st);
    EXPECT(strcmp(kp_last_error_kind(), "start_rejected_by_validator") == 0, "%s", kp_last_error_kind());
    EXPECT(strcmp(kp_last_error_label(), "state_error") == 0, "%s", kp_last_error_label());
    kp_planner_free(keepout);

    /* A motion callback that refuses everything: no path, a planning_error. */
    KeepOut count = {0, 0, 0, 0, 0};
    KpValidator never = kp_validator_default();
    never.motion_valid = refuse_everything;
    never.user_data = &count;
    KpPlanner *stuck = NULL;
    EXPECT(kp_planner_with_validator(planner, &never, &stuck) == KP_OK, "refusing planner");
    st = kp_plan(stuck, start, goal, &tol, 0.0, NULL, &none);
    EXPECT(st == KP_ERR_NO_PATH && none == NULL, "refused everywhere: status %d", (int)st);
    EXPECT(strcmp(kp_last_error_label(), "planning_error") == 0, "%s", kp_last_error_label());
    EXPECT(count.calls > 0, "the motion callback was called");
    kp_planner_free(stuck);
    KpValidator empty = kp_validator_default();
    EXPECT(kp_planner_with_validator(planner, &empty, &stuck) == KP_ERR_INVALID_ARGUMENT && stuck == NULL,
           "a validator without callbacks");
    EXPECT(kp_planner_with_validator(planner, NULL, &stuck) == KP_ERR_NULL_POINTER, "NULL validator");

    /* The planned trajectory as another planner would hand it over: (t, x, y, theta). */
    size_t k = 0;
    kp_plan_trajectory(plan, NULL, 0, &k);
    KpTrajectorySample *traj = calloc(k, sizeof *traj);
    kp_plan_trajectory(plan, traj, k, &k);
    KpTimedPose *timed = calloc(k, sizeof *timed);
    for (size_t i = 0; i < k; i++) timed[i] = (KpTimedPose){traj[i].t_s, traj[i].pose};
    KpCheckRequest req = {start, goal, tol};
    KpCheckOptions opt = kp_check_options_default();
    EXPECT(opt.rest_at_ends == 1 && opt.max_step_m == 0.5, "default options");
    KpReport *report = NULL;
    KpReportSummary sum;
    EXPECT(kp_check_trajectory(planner, timed, k, &req, &opt, &report) == KP_OK, "check trajectory");
    kp_report_summary(report, &sum);
    EXPECT(sum.feasible == 1 && sum.timed == 1, "the planned trajectory: %zu violations", sum.violation_count);
    kp_report_free(report);
    /* Three times as fast: beyond the car's speed limit (3 m/s) somewhere. */
    for (size_t i = 0; i < k; i++) timed[i].t_s /= 3.0;
    EXPECT(kp_check_trajectory(planner, timed, k, &req, NULL, &report) == KP_OK, "check fast trajectory");
    KpViolation viol;
    kp_report_summary(report, &sum);
    EXPECT(sum.feasible == 0 && has_violation(report, KP_VIOLATION_SPEED_EXCEEDED, &viol), "too fast");
    if (has_violation(report, KP_VIOLATION_SPEED_EXCEEDED, &viol)) {
        EXPECT(strcmp(viol.label, "control_error") == 0 && viol.value > viol.limit, "%s %f <= %f", viol.label,
               viol.value, viol.limit);
        EXPECT(fabs(viol.limit - 3.0) < 1e-9 || fabs(viol.limit - 1.5) < 1e-9, "limit %f", viol.limit);
    }
    kp_report_free(report);
    timed[1].t_s = NAN;
    EXPECT(kp_check_trajectory(planner, timed, k, NULL, NULL, &report) == KP_ERR_CHECK && report == NULL, "NaN time");
    EXPECT(kp_check_trajectory(planner, NULL, k, NULL, NULL, &report) == KP_ERR_NULL_POINTER, "NULL samples");
    /* Options reach the checker: an out-of-range one is named. */
    opt.max_step_m = -1.0;
    EXPECT(kp_check_path_with_options(planner, &start, NULL, 1, NULL, &opt, &report) == KP_ERR_CHECK, "bad option");
    EXPECT(strstr(kp_last_error_message(), "max_step_m") != NULL, "%s", kp_last_error_message());
    free(timed);
    free(traj);
    free(free_path);
}

static void test_car_scenario(const char *root) {
    char file[4096];
    path_of(root, "maps/scenarios/parking-lot-perpendicular.toml", file, sizeof file);
    KpScenario *scn = NULL;
    EXPECT(kp_scenario_load(file, &scn) == KP_OK && scn != NULL, "load %s", file);
    if (!scn) return;
    KpPose start, goal;
    KpGoalTolerance tol;
    EXPECT(kp_scenario_query(scn, &start, &goal, &tol) == KP_OK, "query");
    KpRobot *robot = NULL;
    EXPECT(kp_scenario_robot(scn, &robot) == KP_OK, "robot");
    KpRobotInfo info;
    EXPECT(kp_robot_info(robot, &info) == KP_OK, "info");
    EXPECT(info.model == 1 && info.allows_reverse == 1 && info.can_rotate_in_place == 0, "car");
    EXPECT(fabs(info.min_turn_radius_m - 2.6 / tan(0.55)) < 1e-9, "R_min %f", info.min_turn_radius_m);
    KpPlanner *planner = NULL;
    EXPECT(kp_planner_from_scenario(scn, &planner) == KP_OK, "planner");
    KpPlan *plan = NULL;
    KpStatus st = kp_plan(planner, start, goal, &tol, 0.0, NULL, &plan);
    EXPECT(st == KP_OK && plan != NULL, "plan status %d", (int)st);
    if (plan) {
        size_t cusps = check_plan(plan, start, goal, tol, 1);
        EXPECT(cusps >= 1, "reversing into the bay needs a cusp, got %zu", cusps);
        /* The steering command stays within the car's limit. */
        size_t m = 0;
        kp_plan_trajectory(plan, NULL, 0, &m);
        KpTrajectorySample *traj = calloc(m, sizeof *traj);
        kp_plan_trajectory(plan, traj, m, &m);
        for (size_t i = 0; i < m; i++) {
            EXPECT(fabs(traj[i].steer_rad) <= 0.55 + 1e-6, "steer %f at %zu", traj[i].steer_rad, i);
            EXPECT(isnan(traj[i].wheel_left_radps), "a car has no wheel speeds");
        }
        free(traj);
        test_check(planner, plan, start, goal, tol);
        test_validator_and_trajectory(planner, plan, start, goal, tol);
    }
    kp_plan_free(plan);

    /* The goal inside a parked car: a state_error, no plan. */
    KpPose bad_goal = {8.8, 1.5, PI / 2};
    plan = NULL;
    st = kp_plan(planner, start, bad_goal, &tol, 0.0, NULL, &plan);
    EXPECT(st == KP_ERR_GOAL_INVALID && plan == NULL, "status %d", (int)st);
    EXPECT(strcmp(kp_last_error_label(), "state_error") == 0, "label %s", kp_last_error_label());
    EXPECT(strcmp(kp_last_error_kind(), "goal_in_collision") == 0, "kind %s", kp_last_error_kind());
    EXPECT(strstr(kp_last_error_message(), "goal pose") != NULL, "message %s", kp_last_error_message());

    /* NaN poses and a NaN timeout are argument errors. */
    KpPose nan_pose = {NAN, 0.0, 0.0};
    EXPECT(kp_plan(planner, nan_pose, goal, &tol, 0.0, NULL, &plan) == KP_ERR_INVALID_ARGUMENT, "NaN");
    EXPECT(kp_plan(planner, start, goal, &tol, NAN, NULL, &plan) == KP_ERR_INVALID_ARGUMENT, "NaN timeout");
    EXPECT(kp_plan(NULL, start, goal, &tol, 0.0, NULL, &plan) == KP_ERR_NULL_POINTER, "NULL planner");
    EXPECT(kp_plan(planner, start, goal, &tol, 0.0, NULL, NULL) == KP_ERR_NULL_POINTER, "NULL out");

    kp_planner_free(planner);
    kp_robot_free(robot);
    kp_scenario_free(scn);
}

static void test_diff_drive_from_files(const char *root) {
    char robot_file[4096], map_file[4096];
    path_of(root, "maps/robots/turtlebot3-burger.toml", robot_file, sizeof robot_file);
    path_of(root, "maps/office-warehouse.yaml", map_file, sizeof map_file);
    KpRobot *robot = NULL;
    KpWorld *world = NULL;
    EXPECT(kp_robot_from_file(robot_file, &robot) == KP_OK, "robot file");
    EXPECT(kp_world_from_ros_yaml(map_file, &world) == KP_OK, "map file");
    KpPlanner *planner = NULL;
    EXPECT(kp_planner_new(robot, world, "time_budget_ms = 30000\nmax_expansions = 400000", &planner) == KP_OK,
           "planner");
    /* The handles were copied into the planner: freeing them now is fine. */
    kp_robot_free(robot);
    kp_world_free(world);
    /* office-turtlebot-room.toml: through a 0.9 m door into the upper-right office. */
    KpPose start = {1.0, 10.0, 0.0}, goal = {10.0, 15.0, PI / 2};
    KpGoalTolerance tol = kp_goal_tolerance_default();
    KpPlan *plan = NULL;
    KpStatus st = kp_plan(planner, start, goal, NULL, 0.0, NULL, &plan);
    EXPECT(st == KP_OK, "plan status %d", (int)st);
    if (plan) check_plan(plan, start, goal, tol, 0);
    kp_plan_free(plan);
    kp_planner_free(planner);

    /* Bad inputs name what is wrong. */
    EXPECT(kp_robot_from_file("/nonexistent/robot.toml", &robot) == KP_ERR_ROBOT && robot == NULL, "io");
    EXPECT(strstr(kp_last_error_message(), "/nonexistent/robot.toml") != NULL, "%s", kp_last_error_message());
    EXPECT(kp_robot_from_toml("name = \"x\"\nmodel = \"boat\"\nfootprint_radius_m = 0.1\n", &robot) == KP_ERR_ROBOT, "bad model");
    EXPECT(strstr(kp_last_error_message(), "boat") != NULL, "%s", kp_last_error_message());
    EXPECT(kp_world_from_ros_yaml(robot_file, &world) == KP_ERR_MAP && world == NULL, "not a map");
    EXPECT(strcmp(kp_last_error_label(), "perception_error") == 0, "%s", kp_last_error_label());
    EXPECT(kp_planner_new(robot, world, NULL, &planner) == KP_ERR_NULL_POINTER, "NULL robot");
}

static void test_occupancy_sizes(void) {
    uint8_t cells[12] = {0};
    KpGridSpec spec = kp_grid_spec_default(4, 4, 0.1, 0.0, 0.0);
    KpWorld *world = NULL;
    EXPECT(kp_world_from_occupancy(cells, sizeof cells, &spec, &world) == KP_ERR_INVALID_ARGUMENT, "4x4 != 12");
    EXPECT(strcmp(kp_last_error_kind(), "bad_size") == 0, "%s", kp_last_error_kind());
    EXPECT(kp_world_from_occupancy(NULL, 0, &spec, &world) == KP_ERR_NULL_POINTER, "NULL data");
    spec = kp_grid_spec_default(4, 3, -0.1, 0.0, 0.0);
    EXPECT(kp_world_from_occupancy(cells, sizeof cells, &spec, &world) == KP_ERR_MAP, "negative resolution");
    spec = kp_grid_spec_default(4, 3, 0.1, 0.0, 0.0);
    spec.origin_yaw_rad = 0.3;
    EXPECT(kp_world_from_occupancy(cells, sizeof cells, &spec, &world) == KP_ERR_INVALID_ARGUMENT, "yaw");
    spec.origin_yaw_rad = 0.0;
    EXPECT(kp_world_from_occupancy(cells, sizeof cells, &spec, &world) == KP_OK && world, "ok");
    kp_world_free(world);
    kp_world_free(NULL);
    KpPose poses[1] = {{0, 0, 0}};
    KpPlan *plan = NULL;
    EXPECT(kp_profile_poses(NULL, poses, 1, &plan) == KP_ERR_NULL_POINTER, "NULL robot");
}

int main(int argc, char **argv) {
    const char *root = argc > 1 ? argv[1] : ".";
    printf("kinoplan %s (C)\n", kp_version());
    EXPECT(strlen(kp_last_error_message()) == 0, "no error yet");
    test_occupancy_sizes();
    test_car_scenario(root);
    test_diff_drive_from_files(root);
    if (failures) {
        fprintf(stderr, "%d C API checks FAILED\n", failures);
        return 1;
    }
    printf("all C API checks passed\n");
    return 0;
}
