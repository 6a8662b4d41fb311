"""bag info (like ros2 bag info), CSV / Parquet export, and the progress bar."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import pytest
import yaml

from bags.errors import BagError, BagExistsError
from bags.export import export, file_stem, flatten
from bags.info import bag_info, format_info
from bags.progress import Progress
from tests.bags.synthetic import JOINT_STATE, T0_NS, TS, write_joint_state_bag


def test_info_reports_like_ros2_bag_info(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 100, chunk_size=3000, compression="lz4")
    info = bag_info(bag)
    assert info.message_count == 100
    assert info.duration_s == pytest.approx(0.99)
    assert info.compression == ["lz4"]
    assert info.chunk_count > 2
    assert info.ros_distro == "jazzy"
    text = format_info(info)
    assert "Files:             b_0.mcap" in text
    assert "Duration:          0.990000000s" in text
    assert "Messages:          100" in text
    assert (
        "Topic information: Topic: /joint_states | Type: sensor_msgs/msg/JointState | "
        "Count: 100 | Serialization Format: cdr"
    ) in text
    assert f"({(T0_NS + 500) // 10**9}.{(T0_NS + 500) % 10**9:09d})" in text
    assert bag_info(bag / "b_0.mcap").ros_distro == "jazzy"  # bare file: from the MCAP record


def test_info_agrees_with_what_ros2_bag_info_reads(tmp_path: Path) -> None:
    """``ros2 bag info DIR`` shows metadata.yaml (rosbag2_cpp Info::read_metadata) and, as
    the bag size, the sum of the files in the directory (rcutils_calculate_directory_size);
    ``ros2 bag info FILE.mcap`` the storage's own metadata and the file's size."""
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 100, chunk_size=3000)
    doc = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    info = bag_info(bag)
    assert info.storage_id == doc["storage_identifier"] == "mcap"
    assert info.ros_distro == doc["ros_distro"]
    assert info.files == doc["relative_file_paths"]
    assert info.message_count == doc["message_count"]
    assert info.start_ns == doc["starting_time"]["nanoseconds_since_epoch"]
    assert info.end_ns - info.start_ns == doc["duration"]["nanoseconds"]
    assert [(t.name, t.type, t.count, t.serialization_format) for t in info.topics] == [
        (
            t["topic_metadata"]["name"],
            t["topic_metadata"]["type"],
            t["message_count"],
            t["topic_metadata"]["serialization_format"],
        )
        for t in doc["topics_with_message_count"]
    ]
    files = [bag / "b_0.mcap", bag / "metadata.yaml"]
    assert sorted(bag.iterdir()) == sorted(files)
    assert info.size_bytes == sum(f.stat().st_size for f in files)
    assert bag_info(bag / "b_0.mcap").size_bytes == (bag / "b_0.mcap").stat().st_size


def test_csv_export_has_every_field(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    sent = write_joint_state_bag(bag, 20)
    (out,) = export(bag, tmp_path / "out", "csv")
    assert out.name == "joint_states.csv"
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 20
    msg = TS.deserialize_cdr(sent[7], JOINT_STATE)
    assert rows[7]["header.stamp.sec"] == str(msg.header.stamp.sec)
    assert rows[7]["name.1"] == "j2"
    assert float(rows[7]["position.1"]) == msg.position[1]
    assert float(rows[7]["effort.0"]) == msg.effort[0]
    assert int(rows[7]["log_time_ns"]) == T0_NS + 7 * 10_000_000 + 500
    with pytest.raises(BagExistsError, match="never overwrites"):
        export(bag, tmp_path / "out", "csv")
    with pytest.raises(BagError, match="format 'xls'"):
        export(bag, tmp_path / "o2", "xls")


def test_parquet_export(tmp_path: Path) -> None:
    pq = pytest.importorskip("pyarrow.parquet")
    bag = tmp_path / "b"
    write_joint_state_bag(bag, 20)
    (out,) = export(bag, tmp_path / "out", "parquet", topics=["/joint_states"])
    table = pq.read_table(out)
    assert table.num_rows == 20
    assert table.column("position.0").to_pylist()[3] == pytest.approx(0.3)


def test_flatten_and_names() -> None:
    msg = TS.deserialize_cdr(write_row(), JOINT_STATE)
    flat = flatten(msg)
    assert flat["header.frame_id"] == "base"
    assert flat["position.0"] == 1.5
    assert file_stem("/arm/joint_states") == "arm_joint_states"


def write_row() -> bytes:
    from tests.bags.synthetic import joint_state

    return joint_state(5, ["a"], [1.5], frame_id="base")


def test_progress_draws_only_when_enabled() -> None:
    buf = io.StringIO()
    Progress("read", enabled=False, stream=buf)(5, 10)
    assert buf.getvalue() == ""
    p = Progress("read", enabled=True, stream=buf)
    p(10, 10)
    assert "read [" + "#" * 30 + "] 100%" in buf.getvalue()
    assert Progress("x", enabled=True).line(1, 4) == "x [" + "#" * 8 + "." * 22 + "]  25%"
    p.close()


def test_reads_report_progress_up_to_the_total(tmp_path: Path) -> None:
    from bags.reader import BagReader

    bag = tmp_path / "b"
    write_joint_state_bag(bag, 200, chunk_size=2000)
    calls: list[tuple[int, int]] = []
    with BagReader(bag, progress=lambda done, total: calls.append((done, total))) as r:
        r.raw_payloads("/joint_states")
    assert len(calls) > 5
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    assert calls[-1][0] == calls[-1][1] > 0
