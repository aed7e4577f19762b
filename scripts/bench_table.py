#!/usr/bin/env python3
"""Markdown tables of the criterion results of tests/benches/dynamics.rs (docs/performance.md).

    cargo bench -p armgen-tests --bench dynamics -- --warm-up-time 1 --measurement-time 3
    python3 scripts/bench_table.py [target/criterion]

Per function: median ns/call of our generated code with the min and max over criterion's samples
(each sample's mean per iteration), the same for the numeric baseline of the same run, their
ratio, and the ratio to the Pinocchio 4.1 figures of DESIGN §7 (not measured in this run), at
the median (the target's measure) and at the fastest sample (less sensitive to other processes
on a shared machine; not the target's measure).
"""
import json
import os
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.environ.get("CARGO_TARGET_DIR", "target"), "criterion")

# DESIGN §7: 2-link / 6-DOF (UR5) / 7-DOF (Panda), ns.
PINOCCHIO = {
    "inverse_dynamics": (195, 600, 680),
    "mass_matrix": (85, 300, 360),
    "coriolis_matrix": (380, 1240, 1490),
    "gravity": (126, 371, 435),
    "regressor": (209, 1195, 1489),
    "regressor_sl": (209, 1195, 1489),
}
BASELINE = {
    "inverse_dynamics": "rnea",
    "mass_matrix": "crba",
    "coriolis_matrix": "coriolis_matrix",
    "gravity": "gravity_torque",
}
ARMS = [("two_link", 0, 10.0), ("puma560", 1, 3.0), ("panda", 2, 3.0)]


def stats(arm, name):
    d = os.path.join(ROOT, arm, name, "new")
    try:
        est = json.load(open(os.path.join(d, "estimates.json")))
        smp = json.load(open(os.path.join(d, "sample.json")))
    except FileNotFoundError:
        return None
    per = [t / i for t, i in zip(smp["times"], smp["iters"])]
    return est["median"]["point_estimate"], min(per), max(per)


def fmt(s):
    med, lo, hi = s
    return f"{med:.1f} ({lo:.1f}–{hi:.1f})"


summary = []
for arm, col, factor in ARMS:
    print(f"### {arm}\n")
    print("| function | ours median (min–max) | numeric baseline median (min–max) | numeric/ours "
          "| Pinocchio | ×Pin. | ×Pin. at min | target ns | holds |")
    print("|---|---|---|---|---|---|---|---|---|")
    for fn, pin in PINOCCHIO.items():
        ours = stats(arm, f"ours_{fn}")
        if ours is None:
            continue
        base_name = BASELINE.get(fn)
        base = stats(arm, f"numeric_{base_name}") if base_name else None
        base_cell = f"{base_name} {fmt(base)}" if base else "—"
        ratio = f"{base[0] / ours[0]:.2f}×" if base else "—"
        p = pin[col]
        xpin = p / ours[0]
        holds = xpin >= factor
        summary.append((arm, fn, xpin, factor))
        print(f"| {fn} | {fmt(ours)} | {base_cell} | {ratio} | {p} | {xpin:.2f}× | "
              f"{p / ours[1]:.2f}× | {p / factor:.1f} | {'**yes**' if holds else 'no'} |")
    print()

held = sum(1 for _, _, x, f in summary if x >= f)
print(f"{held} of {len(summary)} targets hold.\n")
print("| arm / function | ×Pin. | needed | short by |")
print("|---|---|---|---|")
for arm, fn, x, f in sorted(summary, key=lambda r: -(r[3] / r[2])):
    print(f"| {arm} {fn} | {x:.2f}× | {f:.0f}× | {f / x:.2f}× |")
