"""Everything ``exocosim tune`` checks and derives before its first walk.

Bad input ends here, with one ``ValueError``/``ConfigError``/``OSError`` line: an unknown law,
a budget below one trial, an unknown training case, an unreadable tuning file or one for
another joint count, a training walk whose scenario does not validate.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from controller.factory import KINDS
from controller.tuning import COMMON
from orchestrator.exo.tuning.scenarios import TRAINING, TRAINING_SEED, case_documents
from orchestrator.exo.tuning.space import FAMILIES, default_gains
from orchestrator.exo.tuning.study import LawSetup

__all__ = ["CHOICES", "base_of", "center_tuning", "law_setups", "parse_laws"]

CHOICES = (*KINDS, "all")
"""``--controller`` values."""

_GAIN_KEYS = {k for fams in FAMILIES.values() for keys in fams.values() for k in keys}


def parse_laws(name: str) -> list[str]:
    """The laws of ``--controller`` (``all`` = the three, in table order)."""
    if name not in CHOICES:
        raise ValueError(f"unknown controller {name!r}; choose one of {', '.join(CHOICES)}")
    return list(KINDS) if name == "all" else [name]


def base_of(config: Path | None) -> tuple[dict[str, Any], str]:
    """The base scenario document (paths absolute) and its directory."""
    from orchestrator.cosim.sweep.spec import SweepSpec
    from orchestrator.exo.sweep.plan import base_document
    if config is None:
        return {}, str(Path.cwd())
    if not config.is_file():
        raise FileNotFoundError(f"scenario file {str(config)!r} does not exist")
    return base_document(SweepSpec(base=config)), str(config.parent.resolve())


def center_tuning(tuning: str | None, base: dict[str, Any]) -> str | None:
    """The tuning file the search is centred on: ``--tuning``, else the base scenario's
    ``[controller] tuning``, else ``None`` (the packaged defaults); ``"common"`` stays
    ``"common"`` (the common procedure alone, :data:`controller.tuning.COMMON`)."""
    value = tuning if tuning is not None else base.get("controller", {}).get("tuning")
    if value is None or value == COMMON:
        return value
    path = Path(str(value)).expanduser().resolve()
    if not path.is_file():
        raise FileNotFoundError(f"tuning file {str(value)!r} cannot be read")
    return str(path)


def law_setups(laws: Sequence[str], *, base: dict[str, Any], base_dir: str,
               cases: Sequence[str] | None, tuning: str | None, budget: int,
               seed: int) -> list[LawSetup]:
    """Validate the input and build one :class:`LawSetup` per law (no walk yet).

    Raises
    ------
    ValueError, ConfigError, OSError
        Bad budget, case, tuning file or scenario.
    """
    from controller.factory import make_config
    from orchestrator.exo.scenario import scenario_from_mapping
    from plant_fmu.params import ExoParams

    names = list(TRAINING) if not cases else list(cases)
    unknown = [c for c in names if c not in TRAINING]
    if unknown:
        raise ValueError(f"unknown training case {unknown[0]!r}; known: {', '.join(TRAINING)}")
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 1:
        raise ValueError(f"--budget must be a whole number >= 1, got {budget!r}")
    if budget < len(names):
        raise ValueError(f"--budget {budget} is less than one trial ({len(names)} training "
                         "walks)")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"--seed must be a whole number >= 0, got {seed!r}")
    docs = case_documents(base, {n: TRAINING[n] for n in names}, TRAINING_SEED)
    ctrl = {k: v for k, v in copy.deepcopy(base.get("controller", {})).items()
            if k not in ("type", "tuning") and k not in _GAIN_KEYS}
    if tuning is not None:
        ctrl["tuning"] = tuning
    if tuning is not None:  # every law's table of the file, not only the tuned ones
        for kind in KINDS:
            make_config(kind, dt=1e-3, tuning=tuning)
    setups = []
    for kind in laws:
        scen = None
        for doc in docs.values():  # every training walk validates before any runs
            d = copy.deepcopy(doc)
            d["controller"] = {**ctrl, "type": kind}
            scen = scenario_from_mapping(d, base_dir=Path(base_dir))
        assert scen is not None
        config = make_config(kind, dt=scen.master.step, n_joints=scen.plant.n_joints,
                             model=scen.plant.model,
                             overrides={k: v for k, v in ctrl.items() if k != "tuning"},
                             tuning=tuning)
        if scen.plant.n_joints != 10:
            raise ValueError("exocosim tune tunes the 10-joint exoskeleton")
        setups.append(LawSetup(kind=kind, cases=docs, base_dir=base_dir,
                               defaults=default_gains(kind, config),
                               tau_max=tuple(ExoParams().tau_max),
                               n_trials=budget // len(names), seed=seed, controller=ctrl))
    return setups
