"""blocks.py: a run's blocks written by a forked child, as they would be here."""

import errno
import os
import signal

import numpy as np
import pytest

from ptetc_fdm.sim.blocks import ForkedBlocks, InlineBlocks, shared_array
from ptetc_fdm.sim.loop import ArrayRecorder


class TimesWriter:
    """Writes each block's times, one line each; fails with ENOSPC on block ``fail_at``."""

    def __init__(self, path, fail_at=None):
        self.file = open(path, "w")
        self.file.write("t_s\n")
        self.files = (self.file,)
        self.blocks, self.fail_at = 0, fail_at
        self.sums = shared_array((8,))

    def read(self, block):
        return block.start, block.t.copy(), block.obs[:, 0, 0].sum()

    def write(self, pending):
        start, t, s = pending
        if self.blocks == self.fail_at:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        self.file.write("".join(f"{x:.3f}\n" for x in t))
        self.file.flush()
        self.sums[self.blocks] = s
        self.blocks += 1

    def result(self):
        self.file.close()
        return self.blocks, os.getpid()


def fill(blocks, rec, steps):
    """Record ``steps`` steps into ``rec`` (blocks of its size), each handed to ``blocks``."""
    for k in range(steps):
        r = rec.row(k)
        rec.t[r] = k * 0.001
        rec.obs[r] = k
        rec.n = k + 1
        if rec.rows == rec.t.shape[0]:
            blocks.put(rec)
            rec.start = rec.n
    if rec.rows:
        blocks.put(rec)


@pytest.mark.parametrize("steps", [23, 25])                 # the last block part-filled, or full
def test_a_forked_writer_writes_what_the_writer_here_writes(tmp_path, steps):
    results = {}
    for kind in ("inline", "forked"):
        writer = TimesWriter(tmp_path / f"{kind}.csv")
        rec = ArrayRecorder(5, 2)
        blocks = InlineBlocks(writer) if kind == "inline" else ForkedBlocks(writer, rec)
        fill(blocks, rec, steps)
        results[kind] = (blocks.close(), writer.sums.copy())
    (n_in, pid_in), sums_in = results["inline"]
    (n_fork, pid_fork), sums_fork = results["forked"]
    assert (tmp_path / "forked.csv").read_bytes() == (tmp_path / "inline.csv").read_bytes()
    assert len((tmp_path / "forked.csv").read_text().splitlines()) == steps + 1
    assert n_in == n_fork == 5 and pid_in == os.getpid() != pid_fork
    # the child's writes into shared memory reach this process
    assert np.array_equal(sums_fork, sums_in) and sums_in[1] == 5 + 6 + 7 + 8 + 9


def test_a_writer_error_is_raised_here_and_the_blocks_before_it_stay(tmp_path):
    writer = TimesWriter(tmp_path / "t.csv", fail_at=2)
    rec = ArrayRecorder(4, 1)
    blocks = ForkedBlocks(writer, rec)
    with pytest.raises(OSError) as info:
        fill(blocks, rec, 40)
        blocks.close()
    assert info.value.errno == errno.ENOSPC
    with pytest.raises(OSError):             # and again by close (the run's finally)
        blocks.close()
    assert (tmp_path / "t.csv").read_text().splitlines() == ["t_s"] + [f"{k * 0.001:.3f}" for k in range(8)]


def test_a_dead_child_is_an_oserror_naming_the_file(tmp_path):
    writer = TimesWriter(tmp_path / "t.csv")
    rec = ArrayRecorder(4, 1)
    blocks = ForkedBlocks(writer, rec, name="log.csv")
    os.kill(blocks._pid, signal.SIGKILL)
    with pytest.raises(OSError) as info:
        fill(blocks, rec, 40)
        blocks.close()
    assert info.value.errno == errno.EPIPE and info.value.filename == "log.csv"
    with pytest.raises(OSError):
        blocks.close()


def test_over_gives_the_recorder_back_from_its_buffers():
    rec = ArrayRecorder(6, 3, applied=True)
    rec.add_extra("meas", 2)
    rec.t[:] = np.arange(6)
    rec.obs[:] = np.random.default_rng(0).standard_normal(rec.obs.shape)
    rec.fired_surf[2, 1] = True
    rec.start, rec.n = 10, 16
    back = ArrayRecorder.over({k: a.copy() for k, a in rec.buffers().items()}, rec.start, rec.n)
    assert back.rows == 6 and back.applied.shape == (6, 3, 4) and back.extra["meas"].shape == (6, 3, 2)
    assert np.array_equal(back.obs, rec.obs) and np.array_equal(back.t, rec.t)
    assert back.fired_surf[2, 1] and back.fired_surf.sum() == 1 and back.signals.shape == rec.signals.shape
