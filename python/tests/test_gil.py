"""The GIL is released while the library renders: another Python thread runs meanwhile.

Counted, not timed: the switch interval is raised far above any render's length, so a thread that
holds the GIL is never made to hand it over between bytecodes, and the only way the counting
thread can run while `rendering` is set is that the render released the GIL. A render that held
it would leave the count at 0 however long it took."""

import sys
import threading
import time

import pytest

import drlf


def count_while(call, attempts=8):
    """Runs call() `attempts` times at most, until a second thread has run while it ran; returns
    the number of the second thread's loop iterations that saw a call in progress."""
    state = {"rendering": False, "done": False, "hits": 0}

    def counter():
        while not state["done"]:
            if state["rendering"]:
                state["hits"] += 1
            time.sleep(0.0002)  # sleeps without the GIL, so the caller can take it back

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    thread = threading.Thread(target=counter, daemon=True)
    thread.start()  # waits (without the GIL) until the thread runs
    try:
        for _ in range(attempts):
            state["rendering"] = True
            call()
            state["rendering"] = False
            if state["hits"]:
                break
    finally:
        state["rendering"] = False
        state["done"] = True
        thread.join()
        sys.setswitchinterval(old)
    return state["hits"]


@pytest.mark.parametrize("what", ["render", "quilt"])
def test_gil_is_released_while_rendering(sample, what):
    if what == "render":
        def call():
            sample.render(focus_depth=40, aperture="disc", aperture_size=6, size=(640, 480))
    else:
        def call():
            sample.quilt(columns=4, rows=2, width=640, height=480, focus_depth=40)
    assert count_while(call) > 0


def test_a_call_that_holds_the_gil_counts_nothing(sample):
    # The control: a call that keeps the GIL (pure Python spinning, no bytecode boundary ever
    # hands it over under the long switch interval) leaves the count at 0, so the test above
    # can fail.
    def spin():
        x = 0
        for i in range(200000):
            x += i
    assert count_while(spin, attempts=2) == 0
