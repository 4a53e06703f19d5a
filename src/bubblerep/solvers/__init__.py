"""Solvers: the RKCK45 core, its CPU and CUDA batch drivers, and the SciPy reference."""
