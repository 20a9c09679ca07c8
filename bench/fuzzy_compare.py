#!/usr/bin/env python3
"""Side-by-side throughput of it2fuzzy and ferrifuzz 0.2.1 on the same IT2 system and inputs.

Run through fuzzy_compare.sh (it makes the throwaway venv). Builds the Case Study I 5x5 system
of fixtures/fis/case-study-1-5set.toml in ferrifuzz (IT2, min/max, KM, 101 output points),
times it on the same 1000 deterministic inputs as the it2fuzzy `throughput` example, checks
the crisp outputs agree, and prints evaluations/s side by side.
"""
import os
import subprocess
import sys
import time
import tomllib

import ferrifuzz as ff

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIS = os.path.join(ROOT, "fixtures", "fis", "case-study-1-5set.toml")
SECONDS = float(os.environ.get("SECONDS_PER_RUN", "2"))


def word(name):
    return name.replace("-", "_")


def mf(m):
    shape, p, h = m["shape"], m["params"], m.get("height", 1.0)
    if shape == "triangle":
        f = ff.mf.triangle(*p)
    elif shape == "trapezoid":
        f = ff.mf.trapezoid(*p)
    else:
        raise SystemExit(f"shape {shape} not mapped")
    return f, h


def build(spec, points):
    system = ff.FuzzySystem(and_method="min", or_method="max", resolution=points - 1,
                            type="it2", implication="mamdani", type_reduction="km")
    for kind, add in (("inputs", system.add_input), ("outputs", system.add_output)):
        for v in spec[kind]:
            var = ff.Variable(word(v["name"]), *v["domain"])
            for s in v["sets"]:
                up, uh = mf(s["upper"])
                lo, lh = mf(s["lower"])
                assert uh == 1.0
                var[word(s["name"])] = ff.mf.it2(up, lo, lower_height=lh)
            add(var)
    for r in spec["rules"]:
        cond = " AND ".join(f"{word(k)} IS {word(v)}" for k, v in r["if"].items())
        then = " AND ".join(f"{word(k)} IS {word(v)}" for k, v in r["then"].items())
        system += f"IF {cond} THEN {then}"
    return system


def inputs():
    return [(16.0 + 16.0 * ((i * 37) % 1000) / 999.0, 4.0 * ((i * 91) % 1000) / 999.0) for i in range(1000)]


def time_loop(system, xs):
    order = system.input_names()
    assert order == ["distance", "cpa"], order
    n = 0
    start = time.perf_counter()
    while time.perf_counter() - start < SECONDS:
        for d, c in xs:
            system.evaluate([d, c])
        n += len(xs)
    return n / (time.perf_counter() - start)


def time_batch(system, xs):
    cols = {"distance": [x[0] for x in xs] * 20, "cpa": [x[1] for x in xs] * 20}
    n = 0
    start = time.perf_counter()
    while time.perf_counter() - start < SECONDS:
        system.compute_batch(cols)
        n += len(cols["cpa"])
    return n / (time.perf_counter() - start)


def ours(reducer, points):
    exe = os.path.join(ROOT, "target", "release", "examples", "throughput")
    out = subprocess.run([exe, FIS, reducer, str(points), str(SECONDS)], check=True,
                         capture_output=True, text=True).stdout
    fields = dict(line.split(" ", 1) for line in out.strip().splitlines())
    return float(fields["evals_per_s"]), [float(v) for v in fields["first"].split()]


def main():
    with open(FIS, "rb") as f:
        spec = tomllib.load(f)
    xs = inputs()
    print(f"system: {FIS} (2 inputs, 25 rules); {len(xs)} inputs; {SECONDS} s per run; one core")
    print("caveat: 2 shared cores, other sessions may be compiling; figures are noisy\n")
    rows = []
    for points in (101, 1001):
        system = build(spec, points)
        theirs_first = [system.evaluate(list(x))[0] for x in xs[:5]]
        loop = time_loop(system, xs)
        batch = time_batch(system, xs)
        km, km_first = ours("km", points)
        diff = max(abs(a - b) for a, b in zip(theirs_first, km_first))
        rows.append((points, km, loop, batch, diff))
        for reducer in ("ekm", "eiasc"):
            rate, _ = ours(reducer, points)
            print(f"it2fuzzy {reducer:5} N={points:4}: {rate:12,.0f} evals/s")
    rate, _ = ours("exact", 101)
    print(f"it2fuzzy exact (no grid): {rate:12,.0f} evals/s\n")
    print(f"{'N':>5} {'it2fuzzy km':>14} {'ferrifuzz loop':>15} {'ferrifuzz batch':>16} {'ratio':>7} {'max |dy|':>9}")
    for points, km, loop, batch, diff in rows:
        best = max(loop, batch)
        print(f"{points:5} {km:14,.0f} {loop:15,.0f} {batch:16,.0f} {km / best:6.1f}x {diff:9.2e}")
    print("\nferrifuzz loop = system.evaluate([d, c]) per call; batch = compute_batch (RAYON_NUM_THREADS=1)")


if __name__ == "__main__":
    sys.exit(main())
