"""Every contact of a run through filterpy's UnscentedKalmanFilter, with
MerweScaledSigmaPoints, no process noise and the same prior, readings, R
and turn sign as contact-ekf's UKF (the data a test or `make bench` wrote).

    python3 bench/filterpy_ukf.py DATA.json [--check]

Prints filterpy's time per contact; the last line is the posteriors as JSON."""
import json
import math
import sys
import time

import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

data = json.loads(open(sys.argv[1]).read())
r_peg, l = data["geometry"]
alpha, beta, kappa = data["ukf"]


def hx(x, s):
    F, a, b, g, y, z = x
    t = a + b + g
    c, n = math.cos(t), math.sin(t)
    return np.array([-s * F * c, -F * n, s * F * (c * (l + z) - n * (r_peg - y))])


def run(contact):
    points = MerweScaledSigmaPoints(6, alpha=alpha, beta=beta, kappa=kappa)
    ukf = UnscentedKalmanFilter(dim_x=6, dim_z=3, dt=1.0, fx=lambda x, dt: x, hx=hx, points=points)
    ukf.x = np.array(contact["prior_x"], dtype=float)
    ukf.P = np.array(contact["prior_P"], dtype=float).reshape(6, 6)
    ukf.Q = np.zeros((6, 6))
    ukf.R = np.diag(contact["r"][1:4])
    s = contact["s"]
    for z in np.array(contact["samples"]).reshape(-1, 6):
        ukf.predict()
        ukf.update(z[1:4], s=s)
    return ukf


out = []
for contact in data["contacts"]:
    ukf = run(contact)
    out.append({"x": ukf.x.tolist(), "P": ukf.P.reshape(-1).tolist()})
if "--check" not in sys.argv:
    times = []
    for _ in range(7):
        t = time.perf_counter()
        run(data["contacts"][0])
        times.append((time.perf_counter() - t) * 1e6)
    us = sorted(times)[len(times) // 2]
    print(f"filterpy UnscentedKalmanFilter, one contact of {len(data['contacts'][0]['samples']) // 6} samples: {us:.0f} µs")
    if "wasm_us" in data:
        x, P = np.array(data["wasm"][:6]), np.array(data["wasm"][6:])
        dx = np.linalg.norm(x - ukf.x) / np.linalg.norm(ukf.x) if len(data["contacts"]) == 1 else float("nan")
        dp = np.linalg.norm(P - ukf.P.reshape(-1)) / np.linalg.norm(ukf.P) if len(data["contacts"]) == 1 else float("nan")
        print(f"  contact-ekf's UKF in WebAssembly is {us / data['wasm_us']:.0f}× faster (budget ≥ 50×); "
              f"relative difference x {dx:.1e}, P {dp:.1e} (budget 1e-8)")
print(json.dumps({"contacts": out}))
