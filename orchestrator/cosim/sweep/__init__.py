"""The generic part of sweeps: specs, distributions, result tables and Dask clusters."""

__all__: list[str] = []
