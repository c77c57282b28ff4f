"""A pool's workers end with their parent, however the parent ends (issue 35).

A Python program that uses rprsym (here `exact_distance` on a new robot, whose surface index is built
on a process pool, and a bare `threads.pool`) is ended by SIGTERM at its default action or by SIGKILL:
no worker may be left, idle or busy.  The parent runs in a session of its own, so that its workers are
found as its children and nothing is sent to them but what the parent's death brings.
"""

import os
import signal
import subprocess
import sys
import time

import pytest

POOL = """
import time
from rprsym.core import threads
with threads.pool(2) as executor:
    futures = [executor.submit(time.sleep, 60) for _ in range(2)]
    print("ready", flush=True)
    time.sleep(60)
"""

DISTANCE = """
import rprsym
robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90))
print("ready", flush=True)
rprsym.exact_distance(robot, (250, 300, 200))
"""


def children(pid):
    """The live (not zombie) processes whose parent is `pid`, from /proc."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = open(f"/proc/{entry}/stat").read()
            except OSError:
                continue
            state, ppid = stat.rsplit(")", 1)[1].split()[:2]
            if int(ppid) == pid and state != "Z":
                found.append(int(entry))
    return found


def alive(pid):
    try:
        state = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def wait_for(condition, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(0.05)
    return condition()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
@pytest.mark.parametrize("script", [POOL, DISTANCE], ids=["pool", "exact_distance"])
def test_a_killed_parent_leaves_no_worker(script, signum):
    parent = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, start_new_session=True)
    workers = []
    try:
        assert parent.stdout.readline() == "ready\n"
        assert wait_for(lambda: len(children(parent.pid)) >= 2, 60), "the pool never started"
        workers = children(parent.pid)
        parent.send_signal(signum)
        parent.wait(10)
        assert wait_for(lambda: not any(alive(w) for w in workers), 5), [w for w in workers if alive(w)]
    finally:
        if parent.poll() is None:
            parent.kill()
        for worker in workers + children(parent.pid):
            if alive(worker):
                os.kill(worker, signal.SIGKILL)
