"""Compare three semi-trailer suspensions on road class C: the paper's leaf springs, its
air springs, and a user's variant of the air springs with twice the reservoir volume
(air_big_reservoir.toml beside this file, compiled while the script runs).

Writes the study to ./compare_suspensions_study (resumable: a second run reuses it) and
the figure compare_suspensions.png beside this file (both into DIR when one is given): the
DLC of the semi-trailer axles 4-6 against speed, with the batch-means standard error as
error bars.

    python examples/python/compare_suspensions.py [DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import vdyn  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
OUT = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else None
SPEEDS = [20, 40, 60, 80, 100]

leaf = vdyn.model(vdyn.LEAF_MODEL)
air = vdyn.model(vdyn.AIR_MODEL)
variant = vdyn.load(HERE / "air_big_reservoir.toml")
for m in (air, variant):
    modes = m.modes()
    slowest = modes["natural_hz"][0]
    print(f"{m.name}: {len(m.coordinates)} coordinates, slowest mode {slowest:.2f} Hz "
          f"({modes['dominant'][0]})")

result = vdyn.study(
    [leaf, air, variant],
    roads=["C"],
    speeds=SPEEDS,
    out=(OUT or pathlib.Path(".")) / "compare_suspensions_study",
    length_m=1000,
    baseline=leaf.name,
    variant=air.name,
)
print(f"{result.computed} scenarios computed, {result.reused} reused; tables in {result.dir}")
dlc = result.dlc
trailer = dlc[dlc["axle"].astype(str).isin(["4", "5", "6"])]
by_model = trailer.pivot_table(index=["speed_kmh", "axle"], columns="model", values="dlc")
change = (by_model[variant.name] / by_model[air.name] - 1).abs().max()
print(f"ΔDLC air vs leaf, axles 4-6, mean over speeds: "
      f"{result.delta['delta_dlc_pct'].mean():.1f} %; the larger reservoir changes the air "
      f"vehicle's DLC by at most {100 * change:.1f} %")

fig, axes = plt.subplots(1, 3, figsize=(11, 3.6), sharey=True)
styles = {leaf.name: ("leaf springs (paper)", "tab:red", "o", "-"),
          air.name: ("air springs (paper)", "tab:blue", "s", "-"),
          variant.name: ("air springs, 2 × reservoir (user spec)", "tab:green", "^", "--")}
for ax, axle in zip(axes, ["4", "5", "6"]):
    for name, (label, colour, marker, line) in styles.items():
        rows = dlc[(dlc["model"] == name) & (dlc["axle"].astype(str) == axle)]
        rows = rows.sort_values("speed_kmh")
        ax.errorbar(rows["speed_kmh"], rows["dlc"], yerr=rows["dlc_stderr"], label=label,
                    color=colour, marker=marker, linestyle=line, capsize=3,
                    markerfacecolor="none" if line == "--" else colour)
    ax.set_title(f"axle {axle}")
    ax.set_xlabel("speed (km/h)")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("DLC (road class C)")
axes[0].legend(fontsize=8)
fig.suptitle("Dynamic load coefficient of the semi-trailer axles, ISO 8608 road C, 1 km")
fig.tight_layout()
figure = (OUT or HERE) / "compare_suspensions.png"
fig.savefig(figure, dpi=110)
print(f"wrote {figure}")
