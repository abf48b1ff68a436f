"""The generic co-simulation engine: it steps components and moves values along connections.

It knows no exoskeleton and imports neither :mod:`controller` nor :mod:`plant_fmu` (an
``import-linter`` contract in ``pyproject.toml`` checks it). Modules:

- :mod:`.variables`, :mod:`.component`, :mod:`.connections`: scalar variables, the component
  protocol (FMU or in-process Python) and checked ``"a.y[1]" -> "b.u[1]"`` connections.
- :mod:`.master`: the fixed-step master (Gauss–Seidel or Jacobi), :mod:`.recording`,
  :mod:`.interrupt` (Ctrl-C / SIGTERM between steps).
- :mod:`.fmu_component`, :mod:`.fmu_archive`: FMU loading with fmpy and the archive checks.
- :mod:`.sweep`: sweep specs, distributions, the result table and Dask clusters.
"""

__all__: list[str] = []
