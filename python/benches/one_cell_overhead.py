"""The overhead of Python over the CLI for a one-cell study: the air vehicle on road C at
60 km/h (2 km, fresh each time), N runs of each, alternating: the `vdyn` process, the
`vdyn.study` call, and a whole `python -c` process (interpreter, imports, call). Prints
medians with [smallest-largest] and checks that the tables are the same bytes.

    python python/benches/one_cell_overhead.py target/release/vdyn [N]
"""

import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import vdyn


def main() -> None:
    cli = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    tmp = pathlib.Path(tempfile.mkdtemp())
    script = (f"import vdyn; vdyn.study([vdyn.AIR_MODEL], roads=['C'], speeds=[60], "
              f"out={str(tmp / 'process')!r}, fresh=True, progress=False)")
    times = {"vdyn study process": [], "vdyn.study call": [], "python -c process": []}
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run([cli, "study", "--models", vdyn.AIR_MODEL, "--roads", "C", "--speeds",
                        "60", "--out", tmp / "cli", "--fresh", "--no-plots", "--no-progress"],
                       check=True, capture_output=True)
        times["vdyn study process"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        vdyn.study([vdyn.AIR_MODEL], roads=["C"], speeds=[60], out=tmp / "call", fresh=True,
                   progress=False)
        times["vdyn.study call"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", script], check=True)
        times["python -c process"].append(time.perf_counter() - t0)
    cli_median = statistics.median(times["vdyn study process"])
    for name, xs in times.items():
        m = statistics.median(xs)
        print(f"{name}: median {m:.3f} s [{min(xs):.3f}-{max(xs):.3f}] (n={n}), "
              f"{100 * (m / cli_median - 1):+.1f} % against the CLI")
    same = (tmp / "cli" / "dlc.csv").read_bytes() == (tmp / "call" / "dlc.csv").read_bytes()
    print("dlc.csv the same bytes:", same)


if __name__ == "__main__":
    main()
