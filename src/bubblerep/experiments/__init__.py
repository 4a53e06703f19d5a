"""Experiments: one sub-package per pipeline stage, named as its rules file (bubblerep/bookkeeping/stages.py),
each function returning an xarray Dataset. Empty on purpose: importing one stage imports no other."""
