"""Real signals at several moments of a long command: one line, the documented exit code, and no process
left behind (the command runs in a process group of its own; the signal goes to the whole group, as
a terminal's Ctrl-C or a service manager's stop does)."""

import os
import signal
import subprocess
import sys
import time

import pytest

# the certified largest cube over the default range: the first ascent, then the surface index built on
# a process pool, then the branch and bound
COMMAND = [sys.executable, "-m", "rprsym", "box", "35", "25", "45", "--optimizer", "global", "--tolerance", "0.2", "--json"]


def group_alive(pgid):
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.slow
@pytest.mark.parametrize("signum, code, line", [(signal.SIGTERM, 143, "rprsym: terminated\n"), (signal.SIGINT, 130, "rprsym: interrupted\n")])
@pytest.mark.parametrize("after", [1.5, 5.0, 9.0])
def test_a_signal_to_the_process_group_ends_everything_with_one_line(signum, code, line, after):
    # as from a terminal: SIGINT at its default action (a shell starts a background job, `cmd &`, with SIGINT
    # ignored, and a program rightly keeps it ignored: a test run launched that way would inherit it)
    proc = subprocess.Popen(COMMAND, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(after)
    if proc.poll() is not None:
        pytest.fail(f"the command ended before the signal: {proc.stderr.read()}")
    os.killpg(proc.pid, signum)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code
    assert err == line
    deadline = time.monotonic() + 10
    while group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not group_alive(proc.pid), "a worker outlived the signal"
