"""The generic co-simulation engine: it steps components and moves values along connections.

It knows no exoskeleton and imports neither :mod:`controller` nor :mod:`plant_fmu` (an
``import-linter`` contract in ``pyproject.toml`` checks it). Modules:

- :mod:`.variables`, :mod:`.component`, :mod:`.connections`: scalar variables, the component
  protocol (FMU or in-process Python) and checked ``"a.y[1]" -> "b.u[1]"`` connections.
- :mod:`.master`: the fixed-step master, with :mod:`.config` (time grid, algorithm),
  :mod:`.coupling` (one tick of Gauss–Seidel or Jacobi), :mod:`.result`, :mod:`.recording`
  and :mod:`.interrupt` (Ctrl-C / SIGTERM between steps).
- :mod:`.fmi2`: the one FMI 2.0 host client and its status check; :mod:`.fmu_component`:
  an FMU behind the component protocol; :mod:`.fmu_archive`: the archive checks and safe
  extraction.
- :mod:`.files`: the atomic writer, strict JSON, TOML.
- :mod:`.sweep`: sweep specs, distributions, the result table and Dask clusters.
"""

__all__: list[str] = []
