"""Real signals at several moments of a long command: one line, the documented exit code, and no process
left behind (the command runs in a process group of its own; the signal goes to the whole group, as
a terminal's Ctrl-C or a service manager's stop does)."""

import ast
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from rprsym.cli import main as cli_main
from rprsym.core import interrupts

# the certified largest cube over the default range: the first ascent, then the surface index built on
# a process pool, then the branch and bound
COMMAND = [sys.executable, "-m", "rprsym", "box", "35", "25", "45", "--optimizer", "global", "--tolerance", "0.2", "--json"]


def group_alive(pgid):
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.fixture(scope="module")
def command_seconds():
    """The command's time uninterrupted on this machine: the signals go at fractions of it, so that each
    lands in the same phase on a faster or a slower machine (13.6 s on the 2-core development machine)."""
    start = time.monotonic()
    subprocess.run(COMMAND, capture_output=True, check=True)
    return time.monotonic() - start


STOPS = {signal.SIGTERM: (signal.SIGTERM, 143, "rprsym: terminated\n"), signal.SIGINT: (signal.SIGINT, 130, "rprsym: interrupted\n")}
CI_PAIRS = {(signal.SIGTERM, 0.1), (signal.SIGINT, 0.35), (signal.SIGTERM, 0.65)}


@pytest.mark.slow
@pytest.mark.parametrize("signum, code, line, fraction", [
    # each moment of the command with one signal in CI; every pair with `pytest -m full`
    (*STOPS[signum], fraction) if (signum, fraction) in CI_PAIRS else pytest.param(*STOPS[signum], fraction, marks=pytest.mark.full)
    for signum in STOPS for fraction in (0.1, 0.35, 0.65)])
