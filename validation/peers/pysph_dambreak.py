#!/usr/bin/env python3
"""Side-by-side throughput of PySPH's `dam_break_2d` example and this project on
the same dam break, one thread each.

Installs PySPH 1.0b2 from PyPI into a virtual environment (out/peers/venv; pip
builds its Cython extensions, a few minutes the first time), builds `sph`, then
for each configuration runs both codes from rest for the same number of steps
on the same geometry (column 1 x 2 m, tank 4 x 4 m), the same fluid particle
count and the same kernel support (Wendland C2, h = 1.3 dx), and prints fluid
particle-steps per second and their ratio. Results: out/peers/pysph.json.

    python3 validation/peers/pysph_dambreak.py [--dx 0.02] [--steps 300] [--nnps ll]

PySPH 1.0b2 built against numpy 2.4 and Cython 3.3 (what pip takes today) dies
with a segmentation fault in its default linked-list neighbour search ('ll') at
dx <= 0.015 within the first 100 steps; `--nnps box` runs there, more slowly.

Not part of CI. Standard library only.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "out" / "peers"
VENV = OUT / "venv"
PYSPH = "pysph==1.0b2"
HERE = Path(__file__).resolve().parent

# (label, PySPH options, our scheme file)
CONFIGS = [
    ("WCSPH (artificial viscosity 0.1, XSPH)", [], "wcsph-pysph.ron"),
    ("delta-SPH (delta = 0.1)", ["--delta-sph"], "delta-sph-pysph.ron"),
]


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run(cmd, check=True, text=True, **kw)


def python():
    return VENV / "bin" / "python"


def install():
    if not python().exists():
        run([sys.executable, "-m", "venv", str(VENV)])
    probe = subprocess.run(
        [python(), "-c", "import pysph; print(pysph.__version__)"],
        capture_output=True, text=True)
    if probe.returncode != 0:
        run([python(), "-m", "pip", "install", "--upgrade", "pip"])
        run([python(), "-m", "pip", "install", PYSPH])


def pysph(dx, steps, extra, nnps):
    """Fluid particles, steps and seconds of PySPH's time loop ("Run took")."""
    out_dir = OUT / "pysph-run"
    cmd = [python(), "-m", "pysph.examples.dam_break_2d", "--dx", str(dx),
           "--max-steps", str(steps), "--disable-output", "-d", str(out_dir),
           "--nnps", nnps, *extra]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    # The first run of a configuration compiles its equations; time the second.
    for _ in range(2):
        p = run(cmd, capture_output=True, env=env, cwd=OUT)
    text = p.stdout + p.stderr
    fluid = int(re.search(r"fluid:\s*(\d+)", text).group(1))
    total = int(re.search(r"Total:\s*(\d+)", text).group(1))
    seconds = float(re.search(r"Run took:\s*([0-9.eE+-]+)", text).group(1))
    return {"fluid_particles": fluid, "particles": total, "steps": steps,
            "seconds": seconds,
            "fluid_particle_steps_per_second": fluid * steps / seconds}


def ours(sph, dx, steps, scheme, threads):
    cmd = [sph, "bench", str(HERE / "dambreak-pysph.ron"), "--scheme",
           str(HERE / scheme), "--set", f"dx={dx}", "--threads", str(threads),
           "--warmup", "0", "--steps", str(steps), "--json"]
    p = run(cmd, capture_output=True)
    r = json.loads(p.stdout)[0]["result"]
    fps = r["particle_steps_per_second"] * r["fluid_particles"] / r["particles"]
    return {"fluid_particles": r["fluid_particles"], "particles": r["particles"],
            "steps": r["steps"], "seconds": r["seconds"],
            "mean_list_entries": r["mean_list_entries"],
            "fluid_particle_steps_per_second": fps}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--nnps", default="ll",
                    help="PySPH's neighbour search (ll: its default)")
    ap.add_argument("--repeats", type=int, default=3,
                    help="alternating runs of each code; the best of each is kept")
    a = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    install()
    run(["cargo", "build", "--release", "-p", "sph-cli"], cwd=ROOT)
    sph = str(ROOT / "target" / "release" / "sph")
    rows = []
    for label, extra, scheme in CONFIGS:
        best_p, best_o = None, None
        # Alternate the two codes so that both see the same machine load.
        for _ in range(a.repeats):
            p = pysph(a.dx, a.steps, extra, a.nnps)
            o = ours(sph, a.dx, a.steps, scheme, 1)
            key = "fluid_particle_steps_per_second"
            if best_p is None or p[key] > best_p[key]:
                best_p = p
            if best_o is None or o[key] > best_o[key]:
                best_o = o
        rows.append({"configuration": label, "pysph": best_p, "sph": best_o,
                     "ratio": best_o["fluid_particle_steps_per_second"]
                     / best_p["fluid_particle_steps_per_second"]})
    print()
    print(f"dam break, dx = {a.dx}, {a.steps} steps from rest, 1 thread "
          f"(best of {a.repeats} alternating runs; PySPH nnps {a.nnps})")
    print(f"{'configuration':<40} {'fluid':>7} {'PySPH M/s':>10} "
          f"{'sph M/s':>9} {'ratio':>6}")
    for r in rows:
        print(f"{r['configuration']:<40} {r['sph']['fluid_particles']:>7} "
              f"{r['pysph']['fluid_particle_steps_per_second'] / 1e6:>10.3f} "
              f"{r['sph']['fluid_particle_steps_per_second'] / 1e6:>9.3f} "
              f"{r['ratio']:>6.2f}")
    print("M/s: million fluid particle-steps per second")
    result = {"date": time.strftime("%Y-%m-%d"), "dx": a.dx, "steps": a.steps,
              "pysph_nnps": a.nnps,
              "threads": 1, "pysph_version": PYSPH, "rows": rows}
    (OUT / "pysph.json").write_text(json.dumps(result, indent=2))
    print(f"written {OUT / 'pysph.json'}")


if __name__ == "__main__":
    main()
