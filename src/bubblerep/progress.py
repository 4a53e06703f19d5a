"""Progress bars that read well in a terminal and in a log file.

In an interactive terminal: tqdm's live bar. Written to a file or a pipe (a Snakemake rule's log):
one plain line per update, at most every ``LOG_INTERVAL_S`` seconds, instead of a stream of
carriage-return redraws.
"""

from __future__ import annotations

import sys

from tqdm.auto import tqdm

LOG_INTERVAL_S = 30.0


class _Lines:
    """A file for tqdm that turns each redraw into one line."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text: str) -> None:
        text = text.replace("\r", "").replace("\x1b[A", "").strip()
        if text:
            self.stream.write(text + "\n")

    def flush(self) -> None:
        self.stream.flush()


def progress_bar(*, total: int, desc: str, unit: str, disable: bool = False, initial: int = 0) -> tqdm:
    """A tqdm bar on stderr: live in a terminal, one line per ``LOG_INTERVAL_S`` in a log."""
    stream = sys.stderr
    if stream.isatty():
        return tqdm(total=total, initial=initial, desc=desc, unit=unit, disable=disable, leave=False, file=stream)
    return tqdm(total=total, initial=initial, desc=desc, unit=unit, disable=disable, file=_Lines(stream),
                mininterval=LOG_INTERVAL_S, maxinterval=LOG_INTERVAL_S, ascii=True, dynamic_ncols=False, ncols=100)
