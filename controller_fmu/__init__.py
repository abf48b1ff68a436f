"""The walking controller as an FMI 2.0 Co-Simulation FMU (``dist/ExoController.fmu``).

Planned walking reference + stabiliser + one joint law (paper §3-§4), chosen by FMU
parameters. :mod:`controller_fmu.core` is the plain class, :mod:`controller_fmu.fmu` the
thin pythonfmu adapter over it, :mod:`controller_fmu.build` the builder.
Importing the package is light (no DART, no pythonfmu).
"""

__all__: list[str] = []
