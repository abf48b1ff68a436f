"""One law's Optuna study: candidates asked in fixed batches, each walked on Dask, told back.

Storage: an Optuna journal file ``DIR/optuna.journal`` (one study ``tune-<law>`` per law), so
``--resume`` continues where a stopped tuning left off. Every candidate is a real
co-simulation walk of each training case, run through the sweep machinery
(:func:`orchestrator.exo.sweep.execute.run_sweep` on the sweep's Dask client) into
``DIR/walks/<law>/runs/<id>/`` — a walk already there (same document) is not walked again.

Determinism: trials are asked :data:`BATCH` at a time and told in trial order only when the
whole batch has walked, and the TPE sampler of batch ``b`` is seeded from ``(seed, b)``; so
the same seed and budget give the same trials whatever the number of workers, the order in
which walks finish, or an interruption and ``--resume`` in between.

Initial design, the same for every law: the first trials scale all of a law's gains
together by :data:`INITIAL_DESIGN` (trial 0 is the current default, every factor 1), so the
sampler starts from the default and from uniform scalings of it before it searches the 15
factors one by one (in 15 dimensions over three decades, random start-up trials that raise
every gain of a soft law together are rare).
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.cosim.sweep.cluster import DEFAULT_RETRIES
from orchestrator.exo.sweep.execute import run_sweep
from orchestrator.exo.sweep.plan import RunTask, run_id_of
from orchestrator.exo.tuning.cost import trial_cost, walk_cost, walk_succeeded
from orchestrator.exo.tuning.space import FACTOR_RANGE, gains_of, param_names

__all__ = ["BATCH", "INITIAL_DESIGN", "JOURNAL", "LawSetup", "open_storage", "study_name",
           "tune_law"]

BATCH = 2
"""Trials asked (and walked in parallel) per batch [-]; fixed, so results do not depend on
the cluster."""

INITIAL_DESIGN: tuple[float, ...] = (1.0, 3.0, 10.0, 0.3, 30.0)
"""Factors [-] of the first trials of every law, each applied to all its factors."""

JOURNAL = "optuna.journal"
"""The study storage file in ``DIR``."""


@dataclass(frozen=True, kw_only=True)
class LawSetup:
    """What tuning one law needs.

    Attributes
    ----------
    kind : str
        The law.
    cases : dict
        Training case name → scenario document (without the candidate's gains).
    base_dir : str
        Directory that relative paths of the documents are resolved against.
    defaults : dict
        The searched gains' defaults (key → 10 values).
    tau_max : tuple of float
        Torque limits [N·m] of the cost's torque term.
    n_trials : int
        Trials to reach (the budget in walks // walks per trial).
    seed : int
        Sampler seed.
    """

    kind: str
    cases: dict[str, dict[str, Any]]
    base_dir: str
    defaults: dict[str, list[float]]
    tau_max: tuple[float, ...]
    n_trials: int
    seed: int
    controller: dict[str, Any] = field(default_factory=dict)


def study_name(kind: str) -> str:
    """Name of the law's study in the storage."""
    return f"tune-{kind}"


def open_storage(out_dir: Path) -> Any:
    """The journal storage ``DIR/optuna.journal`` (created if missing)."""
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend
    out_dir.mkdir(parents=True, exist_ok=True)
    return JournalStorage(JournalFileBackend(str(out_dir / JOURNAL)))


def _distributions(kind: str) -> dict[str, Any]:
    from optuna.distributions import FloatDistribution
    lo, hi = FACTOR_RANGE
    return {name: FloatDistribution(lo, hi, log=True) for name in param_names(kind)}


def _sampler(setup: LawSetup, batch: int) -> Any:
    import optuna
    seed = int(np.random.SeedSequence([setup.seed, batch]).generate_state(1)[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return optuna.samplers.TPESampler(seed=seed, multivariate=True,
                                          n_startup_trials=max(1, min(10, setup.n_trials // 3)))


def walk_tasks(setup: LawSetup, gains: Mapping[str, list[float]]) -> list[RunTask]:
    """One task per training case for a candidate's gains (ids from case and gains)."""
    tasks = []
    for name, doc0 in setup.cases.items():
        doc = copy.deepcopy(doc0)
        doc["controller"] = {**copy.deepcopy(setup.controller), "type": setup.kind,
                             **copy.deepcopy(dict(gains))}
        values = [("case", name), ("controller.type", setup.kind)]
        values += [(f"controller.{k}", list(v)) for k, v in gains.items()]
        tasks.append(RunTask(run_id=run_id_of(values), index=0, grid_index=0, draw=0,
                             seed=None, values=tuple(values), document=doc,
                             base_dir=setup.base_dir))
    return tasks


def _enqueue_design(study: Any, kind: str) -> None:
    """Queue the next :data:`INITIAL_DESIGN` trial unless one is already waiting.

    Its position is the number of trials that did not fail (a trial stopped by an
    interruption is failed and queued again with its own factors, so it does not shift
    the design).
    """
    from optuna.trial import TrialState
    trials = study.get_trials(deepcopy=False)
    if any(t.state == TrialState.WAITING for t in trials):
        return
    k = sum(t.state != TrialState.FAIL for t in trials)
    if k < len(INITIAL_DESIGN):
        study.enqueue_trial({p: INITIAL_DESIGN[k] for p in param_names(kind)})


def _load_or_create(storage: Any, setup: LawSetup, resume: bool) -> Any:
    import optuna
    from optuna.trial import TrialState
    name = study_name(setup.kind)
    existing = {s.study_name for s in optuna.get_all_study_summaries(storage)}
    if name in existing and not resume:
        raise FileExistsError(f"the output directory already holds a tuning of {setup.kind} "
                              "(give --resume to continue it, or another --out)")
    study = optuna.create_study(study_name=name, storage=storage, direction="minimize",
                                load_if_exists=True, sampler=_sampler(setup, 0))
    if name not in existing:
        study.set_user_attr("seed", setup.seed)
        study.set_user_attr("cases", list(setup.cases))
        return study
    if study.user_attrs.get("seed") != setup.seed:
        raise ValueError(f"--resume: the stored {setup.kind} tuning used --seed "
                         f"{study.user_attrs.get('seed')}, not {setup.seed}")
    if study.user_attrs.get("cases") != list(setup.cases):
        raise ValueError(f"--resume: the stored {setup.kind} tuning used the training "
                         f"cases {study.user_attrs.get('cases')}, not {list(setup.cases)}")
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        study.enqueue_trial(t.params)  # walked again first (its finished walks are cached)
        study.tell(t.number, state=TrialState.FAIL)
    return study


def tune_law(client: Any, setup: LawSetup, out_dir: Path, *, resume: bool = False,
             on_walk: Callable[[dict[str, Any], bool], None] | None = None,
             after_batch: Callable[[Any], None] | None = None,
             retries: int = DEFAULT_RETRIES, retry_failed: bool = False) -> Any:
    """Run (or continue) the law's study until it has ``n_trials`` complete trials.

    Parameters
    ----------
    client : distributed.Client
        The sweep's Dask client.
    setup : LawSetup
    out_dir : pathlib.Path
        ``DIR``.
    resume : bool
        Continue a stored study (else a stored one is an error).
    on_walk : callable, optional
        ``on_walk(row, cached)`` after each walk of the current batch.
    after_batch : callable, optional
        ``after_batch(study)`` after each batch is told (writes the reports).
    retries : int
        Tries after the first for a walk whose worker died (:func:`run_sweep`).
    retry_failed : bool
        With ``resume``: walk again, in the first batch, the stored walks that ended
        crashed, failed or error.

    Returns
    -------
    optuna.Study
    """
    import optuna
    from optuna.trial import TrialState
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = _load_or_create(open_storage(out_dir), setup, resume)
    walks_dir = out_dir / "walks" / setup.kind
    dists = _distributions(setup.kind)

    def n_complete() -> int:
        return len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))

    while (done := n_complete()) < setup.n_trials:
        study.sampler = _sampler(setup, done // BATCH)
        trials = []
        for _ in range(min(BATCH, setup.n_trials - done)):
            _enqueue_design(study, setup.kind)
            trial = study.ask(dists)
            gains = gains_of(setup.kind, setup.defaults, trial.params)
            trial.set_user_attr("gains", gains)
            trials.append((trial, walk_tasks(setup, gains)))
        history = [t for c in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
                   for t in walk_tasks(setup, c.user_attrs["gains"])]
        batch = [t for _, tasks in trials for t in tasks]
        ids = {t.run_id for t in batch}
        everything = [replace(t, index=i) for i, t in enumerate(history + batch)]

        def report(row: dict[str, Any], cached: bool, ids: set[str] = ids) -> None:
            if on_walk is not None and row["run_id"] in ids:
                on_walk(row, cached)

        outcome = run_sweep(client, everything, walks_dir, [], resume=True, on_row=report,
                            retries=retries, retry_failed=retry_failed)
        retry_failed = False  # only the walks stored before this call
        by_id = {r["run_id"]: r for r in outcome.rows}
        for trial, tasks in trials:
            summaries = [by_id[t.run_id].get("summary") or None for t in tasks]
            per_case = {}
            for t, s in zip(tasks, summaries):
                name = t.values[0][1]
                per_case[name] = {
                    "status": by_id[t.run_id]["status"],
                    "walk_success": bool(s and walk_succeeded(s)),
                    "cost": walk_cost(s, setup.tau_max),
                    "mean_rms_error_rad": (float(np.mean(s["rms_error_rad"]))
                                           if s and s.get("rms_error_rad") else None),
                    "steps_completed": s.get("steps_completed") if s else None,
                    "run_id": t.run_id}
            trial.set_user_attr("cases", per_case)
            study.tell(trial, trial_cost(summaries, setup.tau_max))
        if after_batch is not None:
            after_batch(study)
    return study
