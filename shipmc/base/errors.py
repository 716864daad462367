"""Errors that are the user's input, not the code's (one line, exit code 2), and interruptions."""

import contextlib
import signal
import threading


class ConfigError(ValueError):
    """A config value outside its allowed range, an unreadable input file or a plug-in that does
    not meet its contract; ``str()`` is the one-line message naming the field."""


class Interrupted(KeyboardInterrupt):
    """SIGTERM (what a scheduler sends) or SIGINT (Ctrl-C) during a job: it stops within seconds,
    its workers stopped, its recordings closed; exit code 128 + the signal number."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    def __reduce__(self):  # it crosses from a worker process to its parent
        return Interrupted, (self.signum,)


def raise_interrupted(signum, _frame):
    """A signal handler: SIGTERM as :class:`Interrupted`, so that the code it stops closes what it
    holds on the way out."""
    raise Interrupted(signum)


@contextlib.contextmanager
def held_signals():
    """SIGINT and SIGTERM held back while a recording opens, sends or closes, and handled as they
    would have been on leaving: a stop in between would leave its file cut short, without the footer
    that makes it readable (seen under load: the pool's second SIGTERM to a worker still closing
    its recording).  Python runs a signal's handler in the main thread whichever thread the signal
    landed on, so a thread's signal mask holds nothing back: the handlers are swapped for one that
    notes the signal.  Off the main thread (no handlers there) it holds nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending = []
    old = {s: signal.signal(s, lambda signum, _frame: pending.append(signum)) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        if pending:
            handler = old[pending[0]]
            if callable(handler):  # raise_interrupted, Python's KeyboardInterrupt, a worker's stop
                handler(pending[0], None)
            elif handler == signal.SIG_DFL:
                signal.raise_signal(pending[0])
