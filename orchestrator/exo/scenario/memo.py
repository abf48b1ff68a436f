"""Gait plans and walking references reused across runs: the last few in this process, and
a bounded cache on disk for later processes.

:func:`plan_gait` (≈ 0.1 s) and :func:`walking_reference` (≈ 0.15 s, the preview control's
loop) are pure functions of frozen configurations, and computing them needs scipy (its
import alone is ≈ 0.3 s). A sweep worker plans the same gait in every run, and a command
run again plans the gait of the last one; both now take the stored result.

**Keys are exact.** The key is the SHA-256 of a canonical encoding of the arguments
(dataclass fields by name, floats by their bits: ``-0.0`` and ``0.0`` are different keys,
unlike ``==``; arrays by dtype, shape and bytes) together with a fingerprint of what computes the result
on this machine: the text of every ``.py`` file of the ``controller`` and ``plant_fmu``
packages, the numpy and scipy versions, the CPU features numpy sees and
``OPENBLAS_CORETYPE`` (BLAS kernels round differently on other CPUs). A hit returns the
numbers a new computation would give, bit for bit; each caller gets its own copy.

**On disk:** ``$EXOCOSIM_CACHE_DIR/plans`` (default ``$XDG_CACHE_HOME/exocosim`` or
``~/.cache/exocosim``; ``EXOCOSIM_CACHE_DIR=off`` turns the disk cache off), at most
:data:`MAX_FILES` files (the least recently used are deleted). A file is a SHA-256 of its
pickle followed by the pickle, written under a unique temporary name and renamed; one that
is unreadable, truncated or does not match its digest is recomputed and replaced. The
directory must be the user's own (created with mode 0700; one that others can write is not
used: loading a pickle runs code).
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import os
import pickle
import stat
import tempfile
from collections import OrderedDict
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from controller.gait.planner import GaitConfig, GaitPlan
    from controller.stabilizer.config import StabilizerConfig
    from controller.stabilizer.reference import WalkingReference
    from plant_fmu.params import ExoParams

__all__ = ["CACHE_ENV", "MAX_ENTRIES", "MAX_FILES", "cache_dir", "clear", "plan_gait",
           "walking_reference"]

MAX_ENTRIES = 4
"""Results kept in this process per function (least recently used dropped first) [-]."""
MAX_FILES = 16
"""Files kept in the disk cache [-] (a default walk's plan and reference: ≈ 17 MB)."""
CACHE_ENV = "EXOCOSIM_CACHE_DIR"
"""Environment variable naming the cache directory (``off``: no disk cache)."""

T = TypeVar("T")
_STORE: dict[str, OrderedDict[bytes, Any]] = {}
_FINGERPRINT: list[bytes] = []  # computed once per process
_DIGEST = hashlib.sha256().digest_size


def cache_dir() -> Path | None:
    """The disk cache's directory, or ``None`` when ``EXOCOSIM_CACHE_DIR=off``."""
    given = os.environ.get(CACHE_ENV, "")
    if given.strip().lower() == "off":
        return None
    if given:
        return Path(given).expanduser() / "plans"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "exocosim" / "plans"


def _fingerprint() -> bytes:
    """What the results depend on besides the arguments (see the module docstring)."""
    if not _FINGERPRINT:
        import numpy as np
        from numpy._core._multiarray_umath import __cpu_features__

        import controller
        import plant_fmu

        h = hashlib.sha256()
        for pkg in (controller, plant_fmu):
            root = Path(pkg.__file__).parent
            for f in sorted(root.rglob("*.py")):
                h.update(f.relative_to(root.parent).as_posix().encode() + b"\0")
                h.update(f.read_bytes() + b"\0")
        try:
            from importlib.metadata import version
            scipy_version = version("scipy")
        except Exception:  # noqa: BLE001 - not installed: the planner fails anyway
            scipy_version = "?"
        machine = sorted(k for k, on in __cpu_features__.items() if on)
        h.update(repr((np.__version__, scipy_version, machine,
                       os.environ.get("OPENBLAS_CORETYPE"))).encode())
        _FINGERPRINT.append(h.digest())
    return _FINGERPRINT[0]


def _private_dir(d: Path) -> bool:
    """Create ``d`` (mode 0700) if needed; True if it is a directory only its owner (this
    user) can write."""
    try:
        d.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = os.lstat(d)
    except OSError:
        return False
    return (stat.S_ISDIR(st.st_mode) and st.st_uid == os.getuid()
            and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH))


