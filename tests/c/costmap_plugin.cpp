// C++ test of the kinoplan C API as a navigation-stack planner plugin would use it: RAII
// handles, a robot from a TOML string, and a world from an in-memory nav_msgs/OccupancyGrid-
// shaped buffer (int8, 0 free, 100 occupied, -1 unknown; row 0 at the bottom).
// Run by tests/c/run.sh. Exit 0 = all passed.
#include "kinoplan.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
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
