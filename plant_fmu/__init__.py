"""Exoskeleton plant (paper §2): parameters, D-H kinematics, DART model, FMU adapter.

Importing the package is light: :mod:`plant_fmu.params` and :mod:`plant_fmu.kinematics`
need only numpy; the DART model is imported from :mod:`plant_fmu.plant` on demand.
"""

__all__: list[str] = []
