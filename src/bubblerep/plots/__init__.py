"""Plots: one module per figure, NetCDF Dataset in, matplotlib Figure out (no physics computed here)."""
