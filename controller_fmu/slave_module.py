"""The slave module of ``ExoController.fmu``: a thin file that imports the slave class.

Copied by :func:`controller_fmu.build.build_fmu` into the FMU as
``resources/exocosim_exocontroller_slave.py``; thin for the same reasons as
:mod:`plant_fmu.slave_module` (pythonfmu 0.7 re-executes it per instance and
``Py_DECREF``\\ s its borrowed dict).
"""

from controller_fmu.fmu import ExoControllerSlave
from plant_fmu.pythonfmu_workarounds import balance_decref as _balance_decref

__all__ = ["ExoControllerSlave"]

_balance_decref(globals())  # findClass Py_DECREFs this module's borrowed dict
