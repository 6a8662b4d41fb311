"""recover: a writer killed with SIGKILL, truncated files, corrupted files."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader

from bags.errors import BagCorruptError, BagIncompleteError
from bags.reader import BagReader
from bags.recover import recover
from tests.bags.synthetic import write_joint_state_bag

# A child process writes a deterministic message sequence, reports how many messages are in
# closed chunks, then waits to be killed with the last chunk still open.
CHILD = textwrap.dedent(
    """
    import sys, time
    from bags.writer import BagWriter
    from tests.bags.synthetic import JOINT_STATE, T0_NS, joint_state
    w = BagWriter(sys.argv[1], max_chunk_duration=0.2)
    w.add_topic("/joint_states", JOINT_STATE)
    for i in range(int(sys.argv[2])):
        t = T0_NS + i * 7_000_000
        w.write("/joint_states", joint_state(t, ["a", "b"], [i, -i]), t + 11, t)
    print(w.message_count - w.unflushed_message_count, w.unflushed_message_count, flush=True)
    time.sleep(120)
    """
)


def _expected(n: int) -> list[bytes]:
    from tests.bags.synthetic import T0_NS, joint_state

    return [joint_state(T0_NS + i * 7_000_000, ["a", "b"], [i, -i]) for i in range(n)]


def test_sigkill_mid_recording_then_recover(tmp_path: Path) -> None:
    bag = tmp_path / "killed"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(bag), "1234"], stdout=subprocess.PIPE, text=True, env=env
    )
    try:
        assert child.stdout is not None
        durable, pending = map(int, child.stdout.readline().split())
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=10)
    finally:
        child.kill()
    assert pending > 0  # the kill really hit an open chunk
    assert pending <= 0.2 / 0.007 + 1  # at most max_chunk_duration of data was open
    assert not (bag / "metadata.yaml").exists()
    with pytest.raises(BagIncompleteError, match=r"no metadata\.yaml"):
        BagReader(bag)

    result = recover(bag)
    assert result.messages_saved == durable == 1234 - pending
    assert "recovered" in result.summary()
    expected = _expected(durable)
    with BagReader(bag) as r:
        assert [m.data for m in r.messages()] == expected
    with AnyReader([bag]) as r:
        assert [bytes(raw) for _, _, raw in r.messages()] == expected
    with open(bag / "killed_0.mcap", "rb") as f:
        got = [m.data for _, _, m in make_reader(f, validate_crcs=True).iter_messages()]
    assert got == expected
    with open(bag / "killed_0.mcap", "rb") as f:
        records = [m for m in make_reader(f).iter_metadata() if m.name == "rosbag2"]
    final = yaml.safe_load(records[-1].metadata["serialized_metadata"])  # bare, as rosbag2's
    assert (final["version"], final["message_count"]) == (9, durable)
    assert recover(bag).already_complete


def test_truncated_anywhere_keeps_every_complete_chunk(tmp_path: Path) -> None:
    source = tmp_path / "src"
    sent = write_joint_state_bag(source, 300, chunk_size=2500)
    data = (source / "src_0.mcap").read_bytes()
    with open(source / "src_0.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunks = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
    for k in (0, 3, len(chunks) - 1):
        c = chunks[k]
        cut = c.chunk_start_offset + c.chunk_length // 2  # in the middle of chunk k
        bag = tmp_path / f"cut{k}"
        bag.mkdir()
        (bag / f"cut{k}_0.mcap").write_bytes(data[:cut])
        result = recover(bag)
        end_ns = chunks[k - 1].message_end_time if k else -1
        n_complete = sum(
            1 for i in range(300) if 1_700_000_000_000_000_000 + i * 10_000_000 + 500 <= end_ns
        )
        assert result.messages_saved == n_complete
        with BagReader(bag) as r:
            assert [m.data for m in r.messages()] == sent[:n_complete]
        assert (bag / f"cut{k}_0.mcap.incomplete").read_bytes() == data[:cut]


def test_recover_refuses_corrupted_chunks(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 100, chunk_size=2000, compression="none")
    mcap = bag / "b_0.mcap"
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    c = summary.chunk_indexes[1]
    data = bytearray(mcap.read_bytes())
    data[c.chunk_start_offset + c.chunk_length - 30] ^= 0x55
    (bag / "metadata.yaml").unlink()
    mcap.write_bytes(bytes(data[: len(data) - 100]))
    with pytest.raises(BagCorruptError, match="CRC mismatch"):
        recover(bag)
    assert mcap.exists()  # nothing was touched


def test_recover_a_file_cut_inside_its_magic(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    bag.mkdir()
    (bag / "b_0.mcap").write_bytes(b"\x89MCA")
    with pytest.raises(BagIncompleteError, match="inside the MCAP magic"):
        recover(bag)
