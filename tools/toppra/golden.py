"""Golden durations for tests/it/profile_toppra.rs, computed with TOPP-RA (toppra 0.6.10).

Usage:  python3 -m venv venv && venv/bin/pip install toppra==0.6.10
        venv/bin/python tools/toppra/golden.py > tests/data/toppra_golden.json

Each case is a robot file of maps/robots and a list of pieces: ["arc", signed_length_m,
kappa_per_m] or ["turn", angle_rad]. The Rust test builds the same path from the same pieces
(poses every 0.1 m / 0.1 rad, resampled by kinoplan to 0.05 m / 0.05 rad) and compares its
unsmoothed profile with these numbers.

The limits are written here from the robot files, independently of the Rust code, as a
1-DOF TOPP-RA problem per stop-to-stop segment (q(s) = s): a varying velocity limit (the
smallest of the speed caps at each grid point, taking the larger |kappa| at a junction) and
an acceleration limit [-decel, accel]. Pieces within one segment must keep one curvature for a
differential drive (a curvature change in motion couples the wheel accelerations, which this
1-DOF form cannot state); a car with a steering-rate limit stops at every curvature change
and steers at standstill for |d delta| / max_steer_rate_radps.
"""

import json
import math
import sys
import tomllib
from pathlib import Path

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

ROOT = Path(__file__).resolve().parents[2]

CASES = {
    "tpcap_car_cusps": ("tpcap-car", [["arc", 6.0, 0.0], ["arc", 4.0, 0.27], ["arc", -3.0, -0.27],
                                       ["arc", -3.0, 0.0], ["arc", 4.0, 0.0]]),
    "compact_car_steer_stops": ("compact-car", [["arc", 6.0, 0.0], ["arc", 4.0, 0.2],
                                                 ["arc", 3.0, 0.0], ["arc", -2.0, 0.0]]),
    "burger_turns": ("turtlebot3-burger", [["arc", 5.0, 0.0], ["turn", 1.2], ["arc", 3.0, 1.0],
                                            ["turn", -math.pi / 2], ["arc", -2.2, 0.0]]),
    "amr_body_limits": ("warehouse-amr", [["arc", 5.0, 0.0], ["turn", math.pi / 2],
                                           ["arc", 4.0, 0.5], ["turn", -1.0], ["arc", -3.0, 0.0]]),
}


class Linear(ta.interpolator.AbstractGeometricPath):
    """q(s) = s on [0, length]."""

    def __init__(self, length):
        self.length = length

    def __call__(self, ss, order=0):
        ss = np.atleast_1d(np.asarray(ss, dtype=float))
        if order == 0:
            return ss.reshape(-1, 1)
        if order == 1:
            return np.ones((len(ss), 1))
        return np.zeros((len(ss), 1))

    @property
    def dof(self):
        return 1

    @property
    def path_interval(self):
        return np.array([0.0, self.length])


def grid_counts(piece):
    """Intervals of kinoplan's grid for one piece (poses every 0.1, resampled to 0.05)."""
    if piece[0] == "arc":
        n1 = max(1, math.ceil(abs(piece[1]) / 0.1))
        step = abs(piece[1]) / n1
        return n1 * max(1, math.ceil(step / 0.05 - 1e-9))
    n1 = max(1, math.ceil(abs(piece[1]) / 0.1))
    step = abs(piece[1]) / n1
    return n1 * max(1, math.ceil(step / 0.05 - 1e-9))


def segments(pieces, robot):
    """Stop-to-stop segments: lists of pieces."""
    car = robot["model"] == "car"
    rate = car and robot["car"].get("max_steer_rate_radps") is not None
    segs = []
    for p in pieces:
        if segs:
            q = segs[-1][-1]
            same_kind = (p[0] == q[0]) and (p[0] == "turn" and np.sign(p[1]) == np.sign(q[1])
                                            or p[0] == "arc" and np.sign(p[1]) == np.sign(q[1]))
            steer_jump = rate and p[0] == "arc" and q[0] == "arc" and p[2] != q[2]
            if same_kind and not steer_jump:
                segs[-1].append(p)
                continue
        segs.append([p])
    return segs


