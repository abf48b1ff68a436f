"""The exoskeleton application on top of :mod:`orchestrator.cosim`.

Scenarios (plant FMU + planned reference + stabiliser + joint law), walking metrics, figures,
the animation, sweep runs of scenarios, gait fitness in physics, and the ``exocosim``
commands. It may import :mod:`controller` and :mod:`plant_fmu`; the engine below it may not.
"""

__all__: list[str] = []
