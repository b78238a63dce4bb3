"""Reading rosbag2/MCAP bags, complete or cut short.

:func:`open_bag` takes a bag directory (or one ``.mcap`` file) and reads every MCAP file
sequentially, record by record, so that a file that ends early (the recorder was
killed, the disk filled) yields every message of every chunk that reached the disk;
such a file is reported in :attr:`Bag.warnings` and :attr:`Bag.truncated` is set.
``metadata.yaml`` is read when there is one (it lists the files and the QoS); without
it the ``.mcap`` files of the directory are read in name order.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import struct

import yaml
from mcap.exceptions import McapError
from mcap.records import Channel, Footer, Header, Message, Schema
from mcap.stream_reader import StreamReader

from .writer import BagError, TopicInfo


@dataclass(frozen=True)
class RawMessage:
    """One serialized message as stored: topic, times (ns since the epoch), CDR bytes."""

    topic: str
    log_time: int
    publish_time: int
    sequence: int
    data: bytes
    file: int = 0  # index of the file in Bag.files


@dataclass
class Bag:
    """What a bag holds; see :func:`open_bag`."""

    path: Path
    files: list[Path]
    topics: dict[str, TopicInfo]
    definitions: dict[str, str]  # type -> full ros2msg definition (the schema text)
    messages: list[RawMessage]
    profiles: list[str]
    metadata: dict[str, Any] | None
    warnings: list[str] = field(default_factory=list)
    complete_files: int = 0

    @property
    def truncated(self) -> bool:
        return self.complete_files < len(self.files)

    def select(self, topic: str) -> list[RawMessage]:
        return [m for m in self.messages if m.topic == topic]

    @property
    def start_ns(self) -> int:
        return min((m.log_time for m in self.messages), default=0)

    @property
    def end_ns(self) -> int:
        return max((m.log_time for m in self.messages), default=0)


def bag_files(path: Path) -> tuple[list[Path], dict[str, Any] | None]:
    """The MCAP files of a bag directory (from ``metadata.yaml`` when present)."""
    path = Path(path)
    if path.is_file():
        return [path], None
    if not path.is_dir():
        raise BagError(f"{path}: no such bag (expected a bag directory or an .mcap file)")
    meta_path = path / "metadata.yaml"
    if meta_path.is_file():
        try:
            meta = yaml.safe_load(meta_path.read_text())["rosbag2_bagfile_information"]
            files = [path / f for f in meta["relative_file_paths"]]
        except (yaml.YAMLError, KeyError, TypeError) as exc:
            raise BagError(f"{meta_path}: not a rosbag2 metadata file ({exc!r}); remove it and run "
                           f"`upfc-ros bag reindex {path}` to rebuild it") from None
        missing = [str(f) for f in files if not f.is_file()]
        if missing:
            raise BagError(f"{meta_path} lists files that do not exist: {', '.join(missing)}")
        return files, meta
    files = sorted(path.glob("*.mcap"), key=_file_order)
    if not files:
        raise BagError(f"{path}: neither metadata.yaml nor any .mcap file; not a bag directory")
    return files, None


def _file_order(p: Path) -> tuple[str, int]:
    stem, _, idx = p.stem.rpartition("_")
    return (stem, int(idx)) if idx.isdigit() else (p.stem, 0)


def open_bag(path: str | Path) -> Bag:
    """Read the whole bag at ``path`` into memory (see the module docstring)."""
    path = Path(path)
    files, meta = bag_files(path)
    qos = {}
    if meta:
        for t in meta.get("topics_with_message_count", []):
            tm = t["topic_metadata"]
            qos[tm["name"]] = tm.get("offered_qos_profiles", [])
    bag = Bag(path=path, files=files, topics={}, definitions={}, messages=[], profiles=[], metadata=meta)
    for i, f in enumerate(files):
        _read_file(f, i, bag, qos)
    bag.messages.sort(key=lambda m: m.log_time)
    if meta and not bag.truncated:
        expected = int(meta.get("message_count", len(bag.messages)))
        if expected != len(bag.messages):
            bag.warnings.append(f"{path}/metadata.yaml counts {expected} messages, the files hold "
                                f"{len(bag.messages)}")
    return bag


def _read_file(f: Path, index: int, bag: Bag, qos: dict[str, Any]) -> None:
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    complete = False
    error = "the file ends without an MCAP footer"
    with open(f, "rb") as stream:
        try:
            for rec in StreamReader(stream).records:
                if isinstance(rec, Header):
                    bag.profiles.append(rec.profile)
                elif isinstance(rec, Schema):
                    schemas[rec.id] = rec
                    bag.definitions.setdefault(rec.name, rec.data.decode())
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                    if rec.topic not in bag.topics:
                        schema = schemas.get(rec.schema_id)
                        meta_qos = rec.metadata.get("offered_qos_profiles")
                        bag.topics[rec.topic] = TopicInfo(
                            rec.topic, schema.name if schema else "",
                            qos.get(rec.topic) or (yaml.safe_load(meta_qos) if meta_qos else []),
                            rec.metadata.get("topic_type_hash", ""),
                            definition=schema.data.decode() if schema else "")
                elif isinstance(rec, Message):
                    ch = channels.get(rec.channel_id)
                    if ch is None:
                        raise McapError(f"message on unknown channel {rec.channel_id}")
                    bag.messages.append(RawMessage(ch.topic, rec.log_time, rec.publish_time,
                                                   rec.sequence, bytes(rec.data), index))
                    bag.topics[ch.topic].count += 1
                elif isinstance(rec, Footer):
                    complete = True
        except (McapError, EOFError, ValueError, OSError, struct.error) as exc:
            error = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            error = "a record is cut off" if isinstance(exc, struct.error) else error
    if not complete:
        bag.warnings.append(f"{f}: truncated ({error}): the recording was cut short; the messages "
                            f"up to the last complete chunk were read. `upfc-ros bag reindex "
                            f"{f.parent}` rewrites it as a complete bag")
    else:
        bag.complete_files += 1

