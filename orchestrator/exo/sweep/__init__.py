"""Sweeps, robustness studies and Monte-Carlo draws of scenarios, run on Dask.

``load_sweep_spec(path)`` reads a spec (:mod:`.spec`); ``plan_runs(spec)`` expands it into
runs with stable ids and ``validate_runs`` checks every run's scenario before anything runs
(:mod:`.plan`); ``dask_client`` gives an embedded ``LocalCluster`` or connects to an
existing scheduler (:mod:`.cluster`); ``run_sweep`` runs them, one full co-simulation per
Dask task in a worker process, and writes ``DIR/sweep.csv`` (:mod:`.execute`,
:mod:`.table`); ``write_sweep_report`` aggregates and plots (:mod:`.report`).
"""

from orchestrator.cosim.sweep.cluster import dask_client, default_workers
from orchestrator.cosim.sweep.distributions import Distribution, parse_distribution
from orchestrator.cosim.sweep.errors import SchedulerUnreachableError
from orchestrator.cosim.sweep.spec import SweepSpec, load_sweep_spec, sweep_spec_from_mapping
from orchestrator.cosim.sweep.table import flatten_summary, read_sweep_csv, write_sweep_csv
from orchestrator.exo.sweep.execute import SweepOutcome, run_sweep
from orchestrator.exo.sweep.plan import RunTask, plan_runs, run_id_of, validate_runs
from orchestrator.exo.sweep.worker import execute_run

__all__ = [
           "Distribution",
           "RunTask",
           "SchedulerUnreachableError",
           "SweepOutcome",
           "SweepSpec",
           "dask_client",
           "default_workers",
           "execute_run",
           "flatten_summary",
           "load_sweep_spec",
           "parse_distribution",
           "plan_runs",
           "read_sweep_csv",
           "run_id_of",
           "run_sweep",
           "sweep_spec_from_mapping",
           "validate_runs",
           "write_sweep_csv",
]
