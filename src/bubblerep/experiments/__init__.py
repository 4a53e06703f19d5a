"""Experiments: each stage of the paper as a function returning an xarray Dataset."""
