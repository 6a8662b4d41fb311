"""``nutshell bag info``: what ``ros2 bag info`` prints, plus the chunk compression."""

from __future__ import annotations

import datetime
import os
from dataclasses import dataclass
from pathlib import Path

from bags.reader import BagReader


@dataclass(frozen=True)
class TopicLine:
    name: str
    type: str
    count: int
    serialization_format: str


@dataclass(frozen=True)
class BagInfo:
    """Summary of a bag (times [ns], size [bytes])."""

    path: Path
    files: list[str]
    size_bytes: int
    storage_id: str
    ros_distro: str
    start_ns: int
    end_ns: int
    message_count: int
    topics: list[TopicLine]
    compression: list[str]
    chunk_count: int

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) * 1e-9


def bag_size(path: str | os.PathLike[str]) -> int:
    """The size [bytes] ``ros2 bag info`` reports: a file's size, or for a bag directory the
    sum over the regular files directly in it, ``metadata.yaml`` included (what rosbag2's
    ``MetadataIo::read_metadata`` takes from ``rcutils_calculate_directory_size``).
    """
    p = Path(path)
    if not p.is_dir():
        return p.stat().st_size
    return sum(e.stat().st_size for e in os.scandir(p) if e.is_file())


def bag_info(path: str | os.PathLike[str]) -> BagInfo:
    """Read a bag's summary (no message is decoded); the values ``ros2 bag info`` shows."""
    with BagReader(path) as r:
        compression = sorted({c for f in r.files for c in f.compression})
        return BagInfo(
            path=Path(path),
            files=[f.path.name for f in r.files],
            size_bytes=bag_size(path),
            storage_id="mcap",
            ros_distro=r.ros_distro,
            start_ns=r.start_ns,
            end_ns=r.end_ns,
            message_count=r.message_count,
            topics=[
                TopicLine(t.name, t.type, t.message_count, t.message_encoding)
                for t in sorted(r.topics.values(), key=lambda t: t.name)
            ],
            compression=compression,
            chunk_count=sum(f.chunk_count for f in r.files),
        )


def _size(n: int) -> str:
    value = float(n)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if value < 1024 or unit == "GiB":
            return f"{value:.1f} {unit}" if unit != "B" else f"{n} B"
        value /= 1024
    return f"{n} B"


def _time(ns: int) -> str:
    t = datetime.datetime.fromtimestamp(ns / 1e9, tz=datetime.timezone.utc)
    return f"{t.strftime('%b %d %Y %H:%M:%S.%f')[:-3]} ({ns // 10**9}.{ns % 10**9:09d})"


def format_info(info: BagInfo) -> str:
    """The text ``nutshell bag info`` prints (layout of ``ros2 bag info``)."""
    lines = [
        f"Files:             {'; '.join(info.files)}",
        f"Bag size:          {_size(info.size_bytes)}",
        f"Storage id:        {info.storage_id}",
        f"ROS Distro:        {info.ros_distro or 'unknown'}",
        f"Duration:          {info.duration_s:.9f}s",
        f"Start:             {_time(info.start_ns)}",
        f"End:               {_time(info.end_ns)}",
        f"Messages:          {info.message_count}",
        f"Compression:       {', '.join(info.compression) or 'none'} ({info.chunk_count} chunks)",
    ]
    for i, t in enumerate(info.topics):
        prefix = "Topic information: " if i == 0 else " " * 19
        lines.append(
            f"{prefix}Topic: {t.name} | Type: {t.type} | Count: {t.count} | "
            f"Serialization Format: {t.serialization_format}"
        )
    if not info.topics:
        lines.append("Topic information: ")
    return "\n".join(lines)
