"""Solvers: one cycle loop (core.py) over two adaptive Runge-Kutta steps (RKCK45 in rkck.py, DOP853 in dop853.py),
its CPU and CUDA batch drivers, and the SciPy reference."""
