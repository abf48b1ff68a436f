"""exocosim's orchestrator: :mod:`orchestrator.cosim` (the generic engine) under
:mod:`orchestrator.exo` (the exoskeleton application); :mod:`orchestrator.cli` is the command
line."""
