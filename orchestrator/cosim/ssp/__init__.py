"""SSP 1.0 (System Structure and Parameterization) import and export for the generic engine.

:mod:`.ssd` reads ``SystemStructure.ssd`` and ``.ssv`` parameter sets, :mod:`.load` checks
a whole archive (resources, connectors, FMI versions, algebraic loops) and builds a
:class:`~orchestrator.cosim.master.Master`, :mod:`.write` writes an archive. Knows no
exoskeleton.
"""

__all__: list[str] = []
