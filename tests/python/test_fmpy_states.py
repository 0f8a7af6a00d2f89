"""Robustness as a Python host sees it (fmpy): FMU states saved, restored and moved to another
process, a NaN input refused, and 200 instances alive at once. Every comparison is bit for bit."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException

from fmpy_slave import G, Slave, Unpacked, drive, ramp
from spine_support import fmu_path

H = 1e-3


@pytest.fixture
def unpacked(version):
    return Unpacked(fmu_path(version))


def test_save_continue_restore_continue_gives_the_same_result(unpacked):
    s = Slave(unpacked)
    drive(s, 40, H, 0.0)
    saved = s.save()
    first = drive(s, 60, H, 40 * H)
    s.restore(saved)
    again = drive(s, 60, H, 40 * H)
    assert again == first
    # The restored state is the saved one, not the start: a fresh instance differs.
    fresh = Slave(unpacked, "fresh")
    assert drive(fresh, 60, H, 40 * H) != first
    s.free_state(saved)
    s.close()
    fresh.close()


def test_serialized_state_restores_in_another_process(unpacked, tmp_path):
    s = Slave(unpacked)
    drive(s, 40, H, 0.0)
    saved = s.save()
    data = s.serialize(saved)
    assert isinstance(data, bytes) and len(data) > 0
    here = drive(s, 60, H, 40 * H)
    s.free_state(saved)
    s.close()

    state_file = tmp_path / "state.bin"
    state_file.write_bytes(data)
    worker = Path(__file__).with_name("fmpy_slave.py")
    done = subprocess.run(
        [sys.executable, str(worker), unpacked.path, str(state_file), repr(40 * H), "60", repr(H)],
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    # The worker's stdout is JSON after any log lines the FMU printed.
    rows = json.loads(done.stdout[done.stdout.index("[[") :])
    there = [[float(x) for x in row] for row in rows]
    assert there == here


def test_corrupted_serialized_state_is_refused_and_a_saved_state_recovers(unpacked):
    s = Slave(unpacked)
    drive(s, 10, H, 0.0)
    saved = s.save()
    data = s.serialize(saved)
    before = s.outputs()
    expected = drive(s, 20, H, 10 * H)
    truncated = data[: len(data) // 2]
    flipped = data[:-1] + bytes([data[-1] ^ 0xFF])
    for bad in (truncated, flipped):
        with pytest.raises(FMICallException) as refused:
            s.deserialize(bad, s.t)
        assert "error" in str(refused.value)
        # After Error the standard lets a host restore a saved state and go on.
        s.restore(saved)
        assert s.outputs() == before
        assert drive(s, 20, H, 10 * H) == expected
        s.restore(saved)
    s.free_state(saved)
    s.close()


def test_nan_input_is_refused_and_the_previous_state_kept(unpacked):
    reference = Slave(unpacked, "reference")
    drive(reference, 40, H, 0.0)
    expected = drive(reference, 60, H, 40 * H)

    s = Slave(unpacked, "nan")
    drive(s, 40, H, 0.0)
    s.set_input(ramp(40 * H))
    with pytest.raises(FMICallException) as refused:
        s.set_input(math.nan)
    assert "discard" in str(refused.value) or "error" in str(refused.value)
    assert s.get_input() == ramp(40 * H)
    s.step(H)
    got = [s.outputs()] + drive(s, 59, H, 41 * H)
    assert got == expected
    reference.close()
    s.close()


def test_200_instances_alive_at_once_each_equal_to_one_alone(unpacked):
    n = 200
    plateaus = [(1.0 + i / n) * 4.5 * G for i in range(n)]
    slaves = [Slave(unpacked, f"spine{i}") for i in range(n)]
    last = [None] * n
    # Round robin, so that every instance runs while all the others are alive and part-way.
    for k in range(30):
        for i, s in enumerate(slaves):
            s.set_input(ramp(k * H, plateaus[i]))
            s.step(H)
            last[i] = s.outputs()
    for s in slaves:
        s.close()
    for i in (0, 1, n // 2, n - 1):
        alone = Slave(unpacked, "alone")
        assert drive(alone, 30, H, 0.0, plateaus[i])[-1] == last[i]
        alone.close()
    # Different inputs gave different outputs: no instance shares another's state.
    assert len({tuple(row) for row in last}) == n