def _load(path: Path) -> Any:
    """The object stored in ``path``, or ``None`` (missing, unreadable or damaged)."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    body = data[_DIGEST:]
    if len(data) <= _DIGEST or hashlib.sha256(body).digest() != data[:_DIGEST]:
        return None
    try:
        obj = pickle.loads(body)
        os.utime(path)  # recently used
    except Exception:  # noqa: BLE001 - a class that no longer unpickles: recompute
        return None
    return obj


def _save(d: Path, path: Path, obj: Any) -> None:
    """Store ``obj`` in ``path`` (a unique temporary file renamed over it), then delete the
    least recently used files beyond :data:`MAX_FILES`; a full disk only costs the reuse."""
    body = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    try:
        fd, tmp = tempfile.mkstemp(dir=d, prefix=".part-")
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(hashlib.sha256(body).digest() + body)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        files = sorted(d.glob("*.pkl"), key=lambda p: p.stat().st_mtime_ns)
        for old in files[:-MAX_FILES]:
            old.unlink(missing_ok=True)
    except OSError:
        pass


def _encode(obj: Any, h: Any) -> None:
    """Feed a canonical encoding of ``obj`` to the hash ``h`` (equal encodings for equal
    values, whatever objects they share: a pickle is not canonical).

    Raises
    ------
    TypeError
        A type without a canonical encoding here (the result is then not reused).
    """
    import numpy as np

    if obj is None or isinstance(obj, (bool, int, str, bytes)):
        h.update(f"{type(obj).__name__}:{obj!r};".encode())
    elif isinstance(obj, float):
        h.update(f"float:{obj.hex()};".encode())
    elif isinstance(obj, np.ndarray):
        h.update(f"array:{obj.dtype.str}:{obj.shape}:".encode())
        h.update(np.ascontiguousarray(obj).tobytes())
    elif isinstance(obj, np.generic):
        _encode(obj.item(), h)
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        h.update(f"{type(obj).__module__}.{type(obj).__qualname__}(".encode())
        for f in dataclasses.fields(obj):
            h.update(f"{f.name}=".encode())
            _encode(getattr(obj, f.name), h)
        h.update(b")")
    elif isinstance(obj, (tuple, list)):
        h.update(f"{type(obj).__name__}[{len(obj)}](".encode())
        for item in obj:
            _encode(item, h)
        h.update(b")")
    elif isinstance(obj, Mapping):
        h.update(f"map[{len(obj)}](".encode())
        for k in sorted(obj, key=repr):
            _encode(k, h)
            _encode(obj[k], h)
        h.update(b")")
    else:
        raise TypeError(f"no canonical encoding for {type(obj).__qualname__}")


def _memoized(fn: Callable[..., T], *args: Any) -> T:
    """``deepcopy(fn(*args))``: from this process's store, else from the disk cache, else
    computed (and stored in both); computed every time for arguments without a canonical
    encoding."""
    name = f"{fn.__module__}.{fn.__qualname__}"
    store = _STORE.setdefault(name, OrderedDict())
    h = hashlib.sha256(name.encode() + b"\0" + _fingerprint())
    try:
        _encode(args, h)
    except TypeError:
        return fn(*args)
    key = h.digest()
    if key in store:
        store.move_to_end(key)
        return copy.deepcopy(store[key])
    d = cache_dir()
    use_disk = d is not None and _private_dir(d)
    path = d / f"{key.hex()}.pkl" if d is not None else None
    value = _load(path) if use_disk and path is not None else None
    if value is None:
        value = fn(*args)
        if use_disk and d is not None and path is not None:
            _save(d, path, value)
    store[key] = value
    while len(store) > MAX_ENTRIES:
        store.popitem(last=False)
    return copy.deepcopy(value)


def plan_gait(config: GaitConfig, params: ExoParams) -> GaitPlan:
    """:func:`controller.gait.planner.plan_gait`, reused for equal arguments."""
    from controller.gait import planner

    return _memoized(planner.plan_gait, config, params)


def walking_reference(plan: GaitPlan, params: ExoParams,
                      config: StabilizerConfig) -> WalkingReference:
    """:func:`controller.stabilizer.reference.walking_reference`, reused for equal
    arguments."""
    from controller.stabilizer import reference

    return _memoized(reference.walking_reference, plan, params, config)


def clear() -> None:
    """Forget every result stored in this process (the disk cache stays)."""
    _STORE.clear()
