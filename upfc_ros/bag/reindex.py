"""Rebuild a complete bag from what a killed recorder left: ``upfc-ros bag reindex BAG``.

After a SIGKILL (or a full disk) an ``.mcap`` file has no summary and no footer and the
bag directory has no ``metadata.yaml``. :func:`reindex` reads every message that
reached the disk (:func:`upfc_ros.bag.reader.open_bag`), writes each file again as a
complete MCAP (same schemas, channels with their QoS and type hashes, messages in
order, summary and footer) and writes ``metadata.yaml``. A truncated original is kept
next to it as ``<file>.truncated``; complete files are rewritten unchanged in content.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from .reader import open_bag
from .writer import BagError, BagWriter, write_metadata


@dataclass(frozen=True)
class ReindexResult:
    """What :func:`reindex` did: messages kept, files rewritten, originals kept."""

    messages: int
    files: list[Path]
    kept_originals: list[Path]
    warnings: list[str]


def reindex(bagdir: str | Path, compression: str = "zstd") -> ReindexResult:
    """Rewrite the bag at ``bagdir`` as a complete bag; see the module docstring."""
    bagdir = Path(bagdir)
    if not bagdir.is_dir():
        raise BagError(f"{bagdir}: not a bag directory")
    meta = bagdir / "metadata.yaml"
    if meta.exists():
        meta.replace(bagdir / "metadata.yaml.old")  # it may list files that are incomplete
    bag = open_bag(bagdir)
    if not bag.messages:
        raise BagError(f"{bagdir}: no message could be read back; nothing to reindex")
    work = bagdir.parent / f".{bagdir.name}.reindex"
    if work.exists():
        shutil.rmtree(work)
    out = work / bagdir.name
    writer = BagWriter(out, compression=compression, min_free=0)
    by_file: dict[int, list] = {}
    for m in bag.messages:
        by_file.setdefault(m.file, []).append(m)
    for i in range(len(bag.files)):
        if i:
            writer.split()
        for m in by_file.get(i, []):
            if m.topic not in writer.topics:
                t = bag.topics[m.topic]
                writer.add_topic(t.name, t.type, t.qos, t.type_hash, definition=t.definition)
            writer.write(m.topic, m.data, m.log_time, m.publish_time, m.sequence)
    writer.close()
    kept, files = [], []
    truncated = {w.split(":", 1)[0] for w in bag.warnings}
    for src, new in zip(bag.files, [out / f.path for f in writer.files]):
        dst = src.with_name(new.name)
        if str(src) in truncated:
            kept.append(src.with_name(src.name + ".truncated"))
            src.replace(kept[-1])
        elif src != dst:
            src.unlink()  # rewritten under the recorder's file name
        new.replace(dst)
        files.append(dst)
    metadata = writer.metadata()
    write_metadata(bagdir, metadata)
    (bagdir / "metadata.yaml.old").unlink(missing_ok=True)
    shutil.rmtree(work)
    return ReindexResult(len(bag.messages), files, kept, bag.warnings)
