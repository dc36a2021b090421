"""Ctrl-C stops a long call within a second: the library runs on a worker thread while the
calling thread checks for signals (KeyboardInterrupt), and the GIL is free meanwhile."""

import signal
import subprocess
import sys
import threading
import time

import moving_mass as mm

LONG_TUNE = """
import sys, moving_mass as mm
s = mm.Scenario.example("table2-unshaped")
print("started", flush=True)
try:
    mm.tune(s, threads=1)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("finished", flush=True)
"""


LONG_SWEEP = """
import sys, numpy as np, moving_mass as mm
s = mm.Scenario.example("table2-unshaped")
print("started", flush=True)
try:
    mm.sweep(s, vary={"profile.decel_time": np.linspace(0, 1.4, 2000)}, threads=1)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("finished", flush=True)
"""


def interrupt_after_start(script):
    """Runs `script`, sends SIGINT 0.5 s after it says "started"; (rest of stdout, seconds from
    the signal to the exit)."""
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(0.5)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        rest = p.communicate(timeout=30)[0]
        elapsed = time.monotonic() - sent
    finally:
        p.kill()
    assert p.returncode == 0
    return rest.strip(), elapsed


def test_ctrl_c_stops_a_tune_within_a_second():
    rest, elapsed = interrupt_after_start(LONG_TUNE)
    assert rest == "interrupted"
    assert elapsed < 1.0, f"took {elapsed:.2f} s to stop"


def test_ctrl_c_stops_a_sweep_within_a_second():
    rest, elapsed = interrupt_after_start(LONG_SWEEP)
    assert rest == "interrupted"
    assert elapsed < 1.0, f"took {elapsed:.2f} s to stop"


def test_simulate_releases_the_gil():
    # While simulate runs in one thread, another thread keeps running Python code.
    s = mm.Scenario.example("midspan-stop")
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    start = time.monotonic()
    mm.simulate(s)
    end = time.monotonic()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # A held GIL would leave the ticker at most one tick while the simulation ran.
    assert len(during) >= 10, (len(during), end - start)
