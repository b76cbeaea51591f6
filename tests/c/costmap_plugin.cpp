// C++ test of the kinoplan C API as a navigation-stack planner plugin would use it: RAII
// handles, a robot from a TOML string, and a world from an in-memory nav_msgs/OccupancyGrid-
// shaped buffer (int8, 0 free, 100 occupied, -1 unknown; row 0 at the bottom), the plugin's own
// keep-out check bridged from a lambda to the validity callback, and a trajectory check.
// Run by tests/c/run.sh. Exit 0 = all passed.
#include "kinoplan.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Deleter {
    void operator()(KpRobot* p) const { kp_robot_free(p); }
    void operator()(KpWorld* p) const { kp_world_free(p); }
    void operator()(KpPlanner* p) const { kp_planner_free(p); }
    void operator()(KpPlan* p) const { kp_plan_free(p); }
};
template <class T>
using Handle = std::unique_ptr<T, Deleter>;

void ok(KpStatus st, const char* what) {
    if (st != KP_OK) {
        throw std::runtime_error(std::string(what) + ": " + kp_last_error_label() + "/" +
                                 kp_last_error_kind() + ": " + kp_last_error_message());
    }
}

template <class T, class F>
std::vector<T> copy_array(F f, const KpPlan* plan) {
    size_t n = 0;
    ok(f(plan, nullptr, 0, &n), "length");
    std::vector<T> v(n);
    ok(f(plan, v.data(), v.size(), &n), "copy");
    return v;
}

const char* kBurger = R"(name = "burger"
model = "diff-drive"
footprint_radius_m = 0.105
[diff_drive]
wheel_radius_m = 0.033
track_width_m = 0.160
max_wheel_speed_radps = 6.6667
max_wheel_accel_radps2 = 20.0
reverse = true
max_speed_mps = 0.22
max_yaw_rate_radps = 2.84
)";

// The pose `at` metres (radians for a rotation) into `m`, in closed form: what a plugin's own
// collision checker needs to sweep a motion over its costmap.
KpPose pose_along(const KpMotion& m, double at) {
    const KpPose& s = m.start;
    switch (m.kind) {
        case KP_PRIMITIVE_ROTATE:
            return KpPose{s.x_m, s.y_m, s.theta_rad + at};
        case KP_PRIMITIVE_ARC: {
            const double half = 0.5 * m.curvature_per_m * at;
            const double sinc = std::fabs(half) < 1e-8 ? 1.0 : std::sin(half) / half;
            return KpPose{s.x_m + at * sinc * std::cos(s.theta_rad + half),
                          s.y_m + at * sinc * std::sin(s.theta_rad + half), s.theta_rad + 2.0 * half};
        }
        case KP_PRIMITIVE_STRAIGHT:
        default:
            return KpPose{s.x_m + at * std::cos(s.theta_rad), s.y_m + at * std::sin(s.theta_rad), s.theta_rad};
    }
}

// Bridges any callable `bool(const KpPose&, const KpMotion&)` to the C callback, as a planner
// plugin would bridge its costmap checker: `f` must outlive the planner made with the result.
// The trampoline is noexcept and turns every exception into "not valid": nothing may unwind
// through the library.
template <class F>
KpValidator motion_validator(F& f) {
    KpValidator v = kp_validator_default();
    v.user_data = &f;
    v.motion_valid = [](void* user_data, const KpPose* start, const KpMotion* motion) noexcept -> bool {
        try {
            return (*static_cast<F*>(user_data))(*start, *motion);
        } catch (...) {
            return false;
        }
    };
    return v;
}

}  // namespace

