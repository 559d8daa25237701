"""The power and velocity of both disks over one stroke (the paper's Fig. 3).

:func:`trace` runs a sweep point's scene in either engine for ``warm``
strokes, then samples one more stroke in ``samples`` windows per phase.
Each row is one window [t0, t1]:

* ``P_A``, ``P_P``: each disk's power on its surroundings, the window's work
  over its length (the work from the engine's exact per-disk tally: fix
  swimmer's cumulative ``WA_*_total``/``WP_*_total``, f_sw[15..22], and the
  same entries of EDMD's ``swimmer()``), so the windows sum to the stroke's W;
* ``vA_x``, ``vP_x``: each disk's mean velocity along x over the window
  (displacement over length, minimum image), so the hard disks' jumps do not
  alias;
* ``phase``: 1..4 = A..D (``sandswim._model.phase_number``) at the window's
  middle.

The file is written whole (temporary name, then renamed).
"""

import math
import pathlib

import numpy as np

from .. import _model

WORK_TOTALS = [f"W{d}_{p}_total" for d in "AP" for p in "ABCD"]
COLUMNS = ["t0", "t1", "phase", "P_A", "P_P", "vA_x", "vP_x"]


def _totals_index(name):
    return list(_model.SWIMMER_OUTPUTS).index(name)


class _Edmd:
    def __init__(self, engine_file, ids):
        import os
        from .. import edmd
        self.cwd = os.getcwd()
        os.chdir(pathlib.Path(engine_file).parent)
        self.sim = edmd.from_scene_file(pathlib.Path(engine_file).name)
        all_ids = [int(i) for i in self.sim.ids()]
        self.index = [all_ids.index(int(i)) for i in ids]

    def run_until(self, t):
        self.sim.run_until(t)

    def sample(self):
        sw = self.sim.swimmer()
        work = [sum(sw[f"W{d}_{p}_total"] for p in "ABCD") for d in "AP"]
        x = self.sim.unwrapped()
        return self.sim.time, work, [x[i][0] for i in self.index], None

    def close(self):
        import os
        os.chdir(self.cwd)


class _Lammps:
    def __init__(self, engine_file, ids):
        from .. import lammps as make_lammps
        self.folder = pathlib.Path(engine_file).parent
        import os
        self.cwd = os.getcwd()
        os.chdir(self.folder)
        self.lmp = make_lammps(cmdargs=["-screen", "none", "-log", "log.trace.lammps",
                                        "-var", "steps", "1", "-var", "restart_every", "0"])
        self.lmp.file(pathlib.Path(engine_file).name)
        self.dt = self.lmp.extract_global("dt")
        for k, i in zip("AP", ids):
            self.lmp.command(f"variable trace_x{k} equal x[{i}]")
        self.idx = [[_totals_index(f"W{d}_{p}_total") for p in "ABCD"] for d in "AP"]

    def run_until(self, t):
        step = int(round(t / self.dt))
        now = self.lmp.extract_global("ntimestep")
        if step > now:
            self.lmp.command(f"run {step - now} post no")

    def sample(self):
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
        work = [sum(self.lmp.extract_fix("sw", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, i) for i in ix)
                for ix in self.idx]
        x = [self.lmp.extract_variable(f"trace_x{k}") for k in "AP"]
        return self.lmp.extract_global("ntimestep") * self.dt, work, x, None

    def close(self):
        import os
        self.lmp.close()
        os.chdir(self.cwd)


def trace(engine, engine_file, params, width, ids=None, warm=1, samples=20, start=0.0):
    """Rows of one sampled stroke (after ``warm`` strokes) of an engine's scene file.

    ``params``: the stroke's (``period``), ``width``: the periodic box length
    (minimum image of the displacements), ``ids``: the swimmer's atom IDs
    (anterior, posterior).
    """
    period = params["period"]
    runner = _Edmd(engine_file, ids) if engine == "edmd" else _Lammps(engine_file, ids)
    try:
        t_start = start + warm * 4.0 * period
        runner.run_until(t_start)
        t_prev, w_prev, x_prev, _ = runner.sample()
        rows = []
        n = 4 * samples
        for k in range(1, n + 1):
            runner.run_until(t_start + k * 4.0 * period / n)
            t, w, x, _ = runner.sample()
            dt = t - t_prev
            dx = [(b - a) - width * round((b - a) / width) for a, b in zip(x_prev, x)]
            mid = 0.5 * (t + t_prev) - t_start
            phase = _model.phase_number(int(math.floor(mid / period)) % 4)
            rows.append([t_prev, t, phase, (w[0] - w_prev[0]) / dt, (w[1] - w_prev[1]) / dt,
                         dx[0] / dt, dx[1] / dt])
            t_prev, w_prev, x_prev = t, w, x
        return rows
    finally:
        if hasattr(runner, "close"):
            runner.close()


