#!/usr/bin/env python3
"""PySPH's `taylor_green` example beside this project's taylor-green case, at the
same nx, on the cell-centred lattice and on the lattice moved by Δx/4.

Installs PySPH 1.0b2 in out/peers/venv (as pysph_dambreak.py does), runs the
example (Re = 100, c0 = 10 U, its own kernel and h) to t = 2 for each PySPH scheme
asked for, and computes the two figures of validation/taylor-green from its
results.npz: the decay-rate error of a least-squares fit of ln E_k(t) against 2b
(and of ln max |u| against b, the figure quoted for PySPH), and PySPH's own L1 velocity error at the last output (mean ||u| − |u_e|| over the
mean |u_e|, this project's `l1_velocity_pysph`). Results: out/peers/taylor_green.json
(and out/peers/taylor_green_nxN.json, kept when another nx runs).

    python3 validation/peers/pysph_taylor_green.py [--nx 50] [--schemes tvf,edac]

The example's post-processing imports matplotlib for its plots after writing
results.npz; without matplotlib in the environment that last step fails and is
ignored. Not part of CI. Standard library only (numpy runs inside the venv).
"""

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import pysph_dambreak as peers  # noqa: E402

HERE = Path(__file__).resolve().parent

READ = r"""
import json, sys
import numpy as np
d = np.load(sys.argv[1])
print(json.dumps({k: d[k].tolist() for k in ("t", "ke", "decay", "l1", "p_l1")}))
"""


def line_slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    return sxy / sxx


def run_case(scheme, nx, moved, tf):
    name = f"tg-{scheme}-nx{nx}-{'moved' if moved else 'centred'}"
    out_dir = peers.OUT / name
    module = ["pysph_tg_moved.py"] if moved else ["-m", "pysph.examples.taylor_green"]
    cmd = [peers.python(), *module, "--nx", str(nx), "--scheme", scheme,
           "--tf", str(tf), "-d", str(out_dir)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    print("+", " ".join(str(c) for c in cmd), flush=True)
    p = subprocess.run(cmd, cwd=HERE, env=env, capture_output=True, text=True)
    npz = out_dir / "results.npz"
    if not npz.exists():
        sys.stderr.write(p.stdout[-2000:] + p.stderr[-4000:])
        raise SystemExit(f"{name}: no results.npz (exit {p.returncode})")
    r = subprocess.run([peers.python(), "-c", READ, str(npz)], check=True,
                       capture_output=True, text=True)
    d = json.loads(r.stdout)
    b = -8.0 * math.pi ** 2 / 100.0
    pts = [(t, math.log(e)) for t, e in zip(d["t"], d["ke"]) if e > 0.0]
    s = line_slope([x for x, _ in pts], [y for _, y in pts])
    vmax = [(t, math.log(v)) for t, v in zip(d["t"], d["decay"]) if v > 0.0]
    sv = line_slope([x for x, _ in vmax], [y for _, y in vmax])
    return {
        "scheme": scheme, "nx": nx, "lattice": "moved by dx/4" if moved else "cell-centred",
        "t_last": d["t"][-1],
        "decay_rate_error": abs(s - 2.0 * b) / abs(2.0 * b),
        # The same from a fit of ln max |u| (the figure the issue quotes for PySPH).
        "decay_rate_error_max_speed": abs(sv - b) / abs(b),
        "l1_velocity_pysph": d["l1"][-1],
        "l1_pressure_pysph": d["p_l1"][-1],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=50)
    ap.add_argument("--schemes", default="tvf,edac")
    ap.add_argument("--tf", type=float, default=2.0)
    a = ap.parse_args()
    peers.OUT.mkdir(parents=True, exist_ok=True)
    peers.install()
    rows = []
    for scheme in a.schemes.split(","):
        for moved in (False, True):
            rows.append(run_case(scheme, a.nx, moved, a.tf))
            r = rows[-1]
            print(f"{r['scheme']:6} nx {r['nx']} {r['lattice']:14} t {r['t_last']:.2f}: "
                  f"decay-rate error {100 * r['decay_rate_error']:.2f} % "
                  f"(max-speed fit {100 * r['decay_rate_error_max_speed']:.2f} %), "
                  f"L1 {100 * r['l1_velocity_pysph']:.2f} %", flush=True)
    # The latest run, and one file per nx that a run at another nx keeps.
    for name in ("taylor_green.json", f"taylor_green_nx{a.nx}.json"):
        (peers.OUT / name).write_text(json.dumps(rows, indent=1))
        print(f"wrote {peers.OUT / name}")


if __name__ == "__main__":
    main()
