"""SIGINT / SIGTERM: shut the contexts down so that ``spin()`` returns and the node exits 0.

``install()`` (called by ``init()`` in the main thread) sets handlers for SIGINT and SIGTERM
where the default ones are in place, and also where the signal was inherited as ignored: a
non-interactive shell starts ``node &`` with SIGINT ignored, and rclpy installs its handlers
whatever the inherited disposition, so ``kill -INT`` stops a node started from a script on
either backend. A handler that the program set itself (a Python function) is left alone.
A signal marks every live context as shutting down and
wakes their executors: ``spin()`` returns, ``ok()`` turns False, the node's ``main`` then
destroys its nodes and calls ``shutdown()`` (an ``atexit`` hook releases anything left).
Unlike bare rclpy, a spinning node therefore sees no KeyboardInterrupt traceback. A SIGINT
while nothing spins raises KeyboardInterrupt as usual (so a plain loop stops), and a second
SIGINT always does.

Wake-up: Python runs signal handlers only between bytecodes, not inside a DDS wait; so a
``signal.set_wakeup_fd`` socket (written by the C-level handler) is watched by a small thread
that triggers the participants' guard conditions, and the waiting executor returns at once.
"""

from __future__ import annotations

import atexit
import contextlib
import signal
import socket
import threading
import weakref
from types import FrameType
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ros_runtime.context import Context

_contexts: weakref.WeakSet[Context] = weakref.WeakSet()
_lock = threading.Lock()
_installed = False
_received: list[int] = []
_spinning = 0
_wakeup_socket: socket.socket | None = None
# dispositions replaced by ours: the defaults, and "ignored" as a script's ``&`` leaves SIGINT
_REPLACEABLE = (signal.SIG_DFL, signal.SIG_IGN, signal.default_int_handler, None)


def register(context: Context) -> None:
    """Shut ``context`` down on SIGINT/SIGTERM and at interpreter exit."""
    with _lock:
        _contexts.add(context)
    install()


def received() -> list[int]:
    """The signals received so far (numbers, in order)."""
    return list(_received)


class spinning(contextlib.AbstractContextManager["spinning"]):
    """Mark a region where an executor spins (a signal then does not raise)."""

    def __enter__(self) -> spinning:
        global _spinning
        _spinning += 1
        return self

    def __exit__(self, *exc: object) -> None:
        global _spinning
        _spinning -= 1


def _handler(signum: int, frame: FrameType | None) -> None:
    first = not _received
    _received.append(signum)
    for context in list(_contexts):
        context.request_shutdown()
    if signum == signal.SIGINT and (not first or _spinning == 0):
        raise KeyboardInterrupt


def _watch(sock: socket.socket) -> None:
    while True:
        try:
            data = sock.recv(64)
        except OSError:
            return
        if not data:
            return
        for context in list(_contexts):
            context.wake()


def _install_wakeup() -> None:
    global _wakeup_socket
    reader, writer = socket.socketpair()
    writer.setblocking(False)
    try:
        previous = signal.set_wakeup_fd(writer.fileno(), warn_on_full_buffer=False)
    except ValueError:
        reader.close()
        writer.close()
        return
    if previous != -1:  # somebody else (asyncio) owns it: give it back
        signal.set_wakeup_fd(previous)
        reader.close()
        writer.close()
        return
    _wakeup_socket = writer
    threading.Thread(target=_watch, args=(reader,), name="ros_runtime-signals", daemon=True).start()


def install() -> None:
    """Install the handlers once, from the main thread (elsewhere: do nothing)."""
    global _installed
    if _installed or threading.current_thread() is not threading.main_thread():
        return
    _installed = True
    for signum in (signal.SIGINT, signal.SIGTERM):
        current = signal.getsignal(signum)
        if current in _REPLACEABLE:
            signal.signal(signum, _handler)
    _install_wakeup()
    atexit.register(_shutdown_all)


def _shutdown_all() -> None:
    for context in list(_contexts):
        with contextlib.suppress(Exception):
            context.shutdown()
