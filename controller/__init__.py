"""Controllers (paper §4: PID, TDE-iPID, TDE-iPIDESMC) and the gait planner (§3, in ``gait``).

May import the plant's *nominal* model (:mod:`plant_fmu.params`, :mod:`plant_fmu.kinematics`),
never DART state.
"""

__all__: list[str] = []
