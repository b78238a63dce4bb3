"""Writing rosbag2 bags with MCAP storage: ``metadata.yaml`` plus ``.mcap`` file(s).

The layout is rosbag2's (format version 9), so that ``ros2 bag``, Foxglove and
``rosbags`` open our bags:

* a bag directory ``BAG/`` with ``metadata.yaml`` and ``BAG_0.mcap``, ``BAG_1.mcap``, ...
  (a new file when the current one passes the split size);
* each MCAP file has profile ``ros2``, one ``ros2msg`` schema per type holding the full
  definition (:func:`~upfc_ros.bag.typedefs.message_definition`), one ``cdr`` channel per
  topic whose metadata carries ``offered_qos_profiles`` (YAML) and ``topic_type_hash``
  (RIHS01), messages with ``log_time`` = receive time and ``publish_time`` = send time
  (ns since the epoch), zstd- or lz4-compressed chunks, and a ``rosbag2`` metadata
  record with the serialized bag metadata;
* chunks are kept small (256 KiB by default) and :meth:`BagWriter.flush` writes the
  open chunk to disk, so that after a crash (SIGKILL) everything up to the last flush
  can be read back and :func:`upfc_ros.bag.reindex.reindex` can complete the bag.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.writer import CompressionType, Writer

from .typedefs import message_definition

ROSBAG2_VERSION = 9
PROFILE = "ros2"
LIBRARY = "upfc_ros recorder (mcap python writer)"
COMPRESSIONS = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
INFINITE_NS = 2**63 - 1


class BagError(RuntimeError):
    """A bag cannot be written or read; the message names the path and what to do."""


@dataclass
class TopicInfo:
    """A topic of the bag: name, type, offered QoS profiles (rosbag2 v9 dicts), type hash."""

    name: str
    type: str
    qos: list[dict[str, Any]]
    type_hash: str
    count: int = 0
    definition: str = ""  # full ros2msg text; "" = from the installed interface files


@dataclass
class _FileStats:
    path: str
    start_ns: int = INFINITE_NS
    end_ns: int = 0
    count: int = 0


@dataclass
class BagWriter:
    """Write one rosbag2/MCAP bag directory; see the module docstring.

    ``split_size`` is in bytes (0: one file); ``chunk_size`` in bytes of uncompressed
    chunk content; ``min_free`` the free space (bytes) the file system must have at start.
    """

    bagdir: Path
    compression: str = "zstd"
    split_size: int = 0
    chunk_size: int = 256 * 1024
    min_free: int = 64 * 1024**2
    topics: dict[str, TopicInfo] = field(default_factory=dict)
    files: list[_FileStats] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.bagdir = Path(self.bagdir)
        if self.compression not in COMPRESSIONS:
            raise BagError(f"compression {self.compression!r}: choose one of {', '.join(COMPRESSIONS)}")
        if self.bagdir.exists() and (not self.bagdir.is_dir() or any(self.bagdir.iterdir())):
            raise BagError(f"{self.bagdir}: exists and is not an empty directory; "
                           f"choose a new bag directory (a bag is never overwritten)")
        try:
            self.bagdir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise BagError(f"cannot create the bag directory {self.bagdir}: {exc.strerror}; "
                           f"choose a writable location for --output") from None
        free = shutil.disk_usage(self.bagdir).free
        if free < self.min_free:
            raise BagError(f"{self.bagdir}: only {free / 1024**2:.1f} MB free on its file system, "
                           f"need at least {self.min_free / 1024**2:.0f} MB; free space or record elsewhere")
        self._stream = None
        self._mcap: Writer | None = None
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._open_file()

    # ------------------------------------------------------------------ files
    @property
    def current_path(self) -> Path:
        return self.bagdir / self.files[-1].path

    def _open_file(self) -> None:
        name = f"{self.bagdir.name}_{len(self.files)}.mcap"
        path = self.bagdir / name
        try:
            self._stream = open(path, "xb")
            self._mcap = Writer(self._stream, chunk_size=self.chunk_size,
                                compression=COMPRESSIONS[self.compression])
            self._mcap.start(profile=PROFILE, library=LIBRARY)
            self._stream.flush()
        except OSError as exc:
            raise BagError(f"cannot write {path}: {exc.strerror}; choose a writable location "
                           f"with free space for --output") from None
        self.files.append(_FileStats(name))
        self._schemas, self._channels = {}, {}
        for topic in self.topics.values():
            self._register(topic)

    def _register(self, topic: TopicInfo) -> None:
        assert self._mcap is not None
        if topic.type not in self._schemas:
            text = topic.definition or message_definition(topic.type)
            self._schemas[topic.type] = self._mcap.register_schema(
                name=topic.type, encoding="ros2msg", data=text.encode())
        self._channels[topic.name] = self._mcap.register_channel(
            topic=topic.name, message_encoding="cdr", schema_id=self._schemas[topic.type],
            metadata={"offered_qos_profiles": yaml.safe_dump(topic.qos, sort_keys=False).strip(),
                      "topic_type_hash": topic.type_hash})

    def _finish_file(self) -> None:
        assert self._mcap is not None and self._stream is not None
        self._mcap.add_metadata("rosbag2", {"serialized_metadata": yaml.safe_dump(
            self.metadata()["rosbag2_bagfile_information"], sort_keys=False)})
        self._mcap.finish()
        self._stream.close()
        self._mcap = self._stream = None

    # ------------------------------------------------------------------ API
    def add_topic(self, name: str, type_name: str, qos: list[dict[str, Any]], type_hash: str,
                  definition: str = "") -> None:
        """Declare a topic (once); its schema and channel go into every file from now on.
        ``definition`` is the full schema text (default: from the installed ``.msg`` files)."""
        if name in self.topics:
            raise BagError(f"topic {name} added twice to {self.bagdir}")
        self.topics[name] = TopicInfo(name, type_name, qos, type_hash, definition=definition)
        self._register(self.topics[name])

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int, sequence: int = 0) -> None:
        """Append one serialized (CDR) message of a declared topic."""
        assert self._mcap is not None
        self._mcap.add_message(self._channels[topic], log_time=log_time_ns, data=data,
                               publish_time=publish_time_ns, sequence=sequence & 0xFFFFFFFF)
        self.topics[topic].count += 1
        f = self.files[-1]
        f.count += 1
        f.start_ns = min(f.start_ns, log_time_ns)
        f.end_ns = max(f.end_ns, log_time_ns)
        if self.split_size and self._stream.tell() >= self.split_size:
            self.split()

    def split(self) -> None:
        """Finish the current file and continue in the next one."""
        self._finish_file()
        self._open_file()

    def flush(self) -> None:
        """Write the open chunk to the file and flush it to the OS (crash safety)."""
        if self._mcap is not None:
            self._mcap.flush()

    def bytes_written(self) -> int:
        """Bytes on disk so far, all files together."""
        return sum((self.bagdir / f.path).stat().st_size for f in self.files
                   if (self.bagdir / f.path).exists())

    def close(self) -> Path:
        """Finish the open file (summary, footer) and write ``metadata.yaml``; return its path."""
        if self._mcap is not None:
            self._finish_file()
        return write_metadata(self.bagdir, self.metadata())

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    def metadata(self) -> dict[str, Any]:
        """The content of ``metadata.yaml`` (rosbag2 format version 9)."""
        return bag_metadata(list(self.topics.values()),
                            [(f.path, f.start_ns, f.end_ns, f.count) for f in self.files])


def bag_metadata(topics: list[TopicInfo], files: list[tuple[str, int, int, int]]) -> dict[str, Any]:
    """rosbag2 v9 metadata for ``topics`` and ``files`` = ``(name, start ns, end ns, count)``.

    MCAP compresses chunks inside the file, so rosbag2's own (file/message) compression
    fields stay empty, as rosbag2 writes them for chunk-compressed MCAP.
    """
    used = [f for f in files if f[3] > 0]
    start = min((f[1] for f in used), default=0)
    end = max((f[2] for f in used), default=0)
    return {"rosbag2_bagfile_information": {
        "version": ROSBAG2_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": max(0, end - start)},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(f[3] for f in files),
        "topics_with_message_count": [
            {"topic_metadata": {"name": t.name, "type": t.type, "serialization_format": "cdr",
                                "offered_qos_profiles": t.qos, "type_description_hash": t.type_hash},
             "message_count": t.count} for t in topics],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [f[0] for f in files],
        "files": [{"path": f[0], "starting_time": {"nanoseconds_since_epoch": f[1] if f[3] else 0},
                   "duration": {"nanoseconds": max(0, f[2] - f[1]) if f[3] else 0},
                   "message_count": f[3]} for f in files],
        "custom_data": None,
        "ros_distro": os.environ.get("ROS_DISTRO", "kilted"),
    }}


def write_metadata(bagdir: Path, metadata: dict[str, Any]) -> Path:
    """Write ``metadata.yaml`` atomically (temporary file, then rename)."""
    path = Path(bagdir) / "metadata.yaml"
    tmp = path.with_suffix(".yaml.tmp")
    tmp.write_text(yaml.safe_dump(metadata, sort_keys=False))
    tmp.replace(path)
    return path


def qos_to_dict(qos: Any) -> dict[str, Any]:
    """An rclpy ``QoSProfile`` (as offered by a publisher) as a rosbag2 v9 QoS entry."""
    def dur(d: Any) -> dict[str, int]:
        ns = int(d.nanoseconds)
        return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}

    from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, ReliabilityPolicy

    def name(enum: Any, value: Any) -> str:
        return enum(int(value)).name.lower()

    return {"history": name(HistoryPolicy, qos.history), "depth": int(qos.depth),
            "reliability": name(ReliabilityPolicy, qos.reliability),
            "durability": name(DurabilityPolicy, qos.durability),
            "deadline": dur(qos.deadline), "lifespan": dur(qos.lifespan),
            "liveliness": name(LivelinessPolicy, qos.liveliness),
            "liveliness_lease_duration": dur(qos.liveliness_lease_duration),
            "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions)}
