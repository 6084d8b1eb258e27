"""The per-step cost of a Python model: the default episode (300 s, lockstep, 3000 core steps)
without video, run by `cera run` with the C++ null model and with a trivial Python model
(trivial_model.py, which answers nothing, so both drive the same episode), each N times;
prints each run's wall and CPU time, the medians and the overhead per core step.

    python3 bench/python/model_overhead.py [--cera build/src/experiments/cera] [--runs 3] [--duration 300]
    python3 bench/python/model_overhead.py --instructions

--instructions counts instructions instead (valgrind's callgrind, which the load of a shared
machine does not change): each model's episode of 10 and of 30 simulated seconds, without the
watchdog (valgrind is slow), and the difference per core step between the two models' extra
20 s, which leaves the interpreter's start out. Several minutes.
"""

import argparse
import json
import re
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


MODELS = {"null (C++)": "null", "trivial (Python)": f"python:{HERE / 'trivial_model.py'}:Trivial"}


def instructions(cera, model, duration, out):
    done = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", cera, "run", "--model", model,
                           "--no-video", "--no-report", "--trace", "none", "--set", "run.watchdog_ms=0", "--duration",
                           str(duration), "--out", str(out)], check=True, capture_output=True, text=True)
    return int(re.search(r"Collected : (\d+)", done.stderr).group(1))


def count_instructions(cera):
    with tempfile.TemporaryDirectory() as tmp:
        extra = {}
        for name, model in MODELS.items():
            counts = [instructions(cera, model, d, pathlib.Path(tmp) / f"{d}-{model[:6]}") for d in (10, 30)]
            extra[name] = counts[1] - counts[0]  # 200 core steps more
            print(f"{name:18} instructions: 10 s {counts[0]:,}  30 s {counts[1]:,}  per core step {extra[name] / 200:,.0f}")
    print(f"the Python model's overhead per core step: {(extra['trivial (Python)'] - extra['null (C++)']) / 200:,.0f} instructions")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cera", default=str(HERE.parents[1] / "build/src/experiments/cera"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--duration", type=float, default=300.0)
    parser.add_argument("--instructions", action="store_true", help="count instructions with valgrind instead")
    args = parser.parse_args()
    if args.instructions:
        return count_instructions(args.cera)
    models = MODELS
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