def plot(traces, to, formats=("png", "pdf")):
    """Figure 4 from trace files {label: path}: one row per engine setting, the
    power (left) and the velocity (right) of both disks over the stroke."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..crosscheck import read_csv
    items = sorted(traces.items())
    fig, axes = plt.subplots(len(items), 2, figsize=(10, 2.3 * len(items) + 0.6), sharex=True,
                             sharey="col", squeeze=False)
    for (label, path), (ax_p, ax_v) in zip(items, axes):
        rows = read_csv(path)
        t0 = rows[0]["t0"]
        period = (rows[-1]["t1"] - t0) / 4.0
        tm = np.array([0.5 * (r["t0"] + r["t1"]) - t0 for r in rows]) / period
        for ax, keys in ((ax_p, ("P_A", "P_P")), (ax_v, ("vA_x", "vP_x"))):
            for key, color, disk in zip(keys, ("tab:red", "tab:orange"), ("anterior", "posterior")):
                ax.plot(tm, [r[key] for r in rows], color=color, lw=1.1, label=disk)
            for k in range(1, 4):
                ax.axvline(k, color="0.7", lw=0.6)
            ax.axhline(0.0, color="0.7", lw=0.4)
        ax_p.set_ylabel(f"{label}\npower on the bed", fontsize=8)
        ax_v.set_ylabel("velocity along x", fontsize=8)
    for ax in axes[0]:
        for k, name in enumerate("ABCD"):
            ax.text(k + 0.5, 1.04, name, transform=ax.get_xaxis_transform(), ha="center")
    axes[0][0].legend(fontsize=7, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("time in the stroke / T")
    fig.tight_layout()
    to = pathlib.Path(to)
    to.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in formats:
        path = to / f"sweep_power_profile.{fmt}"
        fig.savefig(path, dpi=100, bbox_inches="tight")
        written.append(path)
    plt.close(fig)
    return written


def trace_file(profile, engine_setting):
    tr = profile["trace"]
    from . import _text
    return (f"traces/{tr['case']}_{engine_setting}_D{_text(tr['dplus'])}_F{_text(tr['frequency'])}"
            f"_seed{tr['seed']}.csv")


def run_trace(profile, engine_setting, out="."):
    """The profile's ``trace`` point in one engine: writes ``trace_file``; returns its path."""
    import os
    from .. import beds
    from ..crosscheck import write_csv
    from . import Point, parse_setting, run_scene
    tr = profile["trace"]
    engine, _ = parse_setting(engine_setting)
    out = pathlib.Path(out).resolve()
    point = Point(tr["case"], engine_setting, float(tr["dplus"]), float(tr["frequency"]),
                  int(tr["seed"]))
    target = out / trace_file(profile, engine_setting)
    folder = target.with_suffix("")
    folder.mkdir(parents=True, exist_ok=True)
    cwd = os.getcwd()
    os.chdir(out)
    try:
        scene = run_scene(profile, point, folder.relative_to(out), int(tr.get("warm", 1)) + 1)
        scene.set("restart_every", 0)
    finally:
        os.chdir(cwd)
    scene.base = folder
    engine_file = scene.write_engine_file(engine)
    bed = out / point.bed(profile)
    info = beds.read_info(beds.info_path(bed))
    ids = [int(info["swimmer_anterior"]), int(info["swimmer_posterior"])]
    from ..datafile import read_data_file
    box = read_data_file(bed)["box"]
    params = _model.StrokeParams.derive(float(tr["dplus"]),
                                        float(tr["dplus"]) / (4.0 * float(tr["frequency"])))
    rows = trace(engine, engine_file, params.as_dict(), box[1] - box[0], ids,
                 warm=int(tr.get("warm", 1)), samples=int(tr.get("samples", 20)))
    write_csv(target, COLUMNS, rows,
              [f"sandswim sweep trace: profile {profile['name']}, {engine_setting}, case "
               f"{tr['case']}, D+ {tr['dplus']}, F {tr['frequency']}, seed {tr['seed']}",
               f"stroke {int(tr.get('warm', 1)) + 1} (after {tr.get('warm', 1)} warm-up), "
               f"{tr.get('samples', 20)} windows a phase; P = window work / length"])
    return target
