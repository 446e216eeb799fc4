"""Plot a run of `sph run`: its probes against time, and its last snapshot's
fluid particles coloured by pressure, with the points of its line probes.

    python python/examples/plot_run.py out/dambreak-molteni --out dambreak.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import sph_reader  # noqa: E402

FIXED = {"time", "dt", "kinetic_energy", "potential_energy", "mass", "lost_particles", "lost_mass", "lost_energy"}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("folder", help="the output folder of a run")
    p.add_argument("--out", default="run.png", help="PNG to write")
    a = p.parse_args()
    run = sph_reader.read_run(a.folder)
    s = run.series
    probes = [k for k in s if k not in FIXED] or ["kinetic_energy"]
    # One panel per probe (their units differ), the particles on the right.
    fig = plt.figure(figsize=(12, max(4.5, 1.6 * len(probes))))
    grid = fig.add_gridspec(len(probes), 2)
    for k, name in enumerate(probes):
        ax = fig.add_subplot(grid[k, 0])
        ax.plot(s["time"], s[name])
        ax.set_ylabel(name)
        if k == len(probes) - 1:
            ax.set_xlabel("t [s]")
        else:
            ax.tick_params(labelbottom=False)
    last = run.last_snapshot()
    if last is not None:
        right = fig.add_subplot(grid[:, 1])
        fluid = last["kind"] == 0
        sc = right.scatter(last["x"][fluid], last["y"][fluid], c=last["pressure"][fluid], s=2, cmap="viridis")
        fig.colorbar(sc, ax=right, label="p [Pa]")
        right.set_aspect("equal")
        right.set_xlabel("x [m]")
        right.set_ylabel("y [m]")
        right.set_title(f"fluid at t = {last.t:.3f} s")
        for name, line in run.lines.items():
            if line.points is not None and len(line.points):
                right.plot(line.points[:, 0], line.points[:, 1], "r.-", ms=4, label=f"line probe {name}")
        if run.lines:
            right.legend(loc="upper right", fontsize=8)
    scheme = (run.summary or {}).get("scheme", {}).get("name", "")
    fig.suptitle(f"{(run.summary or {}).get('scene', a.folder)} {scheme}")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