def caps_and_accel(piece, robot):
    """(speed cap, accel lower, accel upper) of a piece, in its own parameter."""
    if robot["model"] == "car":
        c = robot["car"]
        v = c["max_speed_mps"] if piece[1] > 0 else c["max_reverse_speed_mps"]
        k = abs(piece[2])
        if k > 0:
            v = min(v, math.sqrt(c["max_lateral_accel_mps2"] / k))
        return v, -c["max_decel_mps2"], c["max_accel_mps2"]
    d = robot["diff_drive"]
    rim = d["wheel_radius_m"] * d["max_wheel_speed_radps"]
    rim_acc = d["wheel_radius_m"] * d["max_wheel_accel_radps2"]
    half = 0.5 * d["track_width_m"]
    if piece[0] == "turn":
        v = rim
        if "max_yaw_rate_radps" in d:
            v = min(v, d["max_yaw_rate_radps"] * half)
        return v, -rim_acc, rim_acc
    k = abs(piece[2])
    scale = 1.0 + k * half
    v = rim / scale
    key = "max_speed_mps" if piece[1] > 0 else "max_reverse_speed_mps"
    if key in d:
        v = min(v, d[key])
    if k > 0 and "max_yaw_rate_radps" in d:
        v = min(v, d["max_yaw_rate_radps"] / k)
    if k > 0 and "max_lateral_accel_mps2" in d:
        v = min(v, math.sqrt(d["max_lateral_accel_mps2"] / k))
    hi = rim_acc / scale
    lo = -rim_acc / scale
    if "max_accel_mps2" in d:
        hi = min(hi, d["max_accel_mps2"])
    if "max_decel_mps2" in d:
        lo = max(lo, -d["max_decel_mps2"])
    return v, lo, hi


def solve_segment(seg, robot):
    half = 0.5 * robot["diff_drive"]["track_width_m"] if robot["model"] == "diff-drive" else 0.0
    lengths = [abs(p[1]) * (half if p[0] == "turn" else 1.0) for p in seg]
    counts = [grid_counts(p) for p in seg]
    grid = [0.0]
    owner = []  # piece index of each interval
    for k, (length, n) in enumerate(zip(lengths, counts)):
        start = grid[-1]
        for m in range(1, n + 1):
            grid.append(start + length * m / n)
            owner.append(k)
    grid = np.array(grid)
    props = [caps_and_accel(p, robot) for p in seg]
    cap = np.full(len(grid), np.inf)
    for i, k in enumerate(owner):
        cap[i] = min(cap[i], props[k][0])
        cap[i + 1] = min(cap[i + 1], props[k][0])
    lo = min(p[1] for p in props)
    hi = min(p[2] for p in props)
    assert all(p[1] == props[0][1] and p[2] == props[0][2] for p in props), "one accel box per segment"

    def vlim(s):
        i = int(np.argmin(np.abs(grid - s)))
        return np.array([[-cap[i], cap[i]]])

    vel = constraint.JointVelocityConstraintVarying(vlim)
    acc = constraint.JointAccelerationConstraint(np.array([[lo, hi]]),
                                                  constraint.DiscretizationType.Interpolation)
    inst = algo.TOPPRA([vel, acc], Linear(grid[-1]), gridpoints=grid, solver_wrapper="seidel")
    sdd, sd, _ = inst.compute_parameterization(0, 0)
    sd = np.maximum(np.asarray(sd, dtype=float), 0.0)
    dt = 2.0 * np.diff(grid) / (sd[:-1] + sd[1:])
    return float(dt.sum()), len(grid), float(sd.max())


def main():
    out = {"generator": "tools/toppra/golden.py", "toppra": "0.6.10", "solver_wrapper": "seidel",
           "cases": {}}
    for name, (robot_name, pieces) in CASES.items():
        robot = tomllib.loads((ROOT / "maps" / "robots" / f"{robot_name}.toml").read_text())
        segs = segments(pieces, robot)
        total = 0.0
        seg_out = []
        for k, seg in enumerate(segs):
            t, n, vmax = solve_segment(seg, robot)
            seg_out.append({"duration_s": t, "grid_points": n, "max_sdot": vmax})
            total += t
            if k + 1 < len(segs) and robot["model"] == "car" and "max_steer_rate_radps" in robot["car"]:
                L = robot["car"]["wheelbase_m"]
                d0 = math.atan(L * seg[-1][2])
                d1 = math.atan(L * segs[k + 1][0][2])
                total += abs(d1 - d0) / robot["car"]["max_steer_rate_radps"]
        out["cases"][name] = {"robot": robot_name, "pieces": pieces, "duration_s": total,
                              "segments": seg_out}
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
