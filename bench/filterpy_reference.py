"""The same contact through filterpy's ExtendedKalmanFilter, the reference a
researcher would otherwise reach for, on the data `make bench` wrote.

Prints its time per contact, the ratio to contact-ekf in WebAssembly and
natively, and how far the results lie from the model's equations."""
import json
import math
import pathlib
import time

import filterpy
import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

data = json.loads((pathlib.Path(__file__).parent.parent / "target" / "bench" / "contact.json").read_text())
r_peg, l = data["geometry"]
s = data["turn_sign"]
samples = np.array(data["samples"]).reshape(-1, 6, 1)
R = np.diag(data["variances"])


def hx(x, s):
    F, a, b, g, y, z = x[:, 0]
    t = a + b + g
    c, n = math.cos(t), math.sin(t)
    return np.array([[0.0], [-s * F * c], [-F * n], [s * F * (c * (l + z) - n * (r_peg - y))], [0.0], [0.0]])


def jacobian(x, s):
    F, a, b, g, y, z = x[:, 0]
    t = a + b + g
    c, n = math.cos(t), math.sin(t)
    H = np.zeros((6, 6))
    H[1, 0] = -s * c
    H[1, 1:4] = s * F * n
    H[2, 0] = -n
    H[2, 1:4] = -F * c
    H[3, 0] = s * (c * (l + z) - n * (r_peg - y))
    H[3, 1:4] = -s * F * (n * (l + z) + c * (r_peg - y))
    H[3, 4] = s * F * n
    H[3, 5] = s * F * c
    return H


def run():
    ekf = ExtendedKalmanFilter(dim_x=6, dim_z=6)
    ekf.x = np.array(data["prior"][:6]).reshape(6, 1)
    ekf.P = np.array(data["prior"][6:]).reshape(6, 6)
    for z in samples:
        ekf.update(z, jacobian, hx, R=R, args=(s,), hx_args=(s,))
    return ekf


ekf = run()
times = []
for _ in range(15):
    t = time.perf_counter()
    run()
    times.append((time.perf_counter() - t) * 1e6)
us = sorted(times)[len(times) // 2]


def rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


literal = np.array(data["literal"])
wasm = np.array(data["wasm"])
print(f"filterpy {filterpy.__version__} ExtendedKalmanFilter (Joseph form, numpy {np.__version__}), same contact:")
print(f"  filterpy              {us:8.0f} µs")
print(f"  contact-ekf is        {us / data['wasm_us']:8.0f}× faster in WebAssembly (budget ≥ 200×), "
      f"{us / data['native_us']:.0f}× natively")
print(f"  runScenario end to end {us / data['scenario_us']:6.0f}× faster than filterpy (budget ≥ 100×), "
      f"{us / data['scenario_nested_us']:.0f}× with the samples as nested arrays")
print(f"  filterpy vs equations x {rel(ekf.x[:, 0], literal[:6]):.1e}, P {rel(ekf.P, literal[6:].reshape(6, 6)):.1e}")
print(f"  wasm vs filterpy      x {rel(wasm[:6], ekf.x[:, 0]):.1e}, P {rel(wasm[6:].reshape(6, 6), ekf.P):.1e}")
