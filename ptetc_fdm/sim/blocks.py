"""A run's blocks of recorded steps handed to their writer: in a forked child process
where the machine allows, else in the run's own process.

The closed loop holds the GIL for the whole run, so a writer thread beside it slows it
by every moment the writer spends in Python: ~25 % of a JSBSim run of the paper
scenario for building, formatting and writing log.csv. A forked child has an
interpreter of its own. The run copies each full block of its recorder into one of two
shared-memory slots and flies on; the child reads the block (and says so), then writes
it. A writer is any object with

    files            the open files it writes (flushed before the fork)
    read(block)      -> what write() needs; the block is not used after it returns
    write(pending)   the files' lines of one block
    result()         -> what the run keeps of all blocks (picklable), its files closed

Without a second core, without fork, or with other threads running (a fork copies
their locks) the blocks are written here, one after the other, by the same writer.
"""

from __future__ import annotations

import errno
import mmap
import os
import signal
import threading
from multiprocessing.connection import Pipe

import numpy as np

from ptetc_fdm.sim.loop import ArrayRecorder


def shared_array(shape, dtype=np.float64) -> np.ndarray:
    """A zeroed array in anonymous shared memory: a forked child's writes to it are
    seen by this process."""
    dtype = np.dtype(dtype)
    size = int(np.prod(shape)) * dtype.itemsize
    return np.frombuffer(mmap.mmap(-1, max(size, 1)), dtype=dtype, count=int(np.prod(shape))).reshape(shape)


def can_fork() -> bool:
    """Whether a forked child may take work off this process: fork, a second core, and
    no thread but this one."""
    return hasattr(os, "fork") and (os.cpu_count() or 1) > 1 and threading.active_count() == 1


def _rows(buffers: dict, rows: int) -> dict:
    return {name: a[:rows] for name, a in buffers.items()}


class InlineBlocks:
    """The blocks written here, as they come."""

    def __init__(self, writer):
        self.writer = writer

    def put(self, block: ArrayRecorder) -> None:
        """Write the rows ``block`` holds."""
        rows = ArrayRecorder.over(_rows(block.buffers(), block.rows), block.start, block.n)
        self.writer.write(self.writer.read(rows))

    def close(self):
        """The writer's result."""
        return self.writer.result()


class ForkedBlocks:
    """The blocks written by a forked child, shaped as ``like`` (a recorder: its arrays,
    its number of rows), two in flight at most.

    An error of the writer is raised here, by the next :meth:`put` or by :meth:`close`;
    the child writes nothing after it. A child that dies is an OSError (EPIPE) naming
    ``name``. If this process dies, the child writes the blocks it was handed, then ends.
    """

    def __init__(self, writer, like: ArrayRecorder, name: str = "log.csv"):
        self.name = name
        self._slots = [{k: shared_array(a.shape, a.dtype) for k, a in like.buffers().items()} for _ in range(2)]
        self._busy = [False, False]
        self._next = 0
        self._error = None
        to_child_r, self._to_child = Pipe(duplex=False)
        self._from_child, from_child_w = Pipe(duplex=False)
        for f in writer.files:
            f.flush()                           # (else the child and this process both write it)
        self._pid = os.fork()
        if self._pid == 0:
            self._to_child.close()
            self._from_child.close()
            _child(writer, self._slots, to_child_r, from_child_w)
        to_child_r.close()
        from_child_w.close()
        for f in writer.files:
            f.close()                           # (this process's copies; their buffers are empty)

    def put(self, block: ArrayRecorder) -> None:
        """Copy the rows ``block`` holds into a free slot and hand it to the child."""
        while self._from_child.poll():
            self._receive()
        slot = self._next
        while self._busy[slot]:
            self._receive()
        for name, a in _rows(block.buffers(), block.rows).items():
            self._slots[slot][name][:len(a)] = a
        self._busy[slot] = True
        self._send((slot, block.start, block.n, block.rows))
        self._next = 1 - slot

    def close(self):
        """Wait for the child to write every block; its writer's result."""
        try:
            self._send(None)
            while True:
                kind, value = self._receive()
                if kind == "done":
                    return value
        finally:
            self._to_child.close()
            os.waitpid(self._pid, 0)
            self._from_child.close()

    def _send(self, message) -> None:
        if self._error is not None:
            raise self._error
        try:
            self._to_child.send(message)
        except OSError:
            self._died()

    def _receive(self) -> tuple:
        if self._error is not None:
            raise self._error
        try:
            kind, value = self._from_child.recv()
        except (EOFError, OSError):
            self._died()
        if kind == "read":
            self._busy[value] = False
        elif kind == "error":
            self._error = value
            raise value
        return kind, value

    def _died(self):
        self._error = OSError(errno.EPIPE, f"the process writing it (pid {self._pid}) ended", self.name)
        raise self._error


def _child(writer, slots: list, blocks, replies) -> None:
    """The child's life: write each block handed over, until None or the end of the
    pipe (the run's process is gone); reply 'read' per block, then 'done' or 'error'."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)            # Ctrl-C and SIGTERM are the run's
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    code = 1
    try:
        failed = False
        while True:
            try:
                message = blocks.recv()
            except EOFError:
                message = None
            if message is None:
                break
            if failed:
                continue
            slot, start, n, rows = message
            try:
                pending = writer.read(ArrayRecorder.over(_rows(slots[slot], rows), start, n))
                replies.send(("read", slot))
                writer.write(pending)
            except BaseException as exc:  # noqa: BLE001 - the run's process raises it
                failed = True
                _reply_error(replies, exc)
        if not failed:
            try:
                replies.send(("done", writer.result()))
            except BaseException as exc:  # noqa: BLE001
                _reply_error(replies, exc)
        code = 0
    finally:
        for f in writer.files:                  # (os._exit flushes nothing)
            try:
                f.close()
            except OSError:
                pass
        os._exit(code)


def _reply_error(replies, exc: BaseException) -> None:
    try:
        replies.send(("error", exc))
    except Exception:  # noqa: BLE001 - an exception that does not pickle, or no one to tell
        try:
            replies.send(("error", RuntimeError(f"{type(exc).__name__}: {exc}")))
        except OSError:
            pass
