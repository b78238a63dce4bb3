"""``upfc-ros bag info|reindex BAG``: what a bag holds; complete a bag cut short."""

from __future__ import annotations

import argparse
import datetime as _dt
import sys
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bag", help="inspect or repair a recorded bag",
                       description="Inspect a rosbag2/MCAP bag (info) or rebuild a complete bag "
                                   "from one whose recorder was killed (reindex).")
    bsub = p.add_subparsers(dest="bag_command", metavar="ACTION", required=True)
    i = bsub.add_parser("info", help="files, duration, topics with types, counts and QoS",
                        description="Print the files (size, complete or truncated), start time, "
                                    "duration and the topics with type, message count, rate, "
                                    "type hash and offered QoS of a bag.")
    i.add_argument("bag", metavar="BAG", help="bag directory (or one .mcap file)")
    i.set_defaults(func=run)
    r = bsub.add_parser("reindex", help="rebuild a complete MCAP + metadata.yaml from a truncated bag",
                        description="Read every message that reached the disk, rewrite each .mcap "
                                    "as a complete file (summary, footer) and write metadata.yaml; "
                                    "a truncated original is kept as <file>.truncated.")
    r.add_argument("bag", metavar="BAG", help="bag directory")
    r.add_argument("--compression", choices=("zstd", "lz4", "none"), default="zstd",
                   help="chunk compression of the rewritten files (default zstd)")
    r.set_defaults(func=run)


def info_text(path: str | Path) -> str:
    """The text ``upfc-ros bag info`` prints."""
    from ..bag.reader import open_bag

    bag = open_bag(path)
    dur = (bag.end_ns - bag.start_ns) / 1e9
    start = _dt.datetime.fromtimestamp(bag.start_ns / 1e9, _dt.timezone.utc).isoformat(timespec="milliseconds")
    lines = [f"bag: {bag.path}", f"profile: {', '.join(sorted(set(bag.profiles))) or '?'}; "
             f"metadata.yaml: {'yes' if bag.metadata else 'missing'}",
             f"files: {len(bag.files)}"]
    complete = {str(f) for f in bag.files} - {w.split(':', 1)[0] for w in bag.warnings}
    for f in bag.files:
        state = "complete" if str(f) in complete else "TRUNCATED"
        lines.append(f"  {f.name}: {f.stat().st_size / 1e6:.3f} MB, {state}")
    lines.append(f"start: {start} ({bag.start_ns} ns since the epoch)")
    lines.append(f"duration: {dur:.3f} s; messages: {len(bag.messages)}")
    lines.append("topics:")
    width = max((len(t) for t in bag.topics), default=0)
    for name, t in sorted(bag.topics.items()):
        rate = t.count / dur if dur > 0 else 0.0
        rel = ",".join(sorted({q.get("reliability", "?") for q in t.qos})) or "?"
        lines.append(f"  {name:<{width}}  {t.type:<36} {t.count:>8} msgs {rate:>9.1f} Hz  "
                     f"qos {rel:<14} {t.type_hash[:20]}...")
    for w in bag.warnings:
        lines.append(f"warning: {w}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from ..bag.reindex import reindex
    from ..bag.writer import BagError

    try:
        if args.bag_command == "info":
            print(info_text(args.bag))
        else:
            res = reindex(args.bag, compression=args.compression)
            for w in res.warnings:
                print(f"read: {w}")
            print(f"reindexed {args.bag}: {res.messages} messages in "
                  f"{', '.join(f.name for f in res.files)}; metadata.yaml written"
                  + (f"; originals kept as {', '.join(p.name for p in res.kept_originals)}"
                     if res.kept_originals else ""))
    except BagError as exc:
        print(f"upfc-ros bag {args.bag_command}: error: {exc}", file=sys.stderr)
        return 2
    return 0
