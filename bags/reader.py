"""Read rosbag2 MCAP bags: topics, raw messages (CDR bytes) and decoded messages.

``BagReader`` opens a bag directory (``metadata.yaml`` + its files) or a bare ``.mcap``. It
uses the file's summary (schemas, channels, statistics, chunk index) and reads chunk by chunk,
checking every CRC; a file without footer (killed writer) raises BagIncompleteError naming
``nutshell bag recover``. Files written by any MCAP writer work, chunked or not.
Messages come out in file order (chunk by chunk), which for recorded bags is receive order.
"""

from __future__ import annotations

import os
import struct
import zlib
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any, BinaryIO, NamedTuple

from bags import mcap_format as mf
from bags.errors import (
    BagCorruptError,
    BagError,
    BagFormatError,
    BagIncompleteError,
    BagTopicError,
)
from bags.metadata import (
    MCAP_RECORD_NAME,
    ROS_DISTRO_KEY,
    SERIALIZED_METADATA_KEY,
    QosProfile,
    load_metadata,
    load_serialized_metadata,
    parse_qos_profiles,
)
from bags.schema import register_schema, typestore

_FOOTER_SIZE = 9 + 20
_MSG = mf.MESSAGE_FIELDS
_HEAD = struct.Struct("<BQ")
_ID_LOG = struct.Struct("<H4xQ")  # channel id, (sequence), log time

ProgressCallback = Callable[[int, int], None]  # (bytes done, bytes total)


class RawMessage(NamedTuple):
    """One message as stored: ROS topic, receive and send time [ns], CDR bytes."""

    topic: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes


@dataclass
class TopicSummary:
    """A topic of a bag: name, ROS type, schema, QoS, type hash and message count."""

    name: str
    type: str
    schema_encoding: str
    schema_text: str
    message_encoding: str
    qos: list[QosProfile] = field(default_factory=list)
    type_hash: str = ""
    message_count: int = 0
    channel_ids: list[int] = field(default_factory=list)


@dataclass
class FileSummary:
    """What one storage file holds (from its summary, or from a full scan)."""

    path: Path
    size: int
    profile: str = ""
    library: str = ""
    compression: set[str] = field(default_factory=set)
    chunk_count: int = 0
    message_count: int = 0
    start_ns: int = 0
    end_ns: int = 0
    channel_counts: dict[int, int] = field(default_factory=dict)


