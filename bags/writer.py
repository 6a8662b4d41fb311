"""Write a rosbag2 bag: ``DIR/DIR_0.mcap`` + ``DIR/metadata.yaml`` (ROS2_WIRE.md section 5).

The writer stores the CDR bytes it is given, unchanged (no decoding), in chunks compressed with
zstd (default) or lz4. A chunk is closed when it holds ``chunk_size`` bytes or spans
``max_chunk_duration`` seconds of log time (or has been open that long on the wall clock), and
every closed chunk is handed to the operating system at once, so a writer killed with SIGKILL
loses at most the open chunk. As with rosbag2's SequentialWriter, the ``rosbag2`` metadata record
(the bare BagMetadata document, ``bags.metadata``) is written once at open and once more by
``close()``, followed by the summary (schemas, channels, statistics, chunk and metadata indexes),
the footer and ``metadata.yaml``.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import BinaryIO

from bags import mcap_format as mf
from bags.errors import BagError, BagExistsError
from bags.metadata import (
    DEFAULT_QOS,
    FileInfo,
    QosProfile,
    TopicInfo,
    bag_metadata,
    mcap_metadata_record,
    metadata_file_yaml,
    qos_profiles_yaml,
)
from bags.options import COMPRESSIONS, DEFAULT_CHUNK_SIZE, DEFAULT_MAX_CHUNK_DURATION
from bags.schema import MESSAGE_ENCODING, SCHEMA_ENCODING, message_definition, type_hash

_pack_message_head = mf.MESSAGE_HEAD.pack
PROFILE = "ros2"
LIBRARY = "nutshell-bags"


def bag_file_name(bag_dir: Path) -> str:
    """The storage file name rosbag2 uses for the first file of ``bag_dir``."""
    return f"{bag_dir.name}_0.mcap"


def _compressor(name: str) -> Callable[[bytes], bytes]:
    if name == "zstd":
        import zstandard

        return zstandard.ZstdCompressor(level=3).compress
    if name == "lz4":
        import lz4.frame

        return lz4.frame.compress  # type: ignore[no-any-return]
    return bytes


@dataclass
class _Topic:
    channel_id: int
    info: TopicInfo
    first_ns: int = -1
    last_ns: int = 0


class _OpenChunk:
    """The records of the chunk being filled, its log-time range [ns] and message index."""

    __slots__ = ("count", "end_ns", "index", "opened_at", "parts", "size", "start_ns")

    def __init__(self) -> None:
        self.parts: list[bytes] = []
        self.size = 0
        self.start_ns = 0
        self.end_ns = 0
        self.opened_at = 0.0  # time.monotonic() [s]
        self.count = 0
        self.index: dict[int, list[tuple[int, int]]] = {}


class BagWriter:
    """A rosbag2 MCAP bag being written; use as a context manager or call ``close()``.

    ``path`` is the bag directory; it must not exist yet (bags are never overwritten).
    ``chunk_size`` [bytes] and ``max_chunk_duration`` [s] bound what a crash can lose.
    ``fsync=True`` also forces every closed chunk to the disk (survives power loss).
    ``into_existing_directory`` writes into an existing directory that holds neither the
    storage file nor ``metadata.yaml`` (used by ``recover``).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        compression: str = "zstd",
        chunk_size: int = DEFAULT_CHUNK_SIZE,
        max_chunk_duration: float = DEFAULT_MAX_CHUNK_DURATION,
        fsync: bool = False,
        into_existing_directory: bool = False,
    ) -> None:
        if compression not in COMPRESSIONS:
            raise BagError(f"compression {compression!r} is not one of {COMPRESSIONS}")
        if chunk_size <= 0:
            raise BagError(f"chunk_size {chunk_size} must be > 0 bytes")
        if not max_chunk_duration > 0:
            raise BagError(f"max_chunk_duration {max_chunk_duration} must be > 0 s")
        self.path = Path(path)
        self.file_name = bag_file_name(self.path)
        if into_existing_directory:
            if not self.path.is_dir():
                raise BagError(f"bag directory {str(self.path)!r} does not exist")
            for name in (self.file_name, "metadata.yaml"):
                if (self.path / name).exists():
                    raise BagExistsError(
                        f"{str(self.path / name)!r} already exists; bags are never overwritten"
                    )
        else:
            if self.path.exists():
                raise BagExistsError(
                    f"bag {str(self.path)!r} already exists; bags are never overwritten"
                )
            try:
                self.path.mkdir(parents=True, exist_ok=False)
            except FileExistsError as exc:
                raise BagExistsError(f"bag {str(self.path)!r} already exists") from exc
        self.compression = "" if compression == "none" else compression
        self._compress = _compressor(compression)
        self._chunk_size = int(chunk_size)
        self._max_chunk_ns = int(max_chunk_duration * 1e9)
        self._max_chunk_s = float(max_chunk_duration)
        self._fsync = fsync
        self._stream: BinaryIO = open(self.path / self.file_name, "xb")  # noqa: SIM115
        self._offset = 0
        self._schemas: dict[str, tuple[int, bytes]] = {}  # type -> (id, record)
        self._channels: list[bytes] = []
        self._topics: dict[str, _Topic] = {}
        self._channel_ids: dict[str, int] = {}
        self._by_channel: dict[int, _Topic] = {}
        self._chunk_indexes: list[mf.ChunkIndex] = []
        self._metadata_indexes: list[bytes] = []
        self._stats = mf.Statistics()
        self._chunk = _OpenChunk()
        self._sequence = 0
        self.closed = False
        self._emit(mf.MAGIC + mf.header_record(PROFILE, LIBRARY))
        self._write_metadata_record()
        self._sync()

    # -------------------------------------------------------------- topics

    def add_topic(
        self,
        name: str,
        msgtype: str,
        qos: list[QosProfile] | QosProfile | None = None,
        *,
        topic_type_hash: str | None = None,
        schema_text: str | None = None,
    ) -> int:
        """Declare a topic (ROS name, e.g. ``/joint_states``); returns its channel id.

        The schema is generated from the Jazzy typestore unless ``schema_text`` (``ros2msg``)
        is given; the type hash from the runtime or rosbags unless given.
        """
        self._check_open()
        if name in self._topics:
            existing = self._topics[name].info.type
            if existing != msgtype:
                raise BagError(
                    f"topic {name!r} is already recorded as {existing!r}, not {msgtype!r}"
                )
            return self._topics[name].channel_id
        profiles = [DEFAULT_QOS] if qos is None else [qos] if isinstance(qos, QosProfile) else qos
        thash = type_hash(msgtype) if topic_type_hash is None else topic_type_hash
        if msgtype not in self._schemas:
            text = message_definition(msgtype) if schema_text is None else schema_text
            sid = len(self._schemas) + 1
            rec = mf.schema_record(sid, msgtype, SCHEMA_ENCODING, text.encode())
            self._schemas[msgtype] = (sid, rec)
            self._chunk_add(rec)
        sid = self._schemas[msgtype][0]
        cid = len(self._channels) + 1
        metadata = {"offered_qos_profiles": qos_profiles_yaml(profiles), "topic_type_hash": thash}
        rec = mf.channel_record(cid, sid, name, MESSAGE_ENCODING, metadata)
        self._channels.append(rec)
        self._chunk_add(rec)
        info = TopicInfo(name=name, type=msgtype, type_hash=thash, qos=list(profiles))
        self._topics[name] = self._by_channel[cid] = _Topic(cid, info)
        self._channel_ids[name] = cid
        self._stats.channel_message_counts[cid] = 0
        return cid

    @property
    def unflushed_message_count(self) -> int:
        """Messages in the open chunk: what a SIGKILL right now would lose."""
        return self._chunk.count

    @property
    def message_count(self) -> int:
        """Messages written so far (flushed or not)."""
        return sum(t.info.message_count for t in self._topics.values()) + self._chunk.count

    @property
    def topics(self) -> list[TopicInfo]:
        """The declared topics with their message counts so far."""
        return [t.info for t in self._topics.values()]

    # -------------------------------------------------------------- messages

    def write(
        self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Append one message: ``data`` is the CDR payload with its 4-byte header.

        ``log_time_ns`` is the receive time, ``publish_time_ns`` the send time [ns]
        (defaults to the receive time).
        """
        cid = self._channel_ids.get(topic)
        if cid is None or self.closed:
            self._check_open()
            raise BagError(f"topic {topic!r} was not declared with add_topic()")
        ch = self._chunk
        if ch.count == 0:
            ch.start_ns = ch.end_ns = log_time_ns
            ch.opened_at = time.monotonic()
        elif log_time_ns > ch.end_ns:
            ch.end_ns = log_time_ns
        elif log_time_ns < ch.start_ns:
            ch.start_ns = log_time_ns
        size = ch.size
        entries = ch.index.get(cid)
        if entries is None:
            entries = ch.index[cid] = []
        entries.append((log_time_ns, size))
        n = len(data)
        ch.parts += (
            _pack_message_head(
                mf.OP_MESSAGE,
                22 + n,
                cid,
                self._sequence & 0xFFFFFFFF,
                log_time_ns,
                log_time_ns if publish_time_ns is None else publish_time_ns,
            ),
            data,
        )
        self._sequence += 1
        ch.size = size = size + 31 + n
        ch.count += 1
        if (
            size >= self._chunk_size
            or ch.end_ns - ch.start_ns >= self._max_chunk_ns
            or (ch.count & 63 == 0 and time.monotonic() - ch.opened_at >= self._max_chunk_s)
        ):
            self._close_chunk()

    def poll(self) -> None:
        """Close the open chunk if it has been open ``max_chunk_duration`` on the wall clock.

        A recorder calls this from a timer so a quiet topic never leaves data unwritten.
        """
        if (
            not self.closed
            and self._chunk.count
            and (time.monotonic() - self._chunk.opened_at >= self._max_chunk_s)
        ):
            self._close_chunk()

    def flush(self) -> None:
        """Close the open chunk (if any) and hand everything to the operating system."""
        self._check_open()
        if self._chunk.count:
            self._close_chunk()
        else:
            self._sync()

    # -------------------------------------------------------------- closing

    def close(self) -> None:
        """Finish the file (metadata record, summary, footer) and write ``metadata.yaml``."""
        if self.closed:
            return
        if self._chunk.count or self._chunk.size:
            self._close_chunk(force=True)
        self._write_metadata_record()
        self._emit(mf.data_end_record(0))
        self._write_summary()
        self._stream.flush()
        os.fsync(self._stream.fileno())
        self._stream.close()
        self.closed = True
        tmp = self.path / "metadata.yaml.tmp"
        tmp.write_text(metadata_file_yaml(self.metadata()))
        os.replace(tmp, self.path / "metadata.yaml")

    def abort(self) -> None:
        """Close the file without summary or metadata.yaml (what a crash leaves)."""
        if not self.closed:
            self._stream.close()
            self.closed = True

    def metadata(self) -> dict[str, object]:
        """The rosbag2 BagMetadata document (bare) of what has been written so far."""
        firsts = [t.first_ns for t in self._topics.values() if t.info.message_count]
        lasts = [t.last_ns for t in self._topics.values() if t.info.message_count]
        start = min(firsts, default=0)
        end = max(lasts, default=0)
        count = sum(t.info.message_count for t in self._topics.values())
        files = [FileInfo(self.file_name, start, end - start, count)]
        return bag_metadata(self.topics, files, self.compression)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # -------------------------------------------------------------- internals

    def _check_open(self) -> None:
        if self.closed:
            raise BagError(f"bag {str(self.path)!r} is closed")

    def _emit(self, data: bytes) -> None:
        self._stream.write(data)
        self._offset += len(data)

    def _sync(self) -> None:
        self._stream.flush()
        if self._fsync:
            os.fsync(self._stream.fileno())

    def _chunk_add(self, rec: bytes) -> None:
        """Schema and channel records go into the open chunk, ahead of their messages."""
        ch = self._chunk
        if ch.count == 0 and not ch.parts:
            ch.opened_at = time.monotonic()
        ch.parts.append(rec)
        ch.size += len(rec)

    def _write_metadata_record(self) -> None:
        """The ``rosbag2`` record, as rosbag2's SequentialWriter has it written at open and close.

        The only place a bag's MCAP metadata record is made (the recorder, ``recover`` and the
        demo all write through BagWriter).
        """
        name, mapping = mcap_metadata_record(self.metadata())
        rec = mf.metadata_record(name, mapping)
        self._metadata_indexes.append(mf.metadata_index_record(self._offset, len(rec), name))
        self._emit(rec)
        self._stats.metadata_count += 1

    def _close_chunk(self, force: bool = False) -> None:
        ch = self._chunk
        if ch.count == 0 and not force:
            return
        raw = b"".join(ch.parts)
        packed = self._compress(raw)
        chunk = mf.chunk_record(ch.start_ns, ch.end_ns, raw, self.compression, packed)
        chunk_offset = self._offset
        self._emit(chunk)
        index_start = self._offset
        offsets: dict[int, int] = {}
        index_parts = []
        pos = index_start
        for cid, entries in ch.index.items():
            rec = mf.message_index_record(cid, entries)
            offsets[cid] = pos
            pos += len(rec)
            index_parts.append(rec)
        self._emit(b"".join(index_parts))
        self._chunk_indexes.append(
            mf.ChunkIndex(
                ch.start_ns,
                ch.end_ns,
                chunk_offset,
                len(chunk),
                offsets,
                pos - index_start,
                self.compression,
                len(packed),
                len(raw),
            )
        )
        st = self._stats
        if ch.count:
            st.start_ns = ch.start_ns if st.message_count == 0 else min(st.start_ns, ch.start_ns)
            st.end_ns = max(st.end_ns, ch.end_ns)
        st.message_count += ch.count
        for cid, entries in ch.index.items():
            st.channel_message_counts[cid] = st.channel_message_counts.get(cid, 0) + len(entries)
            t = self._by_channel[cid]
            t.info.message_count += len(entries)
            first, last = min(entries)[0], max(entries)[0]
            t.first_ns = first if t.first_ns < 0 else min(t.first_ns, first)
            t.last_ns = max(t.last_ns, last)
        st.chunk_count += 1
        self._chunk = _OpenChunk()
        self._sync()

    def _write_summary(self) -> None:
        summary_start = self._offset
        groups: list[tuple[int, bytes]] = [
            (mf.OP_SCHEMA, b"".join(rec for _, rec in self._schemas.values())),
            (mf.OP_CHANNEL, b"".join(self._channels)),
        ]
        st = self._stats
        st.schema_count = len(self._schemas)
        st.channel_count = len(self._channels)
        groups.append((mf.OP_STATISTICS, mf.statistics_record(st)))
        groups.append(
            (mf.OP_CHUNK_INDEX, b"".join(mf.chunk_index_record(c) for c in self._chunk_indexes))
        )
        groups.append((mf.OP_METADATA_INDEX, b"".join(self._metadata_indexes)))
        parts: list[bytes] = []
        offsets: list[bytes] = []
        pos = summary_start
        for opcode, data in groups:
            if data:
                offsets.append(mf.summary_offset_record(opcode, pos, len(data)))
                parts.append(data)
                pos += len(data)
        summary_offset_start = pos
        summary = b"".join(parts) + b"".join(offsets)
        self._emit(summary)
        self._emit(mf.footer_and_magic(summary_start, summary_offset_start, summary))