int main() {
    int failures = 0;
    auto expect = [&](bool c, const std::string& what) {
        if (!c) {
            std::fprintf(stderr, "FAIL: %s\n", what.c_str());
            failures++;
        }
    };
    try {
        // 8 m x 4 m at 0.05 m, origin (-2, -1). A wall at x in [1.9, 2.1] across the whole
        // height except a 0.8 m gap at y in [-0.6, 0.2] (near the BOTTOM: a grid read upside
        // down would put the gap near the top, at y in [1.8, 2.6]). Unknown space (-1) fills the
        // top-right corner.
        const uint32_t w = 160, h = 80;
        const double res = 0.05, ox = -2.0, oy = -1.0;
        std::vector<int8_t> grid(static_cast<size_t>(w) * h, 0);
        for (uint32_t row = 0; row < h; row++) {
            for (uint32_t col = 0; col < w; col++) {
                const double x = ox + (col + 0.5) * res, y = oy + (row + 0.5) * res;
                int8_t& c = grid[static_cast<size_t>(row) * w + col];
                if (x > 1.9 && x < 2.1 && !(y > -0.6 && y < 0.2)) c = 100;
                if (x > 4.5 && y > 2.0) c = -1;
            }
        }
        KpGridSpec spec = kp_grid_spec_default(w, h, res, ox, oy);
        KpWorld* wp = nullptr;
        ok(kp_world_from_occupancy(reinterpret_cast<const uint8_t*>(grid.data()), grid.size(),
                                   &spec, &wp),
           "world");
        Handle<KpWorld> world(wp);
        KpRobot* rp = nullptr;
        ok(kp_robot_from_toml(kBurger, &rp), "robot");
        Handle<KpRobot> robot(rp);
        KpPlanner* pp = nullptr;
        ok(kp_planner_new(robot.get(), world.get(), "time_budget_ms = 20000", &pp), "planner");
        Handle<KpPlanner> planner(pp);

        const KpPose start{0.0, 2.0, 0.0}, goal{4.0, 2.0, 0.0};
        KpPlan* plp = nullptr;
        ok(kp_plan(planner.get(), start, goal, nullptr, 0.0, nullptr, &plp), "plan");
        Handle<KpPlan> plan(plp);
        auto path = copy_array<KpPathSample>(kp_plan_path, plan.get());
        auto traj = copy_array<KpTrajectorySample>(kp_plan_trajectory, plan.get());
        expect(path.size() >= 2, "path samples");
        const KpPose end = path.back().pose;
        expect(std::hypot(end.x_m - goal.x_m, end.y_m - goal.y_m) <= 0.05 + 1e-9, "ends at the goal");
        // The path crosses the wall through the gap at the bottom.
        bool crossed = false;
        for (size_t i = 1; i < path.size(); i++) {
            const KpPose a = path[i - 1].pose, b = path[i].pose;
            if (a.x_m < 2.0 && b.x_m >= 2.0) {
                crossed = true;
                expect(b.y_m > -0.6 + 0.105 - 1e-6 && b.y_m < 0.2 - 0.105 + 1e-6,
                       "crosses x = 2 at y = " + std::to_string(b.y_m) + ", outside the gap");
            }
        }
        expect(crossed, "the path crosses the wall");
        // Wheel commands stay within the wheel limit; a diff-drive has no steering angle.
        for (const auto& s : traj) {
            expect(std::fabs(s.wheel_left_radps) <= 6.6667 * (1 + 1e-6) &&
                       std::fabs(s.wheel_right_radps) <= 6.6667 * (1 + 1e-6),
                   "wheel speed at t = " + std::to_string(s.t_s));
            expect(std::isnan(s.steer_rad), "no steering on a diff-drive");
        }
        std::printf("  %zu path samples, %zu trajectory samples, %.2f s\n", path.size(),
                    traj.size(), traj.back().t_s);

        // A keep-out zone (a Nav2 keepout filter mask) the plugin checks itself, through a
        // lambda: 0.4 m around the unconstrained path, a quarter of the way along it.
        size_t q = 0;
        while (q + 1 < path.size() && path[q].s_m < 0.25 * path.back().s_m) q++;
        const KpPose c = path[q].pose;
        auto in_zone = [c](const KpPose& p) {
            return std::fabs(p.x_m - c.x_m) <= 0.2 && std::fabs(p.y_m - c.y_m) <= 0.2;
        };
        std::atomic<size_t> calls{0};
        auto keepout = [&](const KpPose& start_pose, const KpMotion& m) {
            calls++;
            if (start_pose.x_m != m.start.x_m || start_pose.y_m != m.start.y_m) return false;
            const double extent = m.kind == KP_PRIMITIVE_ROTATE ? 0.0 : m.length_m;
            const int n = std::max(1, static_cast<int>(std::ceil(std::fabs(extent) / 0.01)));
            for (int i = 0; i <= n; i++) {
                if (in_zone(pose_along(m, extent * i / n))) return false;
            }
            return true;
        };
        const KpValidator kv = motion_validator(keepout);
        KpPlanner* kp = nullptr;
        ok(kp_planner_with_validator(planner.get(), &kv, &kp), "keep-out planner");
        Handle<KpPlanner> keepout_planner(kp);
        KpPlan* kplan = nullptr;
        ok(kp_plan(keepout_planner.get(), start, goal, nullptr, 0.0, nullptr, &kplan), "plan around the zone");
        Handle<KpPlan> around(kplan);
        auto around_path = copy_array<KpPathSample>(kp_plan_path, around.get());
        expect(calls.load() > 0, "the lambda was called");
        size_t inside = 0;
        for (const auto& smp : around_path) inside += in_zone(smp.pose) ? 1 : 0;
        expect(inside == 0, std::to_string(inside) + " samples in the keep-out zone");
        expect(in_zone(path[q].pose), "the unconstrained plan crosses the zone");
        const KpPose aend = around_path.back().pose;
        expect(std::hypot(aend.x_m - goal.x_m, aend.y_m - goal.y_m) <= 0.05 + 1e-9, "around: ends at the goal");
        std::printf("  keep-out zone around (%.2f, %.2f): %zu lambda calls, %zu path samples\n", c.x_m, c.y_m,
                    calls.load(), around_path.size());

        // A checker that throws is caught in the trampoline: every motion is invalid, no path.
        auto throwing = [](const KpPose&, const KpMotion&) -> bool { throw std::runtime_error("costmap gone"); };
        const KpValidator tv = motion_validator(throwing);
        KpPlanner* tp = nullptr;
        ok(kp_planner_with_validator(planner.get(), &tv, &tp), "throwing planner");
        Handle<KpPlanner> throwing_planner(tp);
        KpPlan* tplan = nullptr;
        const KpStatus tst = kp_plan(throwing_planner.get(), start, goal, nullptr, 0.0, nullptr, &tplan);
        expect(tst == KP_ERR_NO_PATH && tplan == nullptr, "a throwing checker gives no path, got " + std::to_string(tst));
        expect(std::string(kp_last_error_kind()) == "no_path", std::string("kind ") + kp_last_error_kind());

        // The plugin checks a trajectory from another planner against the robot's limits: the
        // planned one, but twice as fast, breaks the 0.22 m/s speed limit.
        std::vector<KpTimedPose> timed;
        for (const auto& smp : traj) timed.push_back(KpTimedPose{smp.t_s / 2.0, smp.pose});
        KpReport* rp2 = nullptr;
        ok(kp_check_trajectory(planner.get(), timed.data(), timed.size(), nullptr, nullptr, &rp2), "check");
        std::unique_ptr<KpReport, void (*)(KpReport*)> fast_report(rp2, kp_report_free);
        KpReportSummary fsum{};
        ok(kp_report_summary(fast_report.get(), &fsum), "summary");
        bool speeding = false;
        for (size_t i = 0; i < fsum.violation_count; i++) {
            KpViolation viol{};
            ok(kp_report_violation(fast_report.get(), i, &viol), "violation");
            if (viol.kind == KP_VIOLATION_SPEED_EXCEEDED) {
                speeding = true;
                expect(std::string(viol.label) == "control_error" && std::fabs(viol.limit - 0.22) < 1e-9,
                       std::string("speed violation ") + viol.label + " limit " + std::to_string(viol.limit));
            }
        }
        expect(fsum.feasible == 0 && speeding, "twice as fast exceeds the speed limit");

        // A goal in the unknown corner is refused as a state error.
        KpPlan* none = nullptr;
        const KpStatus st = kp_plan(planner.get(), start, KpPose{5.5, 2.5, 0.0}, nullptr, 0.0, nullptr, &none);
        expect(st == KP_ERR_GOAL_INVALID && none == nullptr, "goal in unknown space refused");
        expect(std::string(kp_last_error_kind()) == "goal_in_unknown_space",
               std::string("kind ") + kp_last_error_kind());

        // The plan as nav_msgs/Path JSON, for the plugin to publish.
        size_t jlen = 0;
        ok(kp_plan_nav_path_json(plan.get(), "map", 1, 100.0, nullptr, 0, &jlen), "json length");
        std::string json(jlen, '\0');
        ok(kp_plan_nav_path_json(plan.get(), "map", 1, 100.0, json.data(), json.size(), &jlen),
           "json");
        json.resize(jlen - 1);
        expect(json.rfind("{\"header\":{\"stamp\":{\"sec\":100,\"nanosec\":0},\"frame_id\":\"map\"}", 0) == 0,
               "nav_msgs/Path header: " + json.substr(0, 80));
        expect(json.find("\"orientation\":{\"x\":0.0,\"y\":0.0,\"z\":") != std::string::npos,
               "orientation quaternions");
        expect(kp_plan_nav_path_json(plan.get(), "map", 0, 0.0, json.data(), 8, &jlen) ==
                   KP_ERR_BUFFER_TOO_SMALL,
               "a small buffer is an error");

        // The footprint parameter of a Nav2 costmap replaces the robot file's disk.
        KpRobot* sq = nullptr;
        ok(kp_robot_with_nav2_footprint(robot.get(), "[[0.12, 0.1], [0.12, -0.1], [-0.08, -0.1], [-0.08, 0.1]]", &sq),
           "nav2 footprint");
        Handle<KpRobot> square(sq);
        KpRobotInfo info{};
        ok(kp_robot_info(square.get(), &info), "info");
        expect(std::fabs(info.max_radius_m - std::hypot(0.12, 0.1)) < 1e-12, "footprint radius");
        KpRobot* bad_fp = nullptr;
        expect(kp_robot_with_nav2_footprint(robot.get(), "[[0.1, 0.1], [0.1]]", &bad_fp) == KP_ERR_ROBOT &&
                   bad_fp == nullptr,
               "a malformed footprint string is refused");
        expect(std::string(kp_last_error_message()).find("point 1 has 1 coordinates") != std::string::npos,
               std::string("message ") + kp_last_error_message());

        // A raised cancellation flag stops the search (a navigation stack's cancel checker).
        KpCancel* cp = nullptr;
        ok(kp_cancel_new(&cp), "cancel flag");
        std::unique_ptr<KpCancel, void (*)(KpCancel*)> cancel(cp, kp_cancel_free);
        ok(kp_cancel_request(cancel.get()), "cancel");
        KpPlan* cancelled = nullptr;
        const KpStatus cst =
            kp_plan(planner.get(), start, goal, nullptr, 0.0, cancel.get(), &cancelled);
        expect(cst == KP_ERR_CANCELLED && cancelled == nullptr,
               "a cancelled search returns KP_ERR_CANCELLED, got " + std::to_string(cst));
        expect(std::string(kp_last_error_label()) == "planning_error", kp_last_error_label());
        ok(kp_cancel_reset(cancel.get()), "reset");
        ok(kp_plan(planner.get(), start, goal, nullptr, 0.0, cancel.get(), &cancelled), "replan");
        kp_plan_free(cancelled);

        // A bad planner setting names itself.
        KpPlanner* bad = nullptr;
        expect(kp_planner_new(robot.get(), world.get(), "heuristic_weight = 0.5", &bad) == KP_ERR_CONFIG &&
                   bad == nullptr,
               "bad setting refused");
        expect(std::string(kp_last_error_message()).find("heuristic_weight") != std::string::npos,
               std::string("message ") + kp_last_error_message());

        // Costmap updates, as a navigation stack pushes them: close the bottom gap (columns
        // 78-81, rows 8-23), then open one at the top (rows 52-67, y in [1.6, 2.4]).
        const std::vector<uint8_t> lethal(4 * 16, 100), clear(4 * 16, 0);
        KpMapUpdate upd{};
        ok(kp_planner_update_cells(planner.get(), 78, 8, 4, 16, lethal.data(), lethal.size(), &spec, &upd),
           "close the gap");
        expect(upd.cells_changed == 64, "64 cells changed, got " + std::to_string(upd.cells_changed));
        KpPlan* walled = nullptr;
        const KpStatus wst = kp_plan(planner.get(), start, goal, nullptr, 0.0, nullptr, &walled);
        expect(wst == KP_ERR_NO_PATH && walled == nullptr,
               "no way through a closed wall, got " + std::to_string(wst));
        expect(std::string(kp_last_error_kind()) == "goal_unreachable", kp_last_error_kind());
        ok(kp_planner_update_cells(planner.get(), 78, 52, 4, 16, clear.data(), clear.size(), &spec, nullptr),
           "open a gap at the top");
        KpPlan* top = nullptr;
        ok(kp_plan(planner.get(), start, goal, nullptr, 0.0, nullptr, &top), "plan through the new gap");
        Handle<KpPlan> top_plan(top);
        auto top_path = copy_array<KpPathSample>(kp_plan_path, top_plan.get());
        bool crossed_top = false;
        for (size_t i = 1; i < top_path.size(); i++) {
            const KpPose a = top_path[i - 1].pose, b = top_path[i].pose;
            if (a.x_m < 2.0 && b.x_m >= 2.0) {
                crossed_top = true;
                expect(b.y_m > 1.6 + 0.105 - 1e-6 && b.y_m < 2.4 - 0.105 + 1e-6,
                       "crosses x = 2 at y = " + std::to_string(b.y_m) + ", outside the new gap");
            }
        }
        expect(crossed_top, "the replanned path crosses the wall");
        const std::vector<uint8_t> short_buf(3, 0);
        expect(kp_planner_update_cells(planner.get(), 0, 0, 2, 2, short_buf.data(), short_buf.size(), &spec,
                                       nullptr) == KP_ERR_INVALID_ARGUMENT,
               "a short update buffer is refused");
        std::printf("  costmap updates: gap closed (goal unreachable), new gap used: %zu samples\n",
                    top_path.size());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "FAIL: %s\n", e.what());
        return 1;
    }
    if (failures) {
        std::fprintf(stderr, "%d C++ API checks FAILED\n", failures);
        return 1;
    }
    std::printf("all C++ API checks passed\n");
    return 0;
}
