"""The per-step cost of a Python model: the default episode (300 s, lockstep, 3000 core steps)
without video, run by `cera run` with the C++ null model and with a trivial Python model
(trivial_model.py, which answers nothing, so both drive the same episode), each N times;
prints each run's wall and CPU time, the medians and the overhead per core step.

    python3 bench/python/model_overhead.py [--cera build/src/experiments/cera] [--runs 3] [--duration 300]
"""

import argparse
import json
import os
import pathlib
import resource
import statistics
import subprocess
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent


def cpu_of_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(cera, model, duration, out):
    cpu = cpu_of_children()
    start = time.monotonic()
    subprocess.run([cera, "run", "--model", model, "--no-video", "--duration", str(duration), "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - start
    metrics = json.loads((out / "metrics.json").read_text())
    return wall, cpu_of_children() - cpu, metrics["counts"]["core_cycles"], metrics["coverage_final"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cera", default=str(HERE.parents[1] / "build/src/experiments/cera"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--duration", type=float, default=300.0)
    args = parser.parse_args()
    models = {"null (C++)": "null", "trivial (Python)": f"python:{HERE / 'trivial_model.py'}:Trivial"}
    print(f"load average before: {os.getloadavg()}")
    results = {name: [] for name in models}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.runs):  # interleaved, so that a change of load hits both
            for name, model in models.items():
                wall, cpu, steps, coverage = run(args.cera, model, args.duration, pathlib.Path(tmp) / f"{i}-{model[:6]}")
                results[name].append((wall, cpu, steps, coverage))
                print(f"{name:18} run {i + 1}: wall {wall:6.2f} s  cpu {cpu:6.2f} s  core steps {steps}  coverage {coverage:.4f}")
    print(f"load average after: {os.getloadavg()}")
    medians = {name: (statistics.median(r[0] for r in rs), statistics.median(r[1] for r in rs)) for name, rs in results.items()}
    steps = results["null (C++)"][0][2]
    print(f"\n| model | wall (median of {args.runs}) | CPU (median) |\n|---|---|---|")
    for name, (wall, cpu) in medians.items():
        print(f"| {name} | {wall:.2f} s | {cpu:.2f} s |")
    (wn, cn), (wp, cp) = medians["null (C++)"], medians["trivial (Python)"]
    print(f"\nper core step ({steps} steps): wall {1e6 * (wp - wn) / steps:+.0f} us, CPU {1e6 * (cp - cn) / steps:+.0f} us")


if __name__ == "__main__":
    main()
