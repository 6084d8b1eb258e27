"""A test helper: a Python script in a child process, interrupted (SIGINT) once it has started."""

import os
import signal
import subprocess
import sys
import time


def interrupt_once_started(script, started, timeout_s=120):
    """Runs `script` in a child python; sends SIGINT once `started()` is true; returns
    (returncode, stdout, stderr)."""
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             env=dict(os.environ), text=True)
    deadline = time.monotonic() + timeout_s
    while not started():
        assert child.poll() is None, child.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.05)
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=timeout_s)
    return child.returncode, out, err
