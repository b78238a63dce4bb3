"""``upfc-ros replay BAG``: the replay node (:mod:`upfc_ros.nodes.replay`) in this process."""

from __future__ import annotations

import argparse
import sys


def register(sub: argparse._SubParsersAction) -> None:
    from ..nodes.replay import add_arguments

    p = sub.add_parser("replay", help="republish a bag on its topics with /clock",
                       description="Replay a bag: republish its messages on their original topics "
                                   "and types, paced to the recorded time divided by --rate, with "
                                   "/clock; waits for subscribers first and loses no message.")
    add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..nodes.replay import replay

    return replay(args, [sys.argv[0]])
