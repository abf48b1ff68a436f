"""Walking glue: the stabiliser as a master component, its scenario extension, comparison.

Importing :mod:`orchestrator.exo.walking.extension` registers the ``stabilizer`` extension.
"""

__all__: list[str] = []