class _McapFile:
    """One MCAP file: summary on open, chunk-by-chunk message iteration."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.where = str(path)
        try:
            self.stream: BinaryIO = open(path, "rb")  # noqa: SIM115
        except OSError as exc:
            raise BagError(f"cannot open {self.where}: {exc.strerror}") from exc
        self.size = os.fstat(self.stream.fileno()).st_size
        self.schemas: dict[int, mf.SchemaRecord] = {}
        self.channels: dict[int, mf.ChannelRecord] = {}
        self.chunk_indexes: list[mf.ChunkIndex] = []
        self.metadata: dict[str, dict[str, str]] = {}
        self.summary = FileSummary(path, self.size)
        self._indexed = False
        self._open()

    def close(self) -> None:
        self.stream.close()

    # ---------------------------------------------------------- opening

    def _read_at(self, offset: int, size: int) -> bytes:
        self.stream.seek(offset)
        data = self.stream.read(size)
        if len(data) != size:
            raise BagIncompleteError(f"{self.where}: file ends at byte {offset + len(data)}")
        return data

    def _open(self) -> None:
        head = self.stream.read(len(mf.MAGIC))
        if head != mf.MAGIC:
            raise BagFormatError(f"{self.where}: not an MCAP file (magic {head!r})")
        op, length = _HEAD.unpack(self._read_at(8, 9))
        if op != mf.OP_HEADER:
            raise BagFormatError(f"{self.where}: first record is {op:#x}, not a Header")
        c = mf.Cursor(self._read_at(17, length), f"{self.where}: header")
        self.summary.profile = c.string()
        self.summary.library = c.string()
        if (
            self.size < 8 + 9 + length + _FOOTER_SIZE + 8
            or self._read_at(self.size - 8, 8) != mf.MAGIC
        ):
            raise BagIncompleteError(
                f"{self.where}: file is incomplete (no footer / closing magic): the writer was "
                f"killed or the file truncated; run `nutshell bag recover` on the bag"
            )
        footer = self._read_at(self.size - 8 - _FOOTER_SIZE, _FOOTER_SIZE)
        op, length = _HEAD.unpack_from(footer)
        if op != mf.OP_FOOTER or length != 20:
            raise BagFormatError(f"{self.where}: no Footer record before the closing magic")
        summary_start, _summary_offset_start, crc = struct.unpack_from("<QQI", footer, 9)
        if summary_start == 0:
            self._scan_all()
            return
        footer_start = self.size - 8 - _FOOTER_SIZE
        if not 0 < summary_start <= footer_start:
            raise BagFormatError(f"{self.where}: summary start {summary_start} is out of range")
        summary = self._read_at(summary_start, footer_start - summary_start)
        if crc != 0:
            computed = zlib.crc32(footer[:25], zlib.crc32(summary))
            if computed != crc:
                raise BagCorruptError(
                    f"{self.where}: summary CRC mismatch (computed {computed:#010x}, "
                    f"recorded {crc:#010x})"
                )
        stats: mf.Statistics | None = None
        metadata_indexes: list[tuple[int, int]] = []
        pos = 0
        while pos < len(summary):
            if pos + 9 > len(summary):
                raise BagFormatError(f"{self.where}: summary record cut at byte {pos}")
            op, length = _HEAD.unpack_from(summary, pos)
            body = summary[pos + 9 : pos + 9 + length]
            where = f"{self.where}: summary record at byte {summary_start + pos}"
            if len(body) != length:
                raise BagFormatError(f"{where} runs past the summary")
            if op == mf.OP_SCHEMA:
                sc = mf.parse_schema(body, where)
                self.schemas[sc.id] = sc
            elif op == mf.OP_CHANNEL:
                ch = mf.parse_channel(body, where)
                self.channels[ch.id] = ch
            elif op == mf.OP_STATISTICS:
                stats = mf.parse_statistics(body, where)
            elif op == mf.OP_CHUNK_INDEX:
                self.chunk_indexes.append(_parse_chunk_index(body, where))
            elif op == mf.OP_METADATA_INDEX:
                c = mf.Cursor(body, where)
                metadata_indexes.append((c.u64(), c.u64()))
            pos += 9 + length
        if not self.chunk_indexes or stats is None:
            self._scan_all()
            return
        self._indexed = True
        self.chunk_indexes.sort(key=lambda ci: ci.offset)
        fs = self.summary
        fs.chunk_count = len(self.chunk_indexes)
        fs.compression = {ci.compression or "none" for ci in self.chunk_indexes}
        fs.message_count = stats.message_count
        fs.start_ns, fs.end_ns = stats.start_ns, stats.end_ns
        fs.channel_counts = dict(stats.channel_message_counts)
        self._read_metadata_records(metadata_indexes)

    def _read_metadata_records(self, indexes: list[tuple[int, int]]) -> None:
        """The metadata records the summary indexes, merged by name, later values winning.

        rosbag2 reads every ``rosbag2`` record in this way (``MCAPStorage::read_metadata``):
        the one written at close overrides the one written at open.
        """
        for offset, length in indexes:
            raw = self._read_at(offset, length)
            op, size = _HEAD.unpack_from(raw)
            if op != mf.OP_METADATA or size != length - 9:
                raise BagFormatError(f"{self.where}: metadata index points at no metadata record")
            name, mapping = mf.parse_metadata(raw[9:], self.where)
            self.metadata.setdefault(name, {}).update(mapping)

    def _scan_all(self) -> None:
        """No usable summary: learn everything from one pass over the records."""
        s = self.summary
        counts: dict[int, int] = {}
        first = True
        for rec in mf.scan(self.stream, self.where, lenient_tail=False):
            if rec.opcode == mf.OP_SCHEMA:
                sc = mf.parse_schema(rec.body, self.where)
                self.schemas[sc.id] = sc
            elif rec.opcode == mf.OP_CHANNEL:
                ch = mf.parse_channel(rec.body, self.where)
                self.channels[ch.id] = ch
            elif rec.opcode == mf.OP_METADATA:
                name, mapping = mf.parse_metadata(rec.body, self.where)
                self.metadata.setdefault(name, {}).update(mapping)
            elif rec.opcode in (mf.OP_CHUNK, mf.OP_MESSAGE):
                if rec.opcode == mf.OP_CHUNK:
                    s.chunk_count += 1
                    chunk = mf.parse_chunk(rec.body, rec.offset, 9 + len(rec.body))
                    s.compression.add(chunk.compression or "none")
                for m in self._records(rec):
                    counts[m[0]] = counts.get(m[0], 0) + 1
                    if first:
                        s.start_ns = s.end_ns = m[1]
                        first = False
                    s.start_ns = min(s.start_ns, m[1])
                    s.end_ns = max(s.end_ns, m[1])
            elif rec.opcode == mf.OP_DATA_END:
                break
        s.channel_counts = counts
        s.message_count = sum(counts.values())

    # ---------------------------------------------------------- messages

    def _records(self, rec: mf.ScannedRecord) -> Iterator[tuple[int, int, int, bytes]]:
        """(channel, log, publish, data) of a top-level Message or every Message of a Chunk."""
        if rec.opcode == mf.OP_MESSAGE:
            cid, _seq, log, pub = _MSG.unpack_from(rec.body)
            yield cid, log, pub, rec.body[22:]
            return
        chunk = mf.parse_chunk(rec.body, rec.offset, 9 + len(rec.body))
        data = mf.decompress_chunk(chunk)
        yield from self._chunk_messages(data, f"{self.where}: chunk at byte {rec.offset}")

    def _chunk_messages(self, data: bytes, where: str) -> Iterator[tuple[int, int, int, bytes]]:
        pos = 0
        n = len(data)
        unpack_head = _HEAD.unpack_from
        unpack_msg = _MSG.unpack_from
        while pos < n:
            if pos + 9 > n:
                raise BagCorruptError(f"{where}: record header cut at byte {pos}")
            op, length = unpack_head(data, pos)
            stop = pos + 9 + length
            if stop > n:
                raise BagCorruptError(f"{where}: record at byte {pos} runs past the chunk end")
            if op == mf.OP_MESSAGE:
                cid, _seq, log, pub = unpack_msg(data, pos + 9)
                yield cid, log, pub, data[pos + 31 : stop]
            elif op == mf.OP_SCHEMA:
                sc = mf.parse_schema(data[pos + 9 : stop], where)
                self.schemas.setdefault(sc.id, sc)
            elif op == mf.OP_CHANNEL:
                ch = mf.parse_channel(data[pos + 9 : stop], where)
                self.channels.setdefault(ch.id, ch)
            pos = stop

    def payloads(
        self,
        channel_ids: set[int],
        payloads: list[bytes],
        times: list[int],
        progress: ProgressCallback | None = None,
    ) -> None:
        """Append the data and receive time of every message on ``channel_ids`` (fast path)."""
        if not self._indexed:
            for _cid, log, _pub, data in self.messages(channel_ids, progress):
                payloads.append(data)
                times.append(log)
            return
        unpack_head = _HEAD.unpack_from
        unpack_id_log = _ID_LOG.unpack_from
        add_data = payloads.append
        add_time = times.append
        total = sum(ci.length for ci in self.chunk_indexes)
        done = 0
        for ci in self.chunk_indexes:
            done += ci.length
            if progress is not None:
                progress(done, total)
            if ci.message_index_offsets and not (channel_ids & ci.message_index_offsets.keys()):
                continue
            raw = self._read_at(ci.offset, ci.length)
            op, length = unpack_head(raw)
            if op != mf.OP_CHUNK or length != ci.length - 9:
                raise BagFormatError(f"{self.where}: chunk index points at no chunk ({ci.offset})")
            data = mf.decompress_chunk(mf.parse_chunk(memoryview(raw)[9:], ci.offset, ci.length))
            pos = 0
            n = len(data)
            while pos < n:
                op, length = unpack_head(data, pos)
                stop = pos + 9 + length
                if op == 5:
                    cid, log = unpack_id_log(data, pos + 9)
                    if cid in channel_ids:
                        add_data(data[pos + 31 : stop])
                        add_time(log)
                pos = stop
            if pos != n:
                raise BagCorruptError(f"{self.where}: chunk at byte {ci.offset}: last record cut")

    def messages(
        self, channel_ids: set[int] | None, progress: ProgressCallback | None
    ) -> Iterator[tuple[int, int, int, bytes]]:
        if not self._indexed:
            for rec in mf.scan(self.stream, self.where, lenient_tail=False):
                if rec.opcode in (mf.OP_CHUNK, mf.OP_MESSAGE):
                    for m in self._records(rec):
                        if channel_ids is None or m[0] in channel_ids:
                            yield m
                    if progress is not None:
                        progress(rec.offset, self.size)
                elif rec.opcode == mf.OP_DATA_END:
                    break
            return
        total = sum(ci.length for ci in self.chunk_indexes)
        done = 0
        for ci in self.chunk_indexes:
            if (
                channel_ids is not None
                and ci.message_index_offsets
                and not (channel_ids & ci.message_index_offsets.keys())
            ):
                done += ci.length
                continue
            raw = self._read_at(ci.offset, ci.length)
            op, length = _HEAD.unpack_from(raw)
            if op != mf.OP_CHUNK or length != ci.length - 9:
                raise BagFormatError(f"{self.where}: chunk index points at no chunk ({ci.offset})")
            chunk = mf.parse_chunk(memoryview(raw)[9:], ci.offset, ci.length)
            data = mf.decompress_chunk(chunk)
            for m in self._chunk_messages(data, f"{self.where}: chunk at byte {ci.offset}"):
                if channel_ids is None or m[0] in channel_ids:
                    yield m
            done += ci.length
            if progress is not None:
                progress(done, total)


def _parse_chunk_index(body: bytes, where: str) -> mf.ChunkIndex:
    c = mf.Cursor(body, where)
    start, end, offset, length = c.u64(), c.u64(), c.u64(), c.u64()
    n = c.u32()
    stop = c.pos + n
    offsets: dict[int, int] = {}
    while c.pos < stop:
        cid = c.u16()
        offsets[cid] = c.u64()
    index_length = c.u64()
    compression = c.string()
    return mf.ChunkIndex(
        start, end, offset, length, offsets, index_length, compression, c.u64(), c.u64()
    )


def bag_files(path: str | os.PathLike[str]) -> tuple[list[Path], dict[str, Any] | None]:
    """The storage files of a bag (directory or bare .mcap) and its metadata.yaml, if any."""
    p = Path(path)
    if p.is_file():
        return [p], None
    if not p.is_dir():
        raise BagError(f"bag {str(p)!r} does not exist")
    meta_path = p / "metadata.yaml"
    if not meta_path.is_file():
        mcaps = sorted(p.glob("*.mcap"))
        if not mcaps:
            raise BagError(f"bag {str(p)!r} has no metadata.yaml and no .mcap file")
        raise BagIncompleteError(
            f"bag {str(p)!r} has no metadata.yaml (the recorder did not finish); "
            f"run `nutshell bag recover {p}`"
        )
    meta = load_metadata(meta_path.read_text())
    if meta.get("storage_identifier") != "mcap":
        raise BagFormatError(
            f"bag {str(p)!r}: storage {meta.get('storage_identifier')!r} is not supported (mcap)"
        )
    files = [p / str(rel) for rel in meta.get("relative_file_paths", [])]
    if not files:
        raise BagFormatError(f"bag {str(p)!r}: metadata.yaml lists no relative_file_paths")
    for f in files:
        if not f.is_file():
            raise BagError(f"bag {str(p)!r}: file {f.name!r} listed in metadata.yaml is missing")
    return files, meta


class BagReader:
    """An open bag. Use as a context manager (or call ``close()``).

    ``progress(done, total)`` [bytes of chunks] is called as reads advance (a progress bar).
    """

    def __init__(
        self, path: str | os.PathLike[str], progress: ProgressCallback | None = None
    ) -> None:
        self.path = Path(path)
        self.progress = progress  # used by every read that is not given its own callback
        paths, self.metadata = bag_files(path)
        self._files: list[_McapFile] = []
        try:
            for fp in paths:
                self._files.append(_McapFile(fp))
        except BaseException:
            self.close()
            raise
        self.topics: dict[str, TopicSummary] = {}
        self._channel_topic: list[dict[int, str]] = []
        for f in self._files:
            if f.summary.profile != "ros2":
                raise BagFormatError(f"{f.where}: MCAP profile {f.summary.profile!r} is not 'ros2'")
            mapping: dict[int, str] = {}
            for ch in f.channels.values():
                mapping[ch.id] = ch.topic
                t = self.topics.get(ch.topic)
                if t is None:
                    sc = f.schemas.get(ch.schema_id)
                    if sc is None:
                        raise BagFormatError(
                            f"{f.where}: channel {ch.topic!r} has no schema (id {ch.schema_id})"
                        )
                    qos_text = ch.metadata.get("offered_qos_profiles", "")
                    t = self.topics[ch.topic] = TopicSummary(
                        name=ch.topic,
                        type=sc.name,
                        schema_encoding=sc.encoding,
                        schema_text=sc.data.decode(errors="replace"),
                        message_encoding=ch.message_encoding,
                        qos=parse_qos_profiles(qos_text),
                        type_hash=ch.metadata.get("topic_type_hash", ""),
                    )
                t.channel_ids.append(ch.id)
                t.message_count += f.summary.channel_counts.get(ch.id, 0)
            self._channel_topic.append(mapping)
        self._store: Any = None

    # ------------------------------------------------------------ summary

    @property
    def files(self) -> list[FileSummary]:
        return [f.summary for f in self._files]

    @property
    def message_count(self) -> int:
        return sum(f.summary.message_count for f in self._files)

    @property
    def start_ns(self) -> int:
        return min((f.summary.start_ns for f in self._files if f.summary.message_count), default=0)

    @property
    def end_ns(self) -> int:
        return max((f.summary.end_ns for f in self._files if f.summary.message_count), default=0)

    @property
    def serialized_metadata(self) -> str:
        """The YAML of the last ``rosbag2`` metadata record in the files ('' if none)."""
        for f in reversed(self._files):
            text = f.metadata.get(MCAP_RECORD_NAME, {}).get(SERIALIZED_METADATA_KEY, "")
            if text:
                return text
        return ""

    @property
    def storage_metadata(self) -> dict[str, Any] | None:
        """The BagMetadata document of the last ``rosbag2`` record (None if there is none).

        Bare, as rosbag2 (Jazzy) and we write it, or wrapped in ``rosbag2_bagfile_information``
        as our writer did before; Humble and Iron bags have no document (None). Raises
        BagFormatError when the record's text is not such a document.
        """
        text = self.serialized_metadata
        return load_serialized_metadata(text) if text else None

    @property
    def ros_distro(self) -> str:
        """The recording's ROS distro ('' if unknown).

        From ``metadata.yaml``, else from the MCAP ``rosbag2`` record: the document's
        ``ros_distro``, or the ``ROS_DISTRO`` key of Humble and Iron bags.
        """
        distro = str((self.metadata or {}).get("ros_distro") or "")
        if distro:
            return distro
        try:
            distro = str((self.storage_metadata or {}).get("ros_distro") or "")
        except BagFormatError:
            distro = ""
        if distro:
            return distro
        for f in reversed(self._files):
            distro = f.metadata.get(MCAP_RECORD_NAME, {}).get(ROS_DISTRO_KEY, "")
            if distro:
                return distro
        return ""

    def topic(self, name: str) -> TopicSummary:
        """The topic ``name``; raises BagTopicError if the bag does not have it."""
        t = self.topics.get(name)
        if t is None:
            raise BagTopicError(
                f"bag {str(self.path)!r} has no topic {name!r} ({sorted(self.topics)})"
            )
        return t

    # ------------------------------------------------------------ messages

    def messages(
        self, topics: Iterable[str] | None = None, progress: ProgressCallback | None = None
    ) -> Iterator[RawMessage]:
        """Every message (of ``topics``, if given) as stored, in file order."""
        wanted = None if topics is None else set(topics)
        progress = self.progress if progress is None else progress
        if wanted is not None:
            for name in wanted:
                self.topic(name)
        for f, mapping in zip(self._files, self._channel_topic, strict=True):
            ids = None if wanted is None else {c for c, t in mapping.items() if t in wanted}
            for cid, log, pub, data in f.messages(ids, progress):
                topic = mapping.get(cid)
                if topic is None:
                    topic = f.channels[cid].topic if cid in f.channels else None
                    if topic is None:
                        raise BagFormatError(f"{f.where}: message on unknown channel {cid}")
                yield RawMessage(topic, log, pub, data)

    def raw_payloads(self, topic: str) -> tuple[list[bytes], list[int]]:
        """All CDR payloads of ``topic`` and their receive times [ns], in file order."""
        self.topic(topic)
        payloads: list[bytes] = []
        times: list[int] = []
        for f, mapping in zip(self._files, self._channel_topic, strict=True):
            ids = {c for c, t in mapping.items() if t == topic}
            if ids:
                f.payloads(ids, payloads, times, self.progress)
        return payloads, times

    def typestore(self) -> Any:
        """A rosbags typestore that knows every type of this bag (Jazzy + the bag's schemas)."""
        if self._store is None:
            store = typestore()
            unknown = [t for t in self.topics.values() if t.type not in store.fielddefs]
            if unknown:
                from rosbags.typesys import Stores, get_typestore

                store = get_typestore(Stores.ROS2_JAZZY)
                for t in unknown:
                    register_schema(store, t.type, t.schema_encoding, t.schema_text)
            self._store = store
        return self._store

    def deserialize(self, message: RawMessage) -> Any:
        """The message decoded by rosbags (slow path; for fixed layouts see bags.columns)."""
        t = self.topic(message.topic)
        try:
            return self.typestore().deserialize_cdr(message.data, t.type)
        except Exception as exc:
            raise BagFormatError(
                f"message on {message.topic!r} at {message.log_time_ns} ns does not decode as "
                f"{t.type}: {exc}"
            ) from exc

    def close(self) -> None:
        for f in self._files:
            f.close()

    def __enter__(self) -> BagReader:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
