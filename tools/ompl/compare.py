#!/usr/bin/env python3
"""Compare `kinoplan steer --batch` against OMPL 1.5 (DubinsStateSpace, ReedsSheppStateSpace).

OPTIONAL tool, not part of the test suite. Needs g++ and libompl-dev
(`apt-get install -y libompl-dev`). Usage, from the repository root:

    python3 tools/ompl/compare.py [--seed 7] [--random 10000] [--time]

Builds tools/ompl/ompl_steer.cpp into target/ompl/ompl_steer, builds kinoplan (release),
generates seeded random queries (radius 1.5 m, 20 m square, like benches/curves.rs) plus
random radii and the edge cases of issue 3, runs both, and reports agreement of the lengths
(|a - b| <= 1e-9 max(a, b) + 1e-12 radius) per category. A differing word with equal length
is a tie, not a disagreement. Exit code 1 if any length disagrees.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def build():
    out = os.path.join(ROOT, "target", "ompl")
    os.makedirs(out, exist_ok=True)
    exe = os.path.join(out, "ompl_steer")
    subprocess.run(
        ["g++", "-O2", "-std=c++17", "-I/usr/include/ompl-1.5", "-I/usr/include/eigen3",
         os.path.join(ROOT, "tools", "ompl", "ompl_steer.cpp"), "-lompl", "-o", exe],
        check=True)
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "kinoplan"], cwd=ROOT,
                   check=True)
    return exe, os.path.join(ROOT, "target", "release", "kinoplan")


def queries(seed, n_random):
    rng = random.Random(seed)
    qs = []  # (category, model, r, from, to)
    models = ["dubins", "reeds-shepp"]

    def pose(half):
        return [rng.uniform(-half, half), rng.uniform(-half, half), rng.uniform(-math.pi, math.pi)]

    for m in models:
        for _ in range(n_random):
            qs.append(("random-r1.5-20m", m, 1.5, pose(10.0), pose(10.0)))
        for _ in range(n_random // 5):
            r = math.exp(rng.uniform(math.log(0.1), math.log(10.0)))
            qs.append(("random-radius", m, r, pose(10.0), pose(10.0)))
        for _ in range(200):
            p = pose(10.0)
            qs.append(("start-equals-goal", m, 1.5, p, list(p)))
            q = list(p)
            q[2] = rng.uniform(-math.pi, math.pi)
            qs.append(("same-position-other-heading", m, 1.5, p, q))
            q = [p[0] + 1e-9 * math.cos(p[2]), p[1] + 1e-9 * math.sin(p[2]), p[2]]
            qs.append(("displacement-1e-9-ahead", m, 1.0, p, q))
            q = [p[0] - 1e-9 * math.cos(p[2]), p[1] - 1e-9 * math.sin(p[2]), p[2]]
            qs.append(("displacement-1e-9-behind", m, 1.0, p, q))
            b = rng.uniform(0.5, 2.5) * rng.choice([-1, 1])
            q = [p[0] + 1e-9 * math.cos(p[2] + b), p[1] + 1e-9 * math.sin(p[2] + b),
                 p[2] + rng.uniform(-1e-9, 1e-9)]
            qs.append(("displacement-1e-9-sideways", m, 1.0, p, q))
            q = [rng.uniform(-10, 10), rng.uniform(-10, 10), p[2] + math.pi]
            qs.append(("antipodal-heading", m, 1.5, p, q))
            a = rng.uniform(-math.pi, math.pi)
            r = 1.5
            q = [p[0] + 1e4 * r * math.cos(a), p[1] + 1e4 * r * math.sin(a), rng.uniform(-3, 3)]
            qs.append(("distance-1e4R", m, r, p, q))
        for r in [1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3]:
            for _ in range(50):
                p = [v * r for v in pose(5.0)]
                p[2] /= r
                q = [v * r for v in pose(5.0)]
                q[2] /= r
                qs.append(("radius-%g" % r, m, r, p, q))
        for _ in range(200):
            base = [1e9 * rng.choice([-1, 1]), 1e9 * rng.choice([-1, 1])]
            p = [base[0] + rng.uniform(-10, 10), base[1] + rng.uniform(-10, 10), rng.uniform(-3, 3)]
            q = [base[0] + rng.uniform(-10, 10), base[1] + rng.uniform(-10, 10), rng.uniform(-3, 3)]
            qs.append(("coordinates-1e9", m, 1.5, p, q))
    return qs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--random", type=int, default=10000)
    ap.add_argument("--time", action="store_true", help="also time OMPL's distance()")
    args = ap.parse_args()
    peer, kino = build()
    qs = queries(args.seed, args.random)
    jsonl = "".join(json.dumps({"model": m, "radius_m": r, "from": a, "to": b}) + "\n"
                    for (_, m, r, a, b) in qs)
    txt = "".join("%s %.17g %s %s\n" % (m, r, " ".join("%.17g" % v for v in a),
                                        " ".join("%.17g" % v for v in b))
                  for (_, m, r, a, b) in qs)
    k = subprocess.run([kino, "steer", "--batch", "-"], input=jsonl, capture_output=True,
                       text=True)
    if k.returncode != 0:
        sys.exit("kinoplan failed: " + k.stderr)
    o = subprocess.run([peer], input=txt, capture_output=True, text=True, check=True)
    klines = k.stdout.splitlines()
    olines = o.stdout.splitlines()
    assert len(klines) == len(olines) == len(qs)
    stats = {}
    bad = []
    known_ompl_eps = []
    for (cat, m, r, a, b), kl, ol in zip(qs, klines, olines):
        ka = json.loads(kl)
        ol_len, ol_word = ol.split()
        la, lb = ka["length_m"], float(ol_len)
        ok = abs(la - lb) <= 1e-9 * max(la, lb) + 1e-12 * r
        key = (m, cat)
        if not ok and m == "dubins" and lb < 1e-6 * r:
            # OMPL's dubins() answers a straight line of length d whenever d < DUBINS_EPS
            # (1e-6) and the heading change is below DUBINS_EPS, even when the goal is
            # beside the start; the exact forward-only answer is a loop of about 2 pi R.
            known_ompl_eps.append((cat, la, lb))
            key = (m, cat + " [ompl-eps]")
            ok = None
        s = stats.setdefault(key, [0, 0, 0, 0.0])
        s[0] += 1
        s[1] += bool(ok)
        s[2] += bool(ok) and ka["word"] != ol_word
        if max(la, lb) > 0:
            s[3] = max(s[3], abs(la - lb) / max(la, lb))
        if ok is False:
            bad.append((cat, m, r, a, b, la, ka["word"], lb, ol_word))
    print("%-12s %-28s %7s %7s %6s %s" % ("model", "category", "queries", "agree", "ties", "max rel diff"))
    for (m, cat), (n, ok, ties, mx) in sorted(stats.items()):
        print("%-12s %-28s %7d %7d %6d %.2e" % (m, cat, n, ok, ties, mx))
    tot = sum(s[0] for s in stats.values())
    agree = sum(s[1] for s in stats.values())
    print("total: %d of %d queries agree, %d disagree, %d differ only by OMPL's DUBINS_EPS"
          " shortcut (see [ompl-eps] rows)" % (agree, tot, len(bad), len(known_ompl_eps)))
    for row in bad[:20]:
        print("DISAGREE %s %s r=%g from=%s to=%s kinoplan=%.17g %s ompl=%.17g %s" % row)
    if args.time:
        rnd = [q for q in qs if q[0] == "random-r1.5-20m" and q[1] == "dubins"]
        t = "".join("dubins %.17g %s %s\n" % (r, " ".join("%.17g" % v for v in a),
                                              " ".join("%.17g" % v for v in b))
                    for (_, m, r, a, b) in rnd)
        p = subprocess.run([peer, "--time"], input=t, capture_output=True, text=True, check=True)
        sys.stderr.write(p.stderr)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
