"""FMU-authoring kit: what the project's FMUs share, so each FMU module stays thin.

- :mod:`fmukit.variables`: the variable table (declared once; value references from it);
- :mod:`fmukit.slave`: value stores, parameter lifecycle, FMU-state envelope;
- :mod:`fmukit.fmi2`: the FMI 2.0 binding (a pythonfmu ``Fmi2Slave``);
- :mod:`fmukit.pythonfmu_workarounds`: pythonfmu 0.7's reference-count defects;
- :mod:`fmukit.model_description`: FMI 2 packaging (pythonfmu's builder, modelDescription
  completion);
- :mod:`fmukit.build`: one builder for every FMU, with a source stamp and staleness check.

The variable table and the slave logic know no FMI version; the FMI 2.0 specifics are in
:mod:`fmukit.fmi2` and :mod:`fmukit.model_description`. The kit imports nothing else of
ours (stdlib, numpy, pythonfmu); importing the package itself imports nothing.
"""

__all__: list[str] = []
