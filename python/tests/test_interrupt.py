"""Ctrl-C stops a long render or depth run between tiles (issue 30: it was honoured only after the
call returned): a child process starts one, gets SIGINT a second later, and must raise
KeyboardInterrupt within seconds, long before the call would have finished, and render again
afterwards."""

import os
import signal
import subprocess
import sys
import time

import pytest

CHILD = r"""
import sys, time
import numpy as np
import drlf
rng = np.random.default_rng(0)
lf = drlf.LightField.from_arrays(rng.random((16, 16, 128, 128, 3), dtype=np.float32))
call = sys.argv[1]
print("ready", flush=True)
t0 = time.monotonic()
try:
    if call == "render":   # minutes uninterrupted on two cores
        lf.render(size=(4096, 4096), aperture="gaussian", aperture_size=14, renderer="raytrace")
    else:
        lf.depth(planes=512, method="wta")
    print("finished", time.monotonic() - t0, flush=True)
except KeyboardInterrupt:
    print("interrupted", time.monotonic() - t0, flush=True)
    # The next call runs to its end: the cancellation is over.
    print("again", lf.render(size=(16, 12), renderer="raytrace").shape, flush=True)
"""


@pytest.mark.parametrize("call", ["render", "depth"])
def test_ctrl_c_interrupts_a_long_call(call):
    env = dict(os.environ)
    p = subprocess.Popen([sys.executable, "-c", CHILD, call], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env, stdin=subprocess.DEVNULL)
    try:
        assert p.stdout.readline().strip() == "ready", p.stderr.read()
        time.sleep(1.5)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
        waited = time.monotonic() - sent
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    lines = out.splitlines()
    assert lines and lines[0].startswith("interrupted"), (out, err[-2000:])
    assert waited < 10, f"the call stopped {waited:.1f} s after SIGINT"
    assert lines[1] == "again (12, 16, 3)", out
