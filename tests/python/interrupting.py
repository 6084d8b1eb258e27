"""A test helper: an episode run by a child Python, interrupted (SIGINT) once it has started."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time


def interrupt_episode(body, out_dir, timeout_s=120):
    """Runs `body` (statements that run an episode into out_dir, `cera` imported) in a child
    python; sends SIGINT once the episode has started (its scenario.xml is written, before its
    first cycle); checks that the child got KeyboardInterrupt and exited; returns the metrics."""
    script = ("import sys, cera\ntry:\n" + textwrap.indent(textwrap.dedent(body), "    ") +
              "\nexcept KeyboardInterrupt:\n    print('interrupted')\n    sys.exit(0)\nsys.exit(1)\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             env=dict(os.environ), text=True)
    started = pathlib.Path(out_dir) / "scenario.xml"
    deadline = time.monotonic() + timeout_s
    while not started.exists():
        assert child.poll() is None, child.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.05)
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=timeout_s)
    assert child.returncode == 0, err
    assert out == "interrupted\n"
    return json.loads((pathlib.Path(out_dir) / "metrics.json").read_text())