def test_a_signal_to_the_process_group_ends_everything_with_one_line(signum, code, line, fraction, command_seconds):
    # as from a terminal: SIGINT at its default action (a shell starts a background job, `cmd &`, with SIGINT
    # ignored, and a program rightly keeps it ignored: a test run launched that way would inherit it)
    proc = subprocess.Popen(COMMAND, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(fraction * command_seconds)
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


# a pool's workers, as seen from a fork hook (which runs in the child before any of its Python code) and
# from a task (after the initializer): prints the blocked signals at fork, then the blocked signals and
# the dispositions of SIGINT and SIGTERM in the task
POOL_SIGNALS = """
import os, signal
from rprsym.core import threads

def blocked():
    return sorted(int(s) for s in signal.pthread_sigmask(signal.SIG_BLOCK, []))

os.register_at_fork(after_in_child=lambda: os.environ.__setitem__("AT_FORK", repr(blocked())))

def seen():
    return os.environ["AT_FORK"], blocked(), int(signal.getsignal(signal.SIGINT)), int(signal.getsignal(signal.SIGTERM))

with threads.pool(2) as pool:
    print([pool.submit(seen).result() for _ in range(4)])
"""


def test_a_pool_forks_its_workers_with_the_stop_signals_blocked_until_its_initializer_ran():
    # forked with a stop signal deliverable, a worker would run the parent's KeyboardInterrupt handler
    # until its initializer replaced it: a Ctrl-C in that window printed the worker's traceback
    out = subprocess.run([sys.executable, "-c", POOL_SIGNALS], capture_output=True, text=True, check=True).stdout
    for at_fork, blocked, sigint, sigterm in ast.literal_eval(out):
        assert at_fork == repr(sorted([int(signal.SIGINT), int(signal.SIGTERM)]))
        assert blocked == []
        assert sigint == signal.SIG_IGN and sigterm == signal.SIG_DFL


# pools made one after another until a Ctrl-C.  The parent only notes the Ctrl-C and ends the loop (an
# exception would test CPython instead: one raised in a weakref callback is printed and dropped), while a
# process forked with this handler raises KeyboardInterrupt, as a worker of a Ctrl-C'd rprsym would.
POOL_LOOP = """
import os, signal, sys, time
from rprsym.core import threads
PARENT, stop = os.getpid(), []

def ctrl_c(signum, frame):
    if os.getpid() != PARENT:
        raise KeyboardInterrupt
    stop.append(signum)

signal.signal(signal.SIGINT, ctrl_c)
print("ready", flush=True)
while not stop:
    with threads.pool(2) as pool:
        pool.submit(time.sleep, 0.001).result()
"""


@pytest.mark.slow
@pytest.mark.parametrize("after", [0.1 + 0.05 * i for i in range(12)])
def test_a_ctrl_c_while_pools_fork_their_workers_prints_nothing_from_a_worker(after):
    # most of this loop's time is forking: before the workers were forked with the signals blocked, 14 of
    # 40 such interrupts printed a worker's traceback
    proc = subprocess.Popen([sys.executable, "-c", POOL_LOOP], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    assert proc.stdout.readline() == "ready\n"
    time.sleep(after)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert (proc.returncode, err) == (0, "")


# a Ctrl-C raised in the parent while the pool forks its second worker (from a fork hook, so at a known
# moment): it must reach the caller, with every worker stopped
INTERRUPTED_LAUNCH = """
import os, signal, sys
from rprsym.core import threads
forks = []

def second_fork():
    forks.append(1)
    if len(forks) == 2:
        signal.raise_signal(signal.SIGINT)

os.register_at_fork(before=second_fork)
try:
    with threads.pool(2) as pool:
        pass
except KeyboardInterrupt:
    print("interrupted")
    sys.stdout.flush()
    os._exit(130)
"""

# a Ctrl-C while the pool waits for its workers at the end of the block, then the exit that rprsym's CLI
# makes after an interrupt (os._exit): the worker must not be left waiting for a task that never comes
INTERRUPTED_SHUTDOWN = """
import os, signal, sys, time
from rprsym.core import threads

def interrupt_the_parent():
    os.kill(os.getppid(), signal.SIGINT)
    time.sleep(0.5)

try:
    with threads.pool(1) as pool:
        pool.submit(interrupt_the_parent)
except KeyboardInterrupt:
    print("interrupted")
    sys.stdout.flush()
    os._exit(130)
"""


@pytest.mark.parametrize("script", [INTERRUPTED_LAUNCH, INTERRUPTED_SHUTDOWN], ids=["launch", "shutdown"])
def test_a_ctrl_c_while_a_pool_starts_or_ends_reaches_the_caller_and_stops_every_worker(script):
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    out, err = proc.communicate(timeout=60)
    assert (proc.returncode, out, err) == (130, "interrupted\n", "")
    deadline = time.monotonic() + 5
    while group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not group_alive(proc.pid), "a worker outlived the interrupt"


def import_interrupted_by(signum, events):
    """An import_module that receives `signum` half-way, then returns a module whose command notes that it ran."""
    def import_module(name):
        signal.raise_signal(signum)
        events.append("imported")
        return AnyCommand(events)
    return import_module


class AnyCommand:
    """A command module whose every command notes that it ran."""

    def __init__(self, events):
        self.events = events

    def __getattr__(self, name):
        return lambda args: self.events.append("ran") or 0


@pytest.mark.parametrize("signum, code, line", [(signal.SIGINT, 130, "rprsym: interrupted\n"),
                                                 (signal.SIGTERM, 143, "rprsym: terminated\n")])
def test_a_signal_during_the_commands_import_interrupts_it_once_the_import_ends(monkeypatch, capsys, signum, code, line):
    # raised inside an import, the interrupt could be lost: scipy's HiGHS turns it into an ImportError, which a
    # library's optional-import fallback may swallow
    events = []
    monkeypatch.setattr(cli_main.importlib, "import_module", import_interrupted_by(signum, events))
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        assert cli_main.main(["dk", "20", "20", "20"]) == code
    finally:
        signal.signal(signal.SIGINT, previous)
    assert events == ["imported"]
    assert capsys.readouterr().err == line


def test_deferred_raises_a_signal_of_the_block_once_after_it_and_restores_the_handlers():
    calls = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: calls.append("handler"))
    try:
        with interrupts.deferred():
            signal.raise_signal(signal.SIGINT)
            signal.raise_signal(signal.SIGINT)
            calls.append("block ends")
        assert calls == ["block ends", "handler"]
        with interrupts.deferred():
            pass
        assert calls == ["block ends", "handler"]
        assert signal.pthread_sigmask(signal.SIG_BLOCK, []) & interrupts.STOP_SIGNALS == set()
        signal.raise_signal(signal.SIGINT)
        assert calls == ["block ends", "handler", "handler"]
    finally:
        signal.signal(signal.SIGINT, previous)


def test_deferred_in_another_thread_blocks_the_signals_there_and_leaves_the_handlers_alone():
    seen = []

    def block():
        handler = signal.getsignal(signal.SIGINT)
        with interrupts.deferred():
            seen.append(signal.pthread_sigmask(signal.SIG_BLOCK, []) >= interrupts.STOP_SIGNALS)
            seen.append(signal.getsignal(signal.SIGINT) is handler)
        seen.append(signal.pthread_sigmask(signal.SIG_BLOCK, []) & interrupts.STOP_SIGNALS == set())

    thread = threading.Thread(target=block)
    thread.start()
    thread.join()
    assert seen == [True, True, True]
