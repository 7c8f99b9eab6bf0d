"""Type stubs of vdyn's extension module (crates/vdyn-py). Units are SI: m, rad, s, N, kg;
speeds in km/h."""

import os
from pathlib import Path
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
import pandas as pd

__version__: str
DEFAULT_LENGTH_M: float
"""Default recorded road length of a run and of a study scenario, m (2000)."""
DEFAULT_DT_S: float
"""Default RK4 step, s (0.001)."""
DEFAULT_TRANSIENT_S: float
"""Default discarded transient before the record, s (30)."""
DEFAULT_BATCHES: int
"""Default number of batches of the batch-means standard error."""
LEAF_MODEL: str
"""The paper's leaf-spring vehicle (`tractor_semitrailer_leaf`)."""
AIR_MODEL: str
"""The paper's air-spring vehicle (`tractor_semitrailer_air`)."""

class VdynError(Exception):
    """A setting vdyn refused or a run that failed; the message says which and why."""

class SpecError(VdynError):
    """A spec file with errors. `str()` is the full report with carets."""

    file: Optional[str]
    """The file of the first located error."""
    line: Optional[int]
    """Its 1-based line."""
    column: Optional[int]
    """Its 1-based column (characters)."""
    message: Optional[str]
    """Its message."""
    diagnostics: list[dict[str, Any]]
    """Every error: `message`, `help`, `file`, `line`, `column`."""

class Param:
    """One parameter of a model, as its spec gives it."""

    name: str
    value: float
    """Value in this model (its override or the spec default; derived values computed), in `unit`."""
    unit: str
    """Unit as written in the spec (SI)."""
    source: str
    """`paper`, `derived`, `typical` or `assumed`."""
    note: str
    """The spec's one-line source or justification."""
    range: Optional[tuple[float, float]]
    """The spec's plausible range in `unit` (what `sensitivity` perturbs), or None."""
    derived: bool
    """True when computed from other parameters (cannot be set)."""

class Run:
    """One run's record, column by column in one buffer that numpy owns without a copy."""

    data: npt.NDArray[np.float64]
    """samples × (1 + outputs), Fortran order: column 0 the time t (s), then each output's
    deviation from its static value, in the spec's unit (N, m, m/s²)."""
    t: npt.NDArray[np.float64]
    """Time of every sample, s (a view of `data`)."""
    outputs: npt.NDArray[np.float64]
    """samples × outputs: the deviations from static (a view of `data`)."""
    names: list[str]
    """Output names, in column order after t."""
    statics: npt.NDArray[np.float64]
    """Each output's value at the static equilibrium (add it to a column for the total)."""
    model: str
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        """`run["t"]` or `run[output]`: that column, a view."""
    def __len__(self) -> int: ...
    def to_frame(self) -> pd.DataFrame:
        """The record as a DataFrame over `data` itself (no copy): t, then every output."""

class Model:
    """A vehicle model: compiled in, or a spec compiled while Python runs (same numbers)."""

    name: str
    doc: str
    content_hash: str
    """Identity by content: what a study keys its results on."""
    source: str
    """`compiled in`, or the spec file."""
    coordinates: list[str]
    """Generalized coordinates (the state is [q, q̇])."""
    coordinate_units: list[str]
    """`m` or `rad`, per coordinate."""
    outputs: list[str]
    axles: list[str]
    """Axle names, front to rear."""
    ops: int
    """Operations per derivatives call."""
    overrides: dict[str, float]
    """The parameters set with `with_params`."""
    params: dict[str, Param]
    """Every parameter by name."""
    def with_params(self, **overrides: float) -> "Model":
        """This model with parameters set in the spec's units (the checks of `vdyn --set`:
        known, not derived, finite, the statics solve); later values replace earlier."""
    def equilibrium(self) -> npt.NDArray[np.float64]:
        """Static equilibrium of every coordinate, m or rad (road at zero, gravity on)."""
    def axle_loads(self) -> npt.NDArray[np.float64]:
        """Static load of each axle, N, in `axles` order."""
    def modes(self) -> dict[str, Any]:
        """Modes at the equilibrium, slowest first: `natural_hz`, `damped_hz` (Hz),
        `damping_ratio` (arrays), `kind` and `dominant` (lists of str), `participation`
        (modes × coordinates, kinetic-energy shares summing to 1)."""
    def simulate(
        self,
        road: str,
        speed_kmh: float,
        length_m: float = ...,
        seed: int = 1,
        dt: float = ...,
        transient_s: float = ...,
    ) -> Run:
        """One run from the equilibrium on ISO 8608 road class `road` (A-H) at `speed_kmh`:
        `length_m` m recorded after `transient_s` s, RK4 at `dt` s; the numbers of
        `vdyn simulate` with the same settings, bit for bit. The GIL is released."""
    def export_c(self, dir: Union[str, os.PathLike[str]]) -> list[Path]:
        """Write NAME.h and NAME.c (C99) into `dir`; the files written."""
    def export_fmu(self, path: Union[str, os.PathLike[str]]) -> list[str]:
        """Write an FMI 2.0 FMU (Model Exchange and Co-Simulation); the platforms it has
        binaries for (linux64; win64 with MinGW-w64)."""

def models() -> list[Model]:
    """Every compiled-in model."""

def load(path: Union[str, os.PathLike[str]]) -> Model:
    """The model of a spec file, compiled while Python runs (includes and parts beside it,
    then in `specs_dir()`). Raises SpecError at the first error's location; warnings are
    UserWarnings."""

def specs_dir() -> Path:
    """The directory of the shipped specs and parts."""

def run_study(
    models: Sequence[Union[Model, str]],
    roads: Sequence[str],
    speeds: Sequence[float],
    out: str,
    *,
    seeds: int,
    seed: int,
    length_m: float,
    dt: float,
    transient_s: float,
    batches: int,
    baseline: Optional[str],
    variant: Optional[str],
    axles: Optional[Sequence[str]],
    set: Sequence[tuple[str, float]],
    sweep: Sequence[tuple[str, Sequence[float]]],
    threads: Optional[int],
    fresh: bool,
    limit: Optional[int],
    max_hours: float,
    sensitivity: Optional[tuple[Sequence[str], bool]],
    progress: Optional[Callable[[tuple], None]],
) -> dict[str, Any]:
    """The study engine (see `vdyn.study`): runs or resumes the study in `out` and writes
    its tables; returns `dir`, `files`, `computed`, `reused`, `failures`, `missing`,
    `ignored_lines`, `foreign_lines`, `changed_models`, `warnings`."""
