"""A small comparison: the built-in null and frontier models beside the two Python examples, on
random starts in the office, and coverage against time for each model (mean over seeds, with
the range), drawn with matplotlib from cera.load_sweep.

    python3 python/examples/compare.py                      # -> results/compare-examples/coverage_by_model.png
    python3 python/examples/compare.py --seeds 1-2 --duration 20 --out /tmp/cmp

It runs `cera compare` (the program: --cera, $CERA, or build/src/experiments/cera here), which
writes the sweep's folder (summary.csv, aggregate.csv, one folder per episode), then reads it
back with cera.load_sweep and each episode's coverage.csv with cera.load.
"""

import argparse
import os
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")  # no display: the figure goes to a file
import matplotlib.pyplot as plt  # noqa: E402

import cera  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
MODELS = ["null", "frontier", f"python:{HERE / 'wanderlust.py'}:Wanderlust",
          f"python:{HERE / 'map_frontier.py'}:MapFrontier"]


def label(model):
    """null, frontier, wanderlust.Wanderlust, ...: a model's name without its file's folder."""
    if not model.startswith("python:"):
        return model
    file, cls = model[len("python:"):].rsplit(":", 1)
    return f"{pathlib.Path(file).stem}.{cls}"


def program(given):
    for candidate in (given, os.environ.get("CERA"), HERE.parents[1] / "build/src/experiments/cera"):
        if candidate and pathlib.Path(candidate).is_file():
            return str(candidate)
    sys.exit("compare.py: the cera program was not found (build it, or give --cera PATH)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/compare-examples"))
    parser.add_argument("--models", default=",".join(MODELS), help="comma-separated, as cera compare takes them")
    parser.add_argument("--seeds", default="1-3")
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per episode")
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument("--cera", help="the cera program")
    args = parser.parse_args()

    run = subprocess.run([program(args.cera), "compare", "--models", args.models, "--seeds", args.seeds,
                          "--duration", str(args.duration), "--random-start", "--no-video", "--trace", "none",
                          "--out", str(args.out), "-j", str(args.jobs)], stdout=subprocess.DEVNULL)
    if run.returncode not in (0, 3):  # 3: some episode did not complete; it is left out below
        sys.exit(run.returncode)

    sweep = cera.load_sweep(args.out)
    fig, ax = plt.subplots(figsize=(8, 5))
    print(f"{'model':32} {'episodes':>8} {'coverage_final':>15}")
    for model, rows in sweep.summary.groupby("model.name", sort=False):
        done = rows[rows["status"] == "completed"]
        if done.empty:
            print(f"{label(model):32} {0:8d} {'(none completed)':>15}")
            continue
        curves = [cera.load(args.out / episode).coverage.set_index("time_s")["coverage"] for episode in done["episode"]]
        table = curves[0].to_frame("0").join([c.rename(str(i)) for i, c in enumerate(curves[1:], 1)], how="outer")
        table = table.ffill() * 100.0
        line, = ax.plot(table.index, table.mean(axis=1), label=f"{label(model)} (n={len(curves)})")
        ax.fill_between(table.index, table.min(axis=1), table.max(axis=1), color=line.get_color(), alpha=0.15)
        print(f"{label(model):32} {len(done):8d} {done['coverage_final'].mean():15.3f}")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("coverage of the reachable free area (%)")
    ax.set_title(f"coverage against time, mean and range over seeds {args.seeds}")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    figure = args.out / "coverage_by_model.png"
    fig.savefig(figure, dpi=100, bbox_inches="tight")
    print(figure)


if __name__ == "__main__":
    main()
