#!/usr/bin/env python3
"""Side-by-side time to first solution: our RRT, RRT-Connect and PRM against OMPL's.

Runs our side (the `sampling_compare` example of crates/planners, release build), which
writes the problems - occupancy rows, start, goal, RRT range - and our per-seed results to
JSON; then solves the same problems with OMPL 2.0.1 from PyPI: a 2-D real vector space over
the grid's bounds, the validity checker a Python callback over the same occupancy data (a
state is valid when the cell containing it is free), the discrete motion validator at a
0.25 m step, RRT and RRT-Connect with the same range and goal bias, PRM with its default 10
nearest neighbours (ours: `nearest_only`, the same k-nearest strategy). Both sides apply
the same greedy shortcutting (from each kept point, as far along the path as the straight
segment stays valid) and nothing else - no reduceVertices, collapseCloseVertices or B-spline
smoothing (OMPL's PathSimplifier is not called): ours with our exact checker, and OMPL's
paths twice, with OMPL's own motion validator and with our very shortcut code and exact
checker (the `--shortcut` mode of the example), so the lengths compare like for like.
Reported: the median over the seeds of the best of three timings; for the path length
after shortcutting (OMPL's shortcut by our code and checker), the mean with a 95% bootstrap
interval, the median, and the difference of the means (ours - OMPL) with its 95% bootstrap
interval (unpaired: the two sides draw different random streams, so seed i of one has
nothing to do with seed i of the other). The verdict says "shorter"/"longer" only when that
interval excludes 0, else "equal (no detectable difference)"; with 20 seeds the interval is
several metres wide on the two-humped small maps, so use --seeds 200 --repeats 1 for the
length question. "left" is the share of runs whose shortcut path passes left of the straight
start-goal line (the sign of the area between the two): the paths' distributions are
two-humped, one hump per side of an obstacle, and this shows whether a length difference
comes from the side taken or from the length within a side.

Matched settings (both sides): the same occupancy grid, bounds (the grid's), start and goal
(exact goal, no tolerance); RRT and RRT-Connect range 0.2 x the bounds' diagonal (OMPL's
default, set explicitly on both); RRT goal bias 0.05 (OMPL's default); RRT-Connect without
goal bias (OMPL has none); uniform sampling over the bounds; PRM 10 nearest neighbours, no
distance limit; the same greedy shortcut. Not matched: the motion check (OMPL: discrete at
0.25 m; ours: exact cell traversal), and the goal connection rule - OMPL's RRT reaches the
goal only by a goal-biased sample whose nearest node is within range, ours also tries a
straight link to the goal from every new node within range (it stops earlier, which is
most of the RRT speed-up on the small maps; --seeds 200 shows no length bias from it).

PRM roadmap size. OMPL's PRM grows its roadmap in the calling thread while a second thread
checks for a solution and sleeps 1 ms between checks, so its "first" solution comes from a
roadmap well past the first connection of start and goal (tens of nodes on the small maps,
where the first connection needs about 5-30); the shortest roadmap path shortens as the
roadmap grows, so comparing lengths at the first connection would compare roadmaps of
different sizes. Ours therefore stops at the first solution from a roadmap of at least 100
nodes (`PrmParams::min_nodes`, deterministic; on arena2 the first connection needs far more
anyway). The table shows both sides' median roadmap sizes, so the comparison is visible.

OMPL seeds its global generator once per process, so every (map, seed) runs in its own
process (three times, for the best-of-three timing and to see whether it repeats); each
planner solves once unmeasured first, so first-call costs are not counted.

Usage: bench/ompl_compare.sh [--seeds N] [--repeats N] [--jobs N] [--maps name,name] (the wrapper
makes the venv). Lengths: --seeds 200 --repeats 1 --jobs 2 --maps ch2-two-obstacles,... .
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PLANNERS = ["rrt", "rrt-connect", "prm"]


def shortcut(points, visible):
    """The same greedy shortcut as planners::path::shortcut."""
    if not points:
        return []
    out = [points[0]]
    anchor = 0
    while anchor + 1 < len(points):
        reach = anchor + 1
        while reach + 1 < len(points) and visible(points[anchor], points[reach + 1]):
            reach += 1
        out.append(points[reach])
        anchor = reach
    return out


def left_of_line(points):
    """Whether the path passes left of its start-goal line: the sign of the area enclosed by
    the path and the straight line back from its end to its start (shoelace formula)."""
    area = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(points, points[1:] + points[:1]))
    return area > 0


def bootstrap(a, b=None, resamples=2000):
    """95% percentile-bootstrap interval of mean(a) (or of mean(a) - mean(b), resampling the
    two independently); seeded, so the table repeats."""
    rng = random.Random(0)
    stats = []
    for _ in range(resamples):
        m = statistics.fmean(rng.choices(a, k=len(a)))
        if b is not None:
            m -= statistics.fmean(rng.choices(b, k=len(b)))
        stats.append(m)
    stats.sort()
    return stats[int(0.025 * resamples)], stats[int(0.975 * resamples) - 1]


def verdict(lo, hi):
    if hi < 0:
        return "shorter"
    if lo > 0:
        return "longer"
    return "equal"


def length(points):
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def worker(json_path, case_index, seed):
    """Solves one case with every planner for one seed; prints one JSON line."""
    from ompl import base as ob, geometric as og, util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(seed + 1)  # OMPL rejects seed 0
    with open(json_path) as f:
        case = json.load(f)["cases"][case_index]
    w, h = case["width"], case["height"]
    ox, oy = case["origin"]
    res = case["resolution"]
    rows = [r.encode() for r in case["rows"]]
    free = ord("1")

    def valid(s):
        cx = math.floor((s[0] - ox) / res)
        cy = math.floor((s[1] - oy) / res)
        return 0 <= cx < w and 0 <= cy < h and rows[cy][cx] == free

    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, ox)
    bounds.setHigh(0, ox + w * res)
    bounds.setLow(1, oy)
    bounds.setHigh(1, oy + h * res)
    space.setBounds(bounds)
    result = {}
    for name in PLANNERS:
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(valid)
        start = space.allocState()
        start[0], start[1] = case["start"]
        goal = space.allocState()
        goal[0], goal[1] = case["goal"]
        ss.setStartAndGoalStates(start, goal)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(0.25 / space.getMaximumExtent())
        if name == "rrt":
            planner = og.RRT(si)
            planner.setRange(case["range"])
            planner.setGoalBias(0.05)
        elif name == "rrt-connect":
            planner = og.RRTConnect(si)
            planner.setRange(case["range"])
        else:
            planner = og.PRM(si)
        ss.setPlanner(planner)
        ss.setup()
        # One unmeasured solve first, so the timing excludes first-call costs (allocation,
        # binding setup); the measured solve continues the seeded random stream.
        ss.solve(120.0)
        ss.clear()
        t = time.perf_counter()
        status = ss.solve(120.0)
        ms = (time.perf_counter() - t) * 1e3
        if not ss.haveExactSolutionPath():
            result[name] = {"ms": ms, "solved": False}
            continue
        path = ss.getSolutionPath()
        states = [path.getState(i) for i in range(path.getStateCount())]
        points = [(s[0], s[1]) for s in states]
        index = {p: s for p, s in zip(points, states)}
        short = shortcut(points, lambda a, b: si.checkMotion(index[a], index[b]))
        data = ob.PlannerData(si)
        planner.getPlannerData(data)
        result[name] = {
            "nodes": data.numVertices(),
            "ms": ms,
            "solved": True,
            "status": str(status),
            "length": length(points),
            "shortcut": length(short),
            "left": left_of_line(short),
            "path": points,
        }
    print(json.dumps(result), flush=True)
    sys.stdout.flush()
    os._exit(0)  # skip nanobind's leak report at interpreter exit


def run_ours(json_path, seeds):
    cmd = [
        "cargo", "run", "--release", "-q", "-p", "planners", "--example", "sampling_compare",
        "--", json_path, str(seeds),
    ]
    print("ours:", " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, cwd=ROOT, check=True)


def nodes(row):
    if row["ours_nodes"] is None:
        return "-"
    ompl = f"{row['ompl_nodes']:.0f}" if row["ompl_nodes"] is not None else "-"
    return f"{row['ours_nodes']:.0f} / {ompl}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=1, help="OMPL worker processes at once (timings are noisier above 1)")
    ap.add_argument("--maps", default="", help="comma-separated case names (default: all)")
    ap.add_argument("--json", default=os.path.join(HERE, "out", "sampling_compare.json"))
    ap.add_argument("--skip-ours", action="store_true", help="reuse the JSON of an earlier run")
    ap.add_argument("--worker", nargs=2, type=int, metavar=("CASE", "SEED"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.json, *args.worker)
        return
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    if not args.skip_ours:
        run_ours(args.json, args.seeds)
    with open(args.json) as f:
        cases = json.load(f)["cases"]
    wanted = set(filter(None, args.maps.split(",")))
    rows = []
    for ci, case in enumerate(cases):
        if wanted and case["name"] not in wanted:
            continue
        ompl = {p: {"ms": [], "shortcut": [], "paths": [], "nodes": [], "left": [], "repeats": True, "failed": 0} for p in PLANNERS}
        def solve(seed):
            out = subprocess.run(
                [sys.executable, __file__, "--json", args.json, "--worker", str(ci), str(seed)],
                capture_output=True, text=True, check=True,
            ).stdout
            return json.loads(out.strip().splitlines()[-1])

        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            all_runs = list(pool.map(solve, [s for s in range(args.seeds) for _ in range(args.repeats)]))
        for seed in range(args.seeds):
            runs = all_runs[seed * args.repeats:(seed + 1) * args.repeats]
            for p in PLANNERS:
                rs = [r[p] for r in runs]
                if not all(r["solved"] for r in rs):
                    ompl[p]["failed"] += 1
                    continue
                ompl[p]["ms"].append(min(r["ms"] for r in rs))
                ompl[p]["shortcut"].append(rs[0]["shortcut"])
                ompl[p]["paths"].append(rs[0]["path"])
                ompl[p]["nodes"].append(rs[0]["nodes"])
                ompl[p]["left"].append(rs[0]["left"])
                ompl[p]["repeats"] &= all(r["path"] == rs[0]["path"] for r in rs)
            print(f"  {case['name']} seed {seed} done", file=sys.stderr)
        # OMPL's paths shortcut by our code with our exact checker: the same shortcutting.
        paths_json = os.path.join(os.path.dirname(args.json), "ompl_paths.json")
        lengths_json = os.path.join(os.path.dirname(args.json), "ompl_ours_shortcut.json")
        with open(paths_json, "w") as f:
            json.dump({case["name"]: {p: ompl[p]["paths"] for p in PLANNERS}}, f)
        subprocess.run(
            ["cargo", "run", "--release", "-q", "-p", "planners", "--example", "sampling_compare",
             "--", "--shortcut", paths_json, lengths_json],
            cwd=ROOT, check=True,
        )
        with open(lengths_json) as f:
            exact = json.load(f)[case["name"]]
        for p in PLANNERS:
            # The first --seeds of ours (a --skip-ours JSON may hold more).
            ours = {k: v[:args.seeds] if isinstance(v, list) else v for k, v in case["ours"][p].items()}
            o = ompl[p]
            ours_ms = statistics.median(ours["ms"])
            ompl_ms = statistics.median(o["ms"]) if o["ms"] else float("nan")
            mine, theirs = ours["shortcut"], exact[p]
            diff = bootstrap(mine, theirs) if theirs else (float("nan"),) * 2
            rows.append({
                "map": case["name"], "planner": p,
                "ours_ms": ours_ms, "ompl_ms": ompl_ms, "speedup": ompl_ms / ours_ms,
                "ours_mean": statistics.fmean(mine), "ours_ci": bootstrap(mine),
                "ours_len": statistics.median(mine),
                "ompl_mean": statistics.fmean(theirs) if theirs else float("nan"),
                "ompl_ci": bootstrap(theirs) if theirs else (float("nan"),) * 2,
                "ompl_len": statistics.median(o["shortcut"]) if o["shortcut"] else float("nan"),
                "ompl_exact_len": statistics.median(theirs) if theirs else float("nan"),
                "diff": statistics.fmean(mine) - statistics.fmean(theirs) if theirs else float("nan"),
                "diff_ci": diff,
                "ours_left": statistics.fmean(left_of_line([tuple(q) for q in w]) for w in ours["paths"]),
                "ompl_left": statistics.fmean(o["left"]) if o["left"] else float("nan"),
                "ours_repeats": ours["reproducible"], "ompl_repeats": o["repeats"],
                "ompl_failed": o["failed"],
                "ours_nodes": statistics.median(ours["nodes"]) if p == "prm" else None,
                "ompl_nodes": statistics.median(o["nodes"]) if p == "prm" and o["nodes"] else None,
            })
    print()
    print(f"{args.seeds} seeds. Time: median over the seeds of the best of {args.repeats} (ms). Length after the same")
    print("greedy shortcutting (m; OMPL's paths shortcut by our code and exact checker): mean [95% bootstrap")
    print("interval] and median; diff = mean(ours) - mean(OMPL) [95% bootstrap interval]; verdict from that")
    print("interval (equal: it contains 0, no detectable difference). left: share of runs passing left of the start-goal line (ours / OMPL). PRM nodes:")
    print("median roadmap size at the returned solution, start and goal included")
    print("| map | planner | ours ms | OMPL ms | speedup | ours length | OMPL length | diff | verdict | left (ours / OMPL) | PRM nodes (ours / OMPL) | repeats (ours / OMPL) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---|")
    for r in rows:
        failed = f", OMPL failed {r['ompl_failed']}" if r["ompl_failed"] else ""
        print(
            f"| {r['map']} | {r['planner']} | {r['ours_ms']:.3f} | {r['ompl_ms']:.3f} | {r['speedup']:.1f}x "
            f"| {r['ours_mean']:.1f} [{r['ours_ci'][0]:.1f}, {r['ours_ci'][1]:.1f}] med {r['ours_len']:.1f} "
            f"| {r['ompl_mean']:.1f} [{r['ompl_ci'][0]:.1f}, {r['ompl_ci'][1]:.1f}] med {r['ompl_exact_len']:.1f} "
            f"| {r['diff']:+.1f} [{r['diff_ci'][0]:+.1f}, {r['diff_ci'][1]:+.1f}] | {verdict(*r['diff_ci'])} "
            f"| {r['ours_left']:.2f} / {r['ompl_left']:.2f} "
            f"| {nodes(r)} "
            f"| {'yes' if r['ours_repeats'] else 'no'} / "
            f"{'yes' if r['ompl_repeats'] else 'no'}{failed} |"
        )

if __name__ == "__main__":
    main()
