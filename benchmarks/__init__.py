"""Measured comparisons, each writing a JSON record in benchmarks/results/.

Run one as ``python -m benchmarks.NAME`` from the repository root.
"""
