#!/usr/bin/env python3
"""Writes the top README's rosrun session (the first code block under "## A session with
rosrun") from the session description, as `make demo` and `make experiment` start it;
--check only says whether the README matches (exit 1 when not)."""
import argparse
import sys
from pathlib import Path

from bag_experiment.session import ALL_STRATEGIES, session_nodes
from bagpick_session.description import rosrun_session

README = Path(__file__).resolve().parents[1] / "README.md"
HEADING = "## A session with rosrun"
README_TIME_SCALE = 1  # real time, as a user runs it


def session_lines():
    return rosrun_session(session_nodes(ALL_STRATEGIES, README_TIME_SCALE))


def block_span(text):
    """(start, end) offsets of the first fenced block's body after HEADING."""
    at = text.index(HEADING)
    start = text.index("```\n", at) + len("```\n")
    return start, text.index("```\n", start)


def with_session(text, lines):
    start, end = block_span(text)
    return text[:start] + "\n".join(lines) + "\n" + text[end:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--readme", type=Path, default=README)
    args = ap.parse_args()
    text = args.readme.read_text()
    new = with_session(text, session_lines())
    if args.check:
        if new != text:
            print(f"{args.readme}: the rosrun session differs from the description; run {Path(__file__).name}")
            return 1
        return 0
    args.readme.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
