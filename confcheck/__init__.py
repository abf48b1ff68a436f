"""One validation mechanism for every configuration of the project.

A leaf package (it imports nothing of ours), so the plant, the controllers, the generic
co-simulation engine and the exoskeleton application all raise the same
:class:`ConfigError` and check values with the same readers:

- :class:`ConfigError` (``ValueError``) carries ``source`` (the file, or ``None``), ``key``
  (the dotted key, ``gait.T_d``) and ``message`` as fields; :meth:`ConfigError.at` and
  :meth:`ConfigError.under` re-locate an error without touching its text.
- :mod:`confcheck.checks`: ``number``, ``integer``, ``boolean``, ``string``, ``choice``,
  ``table``, ``vector``, ``string_list``, ``path``, per-joint ``joint_tuple`` /
  ``per_joint``, ``reject_unknown`` and ``from_table``, each raising :class:`ConfigError`
  naming the key.
"""

from confcheck import checks
from confcheck.errors import ConfigError

__all__ = ["ConfigError", "checks"]
