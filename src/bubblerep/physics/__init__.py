"""Physics: the dimensionless bubble model (numba) and, later, linear theory."""
