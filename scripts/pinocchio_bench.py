#!/usr/bin/env python3
"""Time Pinocchio (PyPI `pin`, which ships the C++ library) on a bundled URDF, for comparison with
`cargo bench -p armgen-tests --bench dynamics` (docs/performance.md).

    python3 -m venv /tmp/pinvenv && /tmp/pinvenv/bin/pip install pin
    /tmp/pinvenv/bin/python scripts/pinocchio_bench.py [generated/src/panda/arm.urdf]

These are *Python* timings: each includes the Boost.Python/eigenpy call overhead, numpy argument
conversion and the copy of the result into a new numpy array. The `overhead` row (pin.normalize on
q, the cheapest binding that converts a q vector) estimates part of that; subtracting it gives only
a rough upper bound on the C++ time, not the C++ time. The regressor is Pinocchio's full n x 10n
joint-torque regressor. Median and min over 15 repeats of 20000 calls.
"""
import statistics
import sys
import timeit

import numpy as np
import pinocchio as pin

urdf = sys.argv[1] if len(sys.argv) > 1 else "generated/src/panda/arm.urdf"
model = pin.buildModelFromUrdf(urdf)
data = model.createData()
rng = np.random.default_rng(0x5EED)
lo = np.maximum(model.lowerPositionLimit, -np.pi)
hi = np.minimum(model.upperPositionLimit, np.pi)
q = rng.uniform(lo, hi)
v = rng.uniform(-2, 2, model.nv)
a = rng.uniform(-5, 5, model.nv)

rnea, crba = pin.rnea, pin.crba
cor, grav, reg = pin.computeCoriolisMatrix, pin.computeGeneralizedGravity, pin.computeJointTorqueRegressor
cases = {
    "overhead (pin.normalize)": lambda: pin.normalize(model, q),
    "rnea": lambda: rnea(model, data, q, v, a),
    "crba": lambda: crba(model, data, q),
    "coriolis_matrix": lambda: cor(model, data, q, v),
    "gravity": lambda: grav(model, data, q),
    "torque_regressor": lambda: reg(model, data, q, v, a),
}
print(f"pinocchio {pin.__version__}, {urdf}: nq={model.nq}, nv={model.nv}")
print(f"{'function':28s} {'median ns':>10s} {'min ns':>10s}")
for name, f in cases.items():
    f()
    n = 20000
    runs = [t / n * 1e9 for t in timeit.repeat(f, number=n, repeat=15)]
    print(f"{name:28s} {statistics.median(runs):10.0f} {min(runs):10.0f}")
