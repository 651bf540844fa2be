"""tqdm progress bars that suit a log file.

On a terminal: tqdm as usual. Otherwise (a log, a pipe, CI) every refresh becomes one
plain line, at most one every `PLAIN_INTERVAL_S` seconds, instead of a wall of carriage
returns. Every progress bar of the project goes through `progress`.
"""
import sys

from tqdm import tqdm

PLAIN_INTERVAL_S = 10.0


class _LineWriter:
    """File-like for tqdm: each status refresh is written as one line without '\\r'."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text):
        line = text.replace("\r", "").rstrip()
        if line:
            self.stream.write(line + "\n")

    def flush(self):
        self.stream.flush()


def is_terminal(stream):
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty and isatty())
    except ValueError:  # a closed stream
        return False


def progress(iterable=None, **kwargs):
    """tqdm(iterable, **kwargs) on a terminal; plain periodic lines elsewhere."""
    stream = kwargs.pop("file", None) or sys.stderr
    if is_terminal(stream):
        return tqdm(iterable, file=stream, **kwargs)
    kwargs["mininterval"] = max(kwargs.get("mininterval", 0.0), PLAIN_INTERVAL_S)
    kwargs["leave"] = True  # the closing line carries the totals
    return tqdm(iterable, file=_LineWriter(stream), ascii=True, **kwargs)
