"""The slave module of ``ExoPlant.fmu``: a thin file that imports the slave class.

:func:`plant_fmu.build.build_fmu` copies this file into the FMU as
``resources/exocosim_exoplant_slave.py``. pythonfmu 0.7's ``findClass`` re-executes the
slave module's source at every ``fmi2Instantiate`` and keeps every class it finds alive (it
never releases the ``__mro__`` list it builds). A slave module that *defines* the class
therefore leaks one class with all its functions per instance; this one only imports
:class:`plant_fmu.fmu.ExoPlantSlave` (the same class object every time, from
``sys.modules``), so nothing new is created per instance.

``findClass`` also calls ``Py_DECREF`` on this module's borrowed dict once per
instantiation, after executing this file; the statement at the bottom adds the missing
count back, once per execution (the first import executes the file twice for one
``findClass``: one surplus count, which only keeps the module dict alive until exit).
"""

from plant_fmu.fmu import ExoPlantSlave, _balance_decref

__all__ = ["ExoPlantSlave"]

_balance_decref(globals())  # findClass Py_DECREFs this module's borrowed dict
