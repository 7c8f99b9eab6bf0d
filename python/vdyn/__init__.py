"""vdyn: heavy-vehicle vertical dynamics from declarative specs.

Models are the compiled-in ones (:func:`models`, :func:`model`) or any spec file compiled
while Python runs (:func:`load`, Cranelift JIT; the same numbers bit for bit). A run gives
numpy arrays (:meth:`Model.simulate`), a study the dynamic load coefficient (DLC) of every
axle over ISO 8608 road classes and speeds as pandas DataFrames (:func:`study`,
:func:`sensitivity`), in the same resumable study directory the ``vdyn`` command writes.

Units are SI throughout: m, rad, s, N, kg; speeds in km/h as in the study tables.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping, Optional, Sequence, Union

import numpy as np
import pandas as pd

from . import _native
from ._native import (
    AIR_MODEL,
    DEFAULT_BATCHES,
    DEFAULT_DT_S,
    DEFAULT_LENGTH_M,
    DEFAULT_TRANSIENT_S,
    LEAF_MODEL,
    Model,
    Param,
    Run,
    SpecError,
    VdynError,
    load,
    specs_dir,
)

__version__ = _native.__version__

__all__ = [
    "AIR_MODEL",
    "DEFAULT_BATCHES",
    "DEFAULT_DT_S",
    "DEFAULT_LENGTH_M",
    "DEFAULT_TRANSIENT_S",
    "LEAF_MODEL",
    "Model",
    "Param",
    "Run",
    "SpecError",
    "StudyResult",
    "VdynError",
    "load",
    "model",
    "models",
    "sensitivity",
    "specs_dir",
    "study",
]

ModelLike = Union[Model, str]
PathLike = Union[str, "os.PathLike[str]"]


def models() -> list[Model]:
    """Every compiled-in model, with its spec defaults."""
    return _native.models()


def model(name: str) -> Model:
    """The compiled-in model called ``name`` (see :func:`models`)."""
    for m in _native.models():
        if m.name == name:
            return m
    known = ", ".join(m.name for m in _native.models())
    raise VdynError(f"unknown model `{name}` (compiled-in models: {known})")


@dataclass
class StudyResult:
    """What a study wrote and did. ``dlc``: ``dlc.csv`` (one row per scenario and axle:
    DLC with its batch-means standard error, static load in N, lift-off fraction);
    ``delta``: ``delta_dlc.csv`` (paired ΔDLC in %, baseline against variant), or None
    without a pair; ``sensitivity``: ``sensitivity.csv`` for :func:`sensitivity`."""

    dir: str
    dlc: pd.DataFrame
    delta: Optional[pd.DataFrame]
    sensitivity: Optional[pd.DataFrame]
    computed: int
    reused: int
    failures: list = field(default_factory=list)
    missing: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    files: list = field(default_factory=list)


def _tqdm_progress(enabled: bool) -> Optional[Callable[[tuple], None]]:
    """A callback driving a tqdm bar over the scenarios, when tqdm is installed."""
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    bar = {}

    def callback(event: tuple) -> None:
        if event[0] == "start":
            _, total, done = event
            bar["bar"] = tqdm(total=total, initial=done, unit="scenario", desc="vdyn study")
        elif "bar" in bar:
            bar["bar"].update(1)
            if event[2] is not None:
                bar["bar"].write(f"failed: {event[1]}: {event[2]}")

    callback.close = lambda: bar["bar"].close() if "bar" in bar else None  # type: ignore[attr-defined]
    return callback


def _run(
    models: Sequence[ModelLike],
    roads: Iterable[str],
    speeds: Iterable[float],
    out: PathLike,
    *,
    sensitivity,
    seeds: int,
    seed: int,
    length_m: float,
    dt: float,
    transient_s: float,
    batches: int,
    baseline: Optional[str],
    variant: Optional[str],
    axles: Optional[Sequence[str]],
    set: Optional[Mapping[str, float]],
    sweep: Optional[Mapping[str, Sequence[float]]],
    threads: Optional[int],
    fresh: bool,
    limit: Optional[int],
    max_hours: float,
    progress: bool,
) -> StudyResult:
    callback = _tqdm_progress(progress)
    try:
        done = _native.run_study(
            list(models),
            [str(r) for r in roads],
            [float(v) for v in speeds],
            os.fspath(out),
            seeds=seeds,
            seed=seed,
            length_m=length_m,
            dt=dt,
            transient_s=transient_s,
            batches=batches,
            baseline=baseline,
            variant=variant,
            axles=None if axles is None else [str(a) for a in axles],
            set=[(k, float(v)) for k, v in (set or {}).items()],
            sweep=[(k, [float(x) for x in v]) for k, v in (sweep or {}).items()],
            threads=threads,
            fresh=fresh,
            limit=limit,
            max_hours=max_hours,
            sensitivity=sensitivity,
            progress=callback,
        )
    finally:
        if callback is not None:
            callback.close()  # type: ignore[attr-defined]
    d = os.fspath(done["dir"])

    def table(name: str) -> Optional[pd.DataFrame]:
        path = os.path.join(d, name)
        return pd.read_csv(path) if os.path.exists(path) else None

    dlc = table("dlc.csv")
    return StudyResult(
        dir=d,
        dlc=dlc if dlc is not None else pd.DataFrame(),
        delta=table("delta_dlc.csv"),
        sensitivity=table("sensitivity.csv") if sensitivity is not None else None,
        computed=done["computed"],
        reused=done["reused"],
        failures=done["failures"],
        missing=done["missing"],
        warnings=done["warnings"],
        files=[os.fspath(f) for f in done["files"]],
    )


def study(
    models: Sequence[ModelLike] = (LEAF_MODEL, AIR_MODEL),
    roads: Iterable[str] = "ABCDEF",
    speeds: Iterable[float] = (20, 30, 40, 50, 60, 70, 80, 90, 100),
    out: PathLike = "study",
    *,
    seeds: int = 1,
    seed: int = 1,
    length_m: float = DEFAULT_LENGTH_M,
    dt: float = DEFAULT_DT_S,
    transient_s: float = DEFAULT_TRANSIENT_S,
    batches: int = DEFAULT_BATCHES,
    baseline: Optional[str] = None,
    variant: Optional[str] = None,
    axles: Optional[Sequence[str]] = None,
    set: Optional[Mapping[str, float]] = None,
    sweep: Optional[Mapping[str, Sequence[float]]] = None,
    threads: Optional[int] = None,
    fresh: bool = False,
    limit: Optional[int] = None,
    max_hours: float = 24.0,
    progress: bool = True,
) -> StudyResult:
    """Run or resume the DLC study of ``models`` (``Model``s or compiled-in names) on ISO
    8608 road classes ``roads`` × ``speeds`` (km/h) × road seeds, in directory ``out``.

    The settings and defaults are ``vdyn study``'s (``length_m`` m of road recorded after a
    ``transient_s`` s transient, RK4 at ``dt`` s; ``set`` = ``--set``, ``sweep`` =
    ``--sweep``, ``baseline``/``variant`` = the ΔDLC pair, by default the paper's leaf and
    air vehicles when both are studied), and so is the directory: journal, ``study.json``,
    ``dlc.csv``, ``delta_dlc.csv``, ``report.md`` (no figures). Either program resumes the
    other's directory; the tables are the same bytes. Threads and SIMD lanes as the CLI's;
    the GIL is released while it runs. Progress is shown with tqdm when it is installed.
    """
    return _run(
        models, roads, speeds, out, sensitivity=None, seeds=seeds, seed=seed,
        length_m=length_m, dt=dt, transient_s=transient_s, batches=batches,
        baseline=baseline, variant=variant, axles=axles, set=set, sweep=sweep,
        threads=threads, fresh=fresh, limit=limit, max_hours=max_hours, progress=progress,
    )


def sensitivity(
    models: Sequence[ModelLike] = (LEAF_MODEL, AIR_MODEL),
    roads: Iterable[str] = "ACE",
    speeds: Iterable[float] = (20, 60, 100),
    out: PathLike = "sensitivity",
    *,
    params: Sequence[str] = (),
    only: bool = False,
    seeds: int = 1,
    seed: int = 1,
    length_m: float = DEFAULT_LENGTH_M,
    dt: float = DEFAULT_DT_S,
    transient_s: float = DEFAULT_TRANSIENT_S,
    batches: int = DEFAULT_BATCHES,
    baseline: Optional[str] = None,
    variant: Optional[str] = None,
    axles: Optional[Sequence[str]] = None,
    set: Optional[Mapping[str, float]] = None,
    threads: Optional[int] = None,
    fresh: bool = False,
    limit: Optional[int] = None,
    max_hours: float = 24.0,
    progress: bool = True,
) -> StudyResult:
    """What moves ΔDLC (``vdyn sensitivity``): every parameter with a range in the pair's
    specs, and each of ``params`` (``"NAME"`` or ``"NAME=LO,HI"``, in the spec's unit; only
    these with ``only=True``), set to each end alone; the result's ``sensitivity`` is
    ``sensitivity.csv`` (changes of ΔDLC in percentage points, ranked)."""
    return _run(
        models, roads, speeds, out, sensitivity=(list(params), only), seeds=seeds,
        seed=seed, length_m=length_m, dt=dt, transient_s=transient_s, batches=batches,
        baseline=baseline, variant=variant, axles=axles, set=set, sweep=None,
        threads=threads, fresh=fresh, limit=limit, max_hours=max_hours, progress=progress,
    )
