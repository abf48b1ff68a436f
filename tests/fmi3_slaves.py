"""Tiny pythonfmu3 FMUs for tests: ``time``, a Float64 input ``u``, outputs ``y`` (Float64)
and ``hit`` (Boolean), and a ``do_step`` body given by the test."""

from __future__ import annotations

import textwrap
from pathlib import Path

__all__ = ["build_fmi3_slave"]

_TEMPLATE = '''
import os

from pythonfmu3 import Boolean, Float64, Fmi3Causality, Fmi3Slave, Fmi3Variability


class {name}(Fmi3Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.u = 0.0
        self.y = 0.0
        self.hit = False
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous))
        self.register_variable(Float64("u", causality=Fmi3Causality.input, start=0.0))
        self.register_variable(Float64("y", causality=Fmi3Causality.output))
        self.register_variable(Boolean("hit", causality=Fmi3Causality.output,
                                       variability=Fmi3Variability.discrete))

    def do_step(self, current_time, step_size):
{body}
        return True
'''


def build_fmi3_slave(folder: Path, name: str, body: str, **options: bool) -> Path:
    """Build ``<folder>/<name>.fmu`` (FMI 3.0, pythonfmu3) whose ``do_step`` runs ``body``
    (Python statements over ``self.u``, ``self.y``, the Boolean output ``self.hit``,
    ``current_time``, ``step_size``; ``os`` is imported); ``options`` go to pythonfmu3's
    builder (``canGetAndSetFMUState=True``: its FMU state is the variables' values)."""
    from pythonfmu3.builder import FmuBuilder

    script = folder / f"{name}.py"
    script.write_text(_TEMPLATE.format(name=name, body=textwrap.indent(
        textwrap.dedent(body).strip(), " " * 8)))
    return Path(FmuBuilder.build_FMU(script, dest=folder, **options))
