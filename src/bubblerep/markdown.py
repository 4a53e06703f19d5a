"""The one Markdown table writer every results table, record and reference page uses. Standard library only."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


def table_line(cells: Sequence[object]) -> str:
    """One row of a Markdown table: ``| a | b |``.

    Args:
        cells: the row's cells, each written with ``str``.

    Returns:
        the line, without its newline.
    """
    return "| " + " | ".join(str(cell) for cell in cells) + " |"


def table(header: Sequence[object], rows: Iterable[Sequence[object]]) -> str:
    """A Markdown table: the header, its separator, one line per row, each line ending in a newline.

    Args:
        header: the column names.
        rows: the rows, each as many cells as the header.

    Returns:
        the table's text.
    """
    lines = [table_line(header), "|" + "---|" * len(header), *(table_line(row) for row in rows)]
    return "\n".join(lines) + "\n"
