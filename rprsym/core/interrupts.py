"""Interrupts held back over a block that a signal must not cut in the middle.

Ctrl-C (SIGINT) and a termination signal (SIGTERM) raise an exception wherever the main thread is.
In two places that exception does harm: inside an import, where an extension module's initialization
turns it into an ImportError (scipy's HiGHS) and a library's ``except ImportError`` fallback can
swallow it; and while a process pool forks its workers, where a worker forked before its own
handlers are set runs the parent's, and a child forked but not yet recorded cannot be stopped.
`deferred` holds both signals back over such a block and raises one that arrived when it ends.
"""

import contextlib
import signal
import threading

STOP_SIGNALS = frozenset({signal.SIGINT, signal.SIGTERM})


@contextlib.contextmanager
def deferred():
    """Run the block with SIGINT and SIGTERM held back; one that arrived is raised when the block ends,
    under the handlers of before the block (so a Ctrl-C still raises KeyboardInterrupt, only later).

    In the main thread (the only one with Python signal handlers) the handlers only note a signal
    during the block.  The two signals are also blocked in the calling thread, so a process forked in
    the block starts with them blocked: one sent to it waits until it unblocks them (see
    `rprsym.core.threads`), and threads started in the block never take them.
    """
    noted = []
    in_main = threading.current_thread() is threading.main_thread()
    handlers = {signum: signal.signal(signum, lambda signum, frame: noted.append(signum))
                for signum in STOP_SIGNALS} if in_main else {}
    unblocked = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, unblocked)
        for signum, handler in handlers.items():
            signal.signal(signum, handler)
        for signum in noted[:1]:
            signal.raise_signal(signum)
