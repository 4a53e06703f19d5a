"""Progress in a log file: one line per update, no carriage-return redraws."""

import io
import sys

from bubblerep import progress


def test_a_log_gets_plain_lines(monkeypatch):
    log = io.StringIO()
    monkeypatch.setattr(sys, "stderr", log)
    monkeypatch.setattr(progress, "LOG_INTERVAL_S", 0.0)
    bar = progress.progress_bar(total=3, desc="integrating", unit="cycle")
    for _ in range(3):
        bar.update(1)
    bar.close()
    text = log.getvalue()
    assert "\r" not in text and text.endswith("\n")
    lines = text.splitlines()
    assert len(lines) >= 2 and all(line.startswith("integrating") for line in lines)
    assert "3/3" in lines[-1]
