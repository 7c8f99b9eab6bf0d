"""FMPy checks of vdyn FMUs, called by the Rust tests (tests/src/embed.rs finds the Python).

    fmu_check.py validate FMU...
        fmpy's validate_fmu on each FMU; prints every problem, exits 1 if there is one.

    fmu_check.py dostep FMU H
        one Co-Simulation fmi2DoStep of H seconds from the initialized state; prints
        `ok SECONDS` or `refused SECONDS` (the status was fmi2Error) with the call's wall time.

    fmu_check.py setnan FMU
        sets the first input of an initialized Co-Simulation instance to NaN; prints
        `refused NAME` (the status was fmi2Error) or `accepted NAME`.

    fmu_check.py offsets FMU
        prints `NAME VALUE` for each road_offset_* variable of an initialized Co-Simulation
        instance, in full precision.

    fmu_check.py rebuild FMU DIR
        extracts FMU into DIR, removes its binaries and builds this platform's binary from
        the sources its model description lists (fmpy.build.build_platform_binary, CMake);
        prints the binaries then in DIR.

    fmu_check.py simulate FMU ModelExchange|CoSimulation INPUT.csv OUT.csv STOP INTERVAL NAME...
        fmpy.simulate_fmu from 0 to STOP, recording every INTERVAL seconds, with the inputs of
        INPUT.csv (a header `time,<input>...`, linearly interpolated by FMPy); writes
        `time,NAME...` to OUT.csv with every value in full precision.

Two things FMPy 0.3.32 does with inputs are changed here, both as a master of a
continuous-time model should do them:
- Model Exchange: FMPy sets the inputs only at communication points, and its CVode (run in
  CV_NORMAL mode, with steps up to 1/50 of the run) integrates past them with the old
  inputs, so an input that varies within CVode's steps is seen late. Here CVode's
  right-hand side reads the input table at its own time, every evaluation.
- Co-Simulation: the inputs' slopes are passed as input derivatives
  (fmi2SetRealInputDerivatives); FMPy keeps them in a buffer of 9 values, too small for
  more than 9 inputs, so the buffer is sized to the inputs.
"""

import os
import sys
import time

import fmpy.simulation
import fmpy.sundials
import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu


def _continuous_inputs_in_the_right_hand_side():
    rhs = fmpy.sundials.CVodeSolver.f

    def f(self, t, y, ydot, user_data):
        self.input.apply(t, discrete=False)
        return rhs(self, t, y, ydot, user_data)

    fmpy.sundials.CVodeSolver.f = f


def _input_derivative_buffers_sized_to_the_inputs():
    init = fmpy.simulation.Input.__init__

    def patched(self, *args, **kwargs):
        init(self, *args, **kwargs)
        for i, c in enumerate(getattr(self, "continuous", [])):
            n = len(c.vrs)
            self.continuous[i] = c._replace(derivatives=(c.derivatives._type_ * n)())

    fmpy.simulation.Input.__init__ = patched


def validate(paths):
    bad = 0
    for path in paths:
        problems = validate_fmu(path)
        for p in problems:
            print(f"{path}: {p}")
        bad += len(problems)
        if not problems:
            print(f"{path}: valid")
    return 1 if bad else 0


def simulate(path, kind, inputs, out, stop, interval, names):
    if kind == "ModelExchange":
        _continuous_inputs_in_the_right_hand_side()
    else:
        _input_derivative_buffers_sized_to_the_inputs()
    table = np.genfromtxt(inputs, delimiter=",", names=True)
    result = simulate_fmu(
        path,
        fmi_type=kind,
        start_time=0.0,
        stop_time=float(stop),
        output_interval=float(interval),
        input=table,
        output=names,
        relative_tolerance=1e-10,
        set_input_derivatives=(kind == "CoSimulation"),
        validate=True,
    )
    with open(out, "w") as f:
        f.write(",".join(result.dtype.names) + "\n")
        for row in result:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return 0


def _initialized_slave(path, name):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(path)
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(path),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return md, fmu


def setnan(path):
    from fmpy.fmi1 import FMICallException

    md, fmu = _initialized_slave(path, "setnan")
    first = next(v for v in md.modelVariables if v.causality == "input")
    try:
        fmu.setReal([first.valueReference], [float("nan")])
        verdict = "accepted"
    except FMICallException:
        verdict = "refused"
    print(f"{verdict} {first.name}")
    fmu.freeInstance()
    return 0


def dostep(path, h):
    from fmpy.fmi1 import FMICallException

    _, fmu = _initialized_slave(path, "dostep")
    start = time.perf_counter()
    try:
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=float(h))
        verdict = "ok"
    except FMICallException:
        verdict = "refused"
    print(f"{verdict} {time.perf_counter() - start}")
    fmu.freeInstance()
    return 0


def offsets(path):
    md, fmu = _initialized_slave(path, "offsets")
    for v in md.modelVariables:
        if v.name.startswith("road_offset_"):
            (value,) = fmu.getReal([v.valueReference])
            print(f"{v.name} {value!r}")
    fmu.freeInstance()
    return 0


def rebuild(path, out):
    import pathlib
    import shutil
    import zipfile

    from fmpy.build import build_platform_binary

    # FMPy's `cmake` dependency installs its command beside this interpreter.
    os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
    out = pathlib.Path(out)
    shutil.rmtree(out, ignore_errors=True)
    with zipfile.ZipFile(path) as z:
        z.extractall(out)
    shutil.rmtree(out / "binaries")
    build_platform_binary(out)
    for f in sorted((out / "binaries").rglob("*")):
        if f.is_file():
            print(f.relative_to(out))
    return 0


def main(argv):
    if len(argv) >= 2 and argv[0] == "validate":
        return validate(argv[1:])
    if len(argv) == 2 and argv[0] == "setnan":
        return setnan(argv[1])
    if len(argv) == 3 and argv[0] == "dostep":
        return dostep(argv[1], argv[2])
    if len(argv) == 2 and argv[0] == "offsets":
        return offsets(argv[1])
    if len(argv) == 3 and argv[0] == "rebuild":
        return rebuild(argv[1], argv[2])
    if len(argv) >= 8 and argv[0] == "simulate":
        return simulate(argv[1], argv[2], argv[3], argv[4], argv[5], argv[6], argv[7:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
