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

A profile's trace with ``"from": "run"`` (EDMD) is not run again: the run
of that point writes a thermo row every T/``samples`` with each disk's work
and x (``docs/edmd.md``, Thermo), and :func:`from_thermo` makes the windows
of every stroke after the ``discard`` from it and averages them over those
strokes (columns ``*_sem``: the SEM over the strokes), at no cost beyond the
run's own.
"""

import math
import pathlib

import numpy as np

from .. import _model, plotstyle

WORK_TOTALS = [f"W{d}_{p}_total" for d in "AP" for p in "ABCD"]
COLUMNS = ["t0", "t1", "phase", "P_A", "P_P", "vA_x", "vP_x"]
MEAN_COLUMNS = COLUMNS + ["P_A_sem", "P_P_sem", "vA_x_sem", "vP_x_sem", "strokes"]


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


def read_thermo(path):
    """The rows of an EDMD thermo file as {column: array} (its ``#`` header names them)."""
    with open(path, encoding="utf-8") as fh:
        lines = fh.read().splitlines()
    heads = [ln for ln in lines if ln.startswith("#")]
    if not heads:
        raise ValueError(f"{path}: no '# time ...' header: not an EDMD thermo file")
    names = heads[-1][1:].split()
    rows = [ln.split() for ln in lines if ln and not ln.startswith("#")]
    rows = [r for r in rows if len(r) == len(names)]      # a torn last row is left out
    data = np.array(rows, float).reshape(-1, len(names))
    return {n: data[:, k] for k, n in enumerate(names)}


def from_thermo(path, period, samples, discard=1, start=0.0):
    """The power and velocity of both disks over a stroke, the mean over every
    whole stroke after ``discard``, from a run's thermo rows every T/samples.

    Returns (rows, strokes): rows as :data:`MEAN_COLUMNS`, t0/t1 the window's
    times in the stroke (from 0 to 4T), SEMs over the strokes (NaN for one).

    Example (a disk that moves at 1 and works at 2 per time unit):
        >>> import tempfile, pathlib
        >>> p = pathlib.Path(tempfile.mkdtemp()) / "thermo.edmd"
        >>> ts = np.arange(0, 12.5, 0.5)
        >>> _ = p.write_text("# time work_A work_P x_A x_P\\n" + "".join(
        ...     f"{t} {2 * t} {t} {t} 0\\n" for t in ts))
        >>> rows, n = from_thermo(p, period=1.0, samples=2, discard=1)
        >>> n, len(rows), rows[0][3], rows[0][5], rows[-1][2]
        (2, 8, 2.0, 1.0, 4)
    """
    th = read_thermo(path)
    for key in ("work_A", "work_P", "x_A", "x_P"):
        if key not in th:
            raise ValueError(f"{path}: no column {key}: not a swimmer run's thermo file "
                             "(this EDMD writes it with a swimmer on)")
    t = th["time"]
    dt = period / samples
    n = 4 * samples
    k = np.rint((t - start) / dt).astype(int)
    on_grid = np.abs(t - start - k * dt) < 1e-6 * dt
    index = {int(kk): i for i, kk in enumerate(k) if on_grid[i]}
    strokes = []
    first = discard
    s = first
    while all((s * n + j) in index for j in range(n + 1)):
        rows = []
        for j in range(n):
            a, b = index[s * n + j], index[s * n + j + 1]
            span = t[b] - t[a]
            rows.append([(th["work_A"][b] - th["work_A"][a]) / span,
                         (th["work_P"][b] - th["work_P"][a]) / span,
                         (th["x_A"][b] - th["x_A"][a]) / span,
                         (th["x_P"][b] - th["x_P"][a]) / span])
        strokes.append(rows)
        s += 1
    if not strokes:
        raise ValueError(f"{path}: no whole stroke after the first {discard} at thermo every "
                         f"{dt:g} (T {period:g} / {samples})")
    a = np.array(strokes)                              # stroke, window, quantity
    mean = a.mean(axis=0)
    sem = (a.std(axis=0, ddof=1) / np.sqrt(len(a))) if len(a) > 1 else np.full_like(mean, np.nan)
    out = []
    for j in range(n):
        t0, t1 = j * dt, (j + 1) * dt
        phase = _model.phase_number(int(math.floor((0.5 * (t0 + t1)) / period)) % 4)
        out.append([t0, t1, phase, *mean[j], *sem[j], len(a)])
    return out, len(a)


def _about(path):
    """What a trace file's first comment says: dict(case, setting, dplus, F, seed)
    (empty where it does not say; ``run_trace`` writes it)."""
    import re
    with open(path, encoding="utf-8") as fh:
        first = fh.readline()
    m = re.search(r"profile [^,]+, ([^,]+), case ([^,]+), D\+ ([^,]+), F ([^,]+), seed (\d+)",
                  first)
    if not m:
        return {}
    return dict(setting=m.group(1), case=m.group(2), dplus=float(m.group(3)),
                F=float(m.group(4)), seed=int(m.group(5)))


@plotstyle.styled
def plot(traces, to, formats=("png", "pdf")):
    """Figure 4 from trace files {setting: path} (the setting's folder name,
    e.g. ``edmd_tc0.001``): one row per engine setting, the power (left) and
    the velocity along x (right) of both disks over the stroke, in reduced units;
    the title states the case, D+, F and seed the files name."""
    plt = plotstyle.pyplot()
    from ..crosscheck import read_csv
    items = sorted(traces.items(), key=lambda kv: plotstyle.setting_order(kv[0]))
    fig, axes = plt.subplots(len(items), 2, figsize=(9.0, 2.1 * len(items) + 0.9), sharex=True,
                             sharey="col", squeeze=False)
    about = {}
    for (label, path), (ax_p, ax_v) in zip(items, axes):
        about = about or _about(path)
        rows = read_csv(path)
        t0 = rows[0]["t0"]
        period = (rows[-1]["t1"] - t0) / 4.0
        tm = np.array([0.5 * (r["t0"] + r["t1"]) - t0 for r in rows]) / period
        for ax, keys in ((ax_p, ("P_A", "P_P")), (ax_v, ("vA_x", "vP_x"))):
            for key, color, disk in zip(keys, ("tab:red", "tab:orange"),
                                        ("anterior disk", "posterior disk")):
                ax.plot(tm, [r[key] for r in rows], color=color, lw=1.1, label=disk)
            plotstyle.phase_marks(ax, letters=ax in axes[0])
            ax.axhline(0.0, color="0.7", lw=0.5, zorder=0)
        try:
            name = plotstyle.setting_label(label)
        except ValueError:
            name = label
        ax_p.text(0.01, 0.97, name, transform=ax_p.transAxes, ha="left", va="top", fontsize=9,
                  bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.8", alpha=0.9))
        ax_p.set_ylabel(plotstyle.axis_label("power $P$", "power"))
        ax_v.set_ylabel(plotstyle.axis_label("velocity $v_x$", "velocity"))
    for ax in axes[-1]:
        ax.set_xlabel("time in the stroke / $T$")
    head = "Power on the bed and velocity of both disks over one stroke"
    if about:
        period = about["dplus"] / (4.0 * about["F"])
        head += (f"\n{plotstyle.case_label(about['case'])}: $D^+ = {about['dplus']:g}$, "
                 f"$F = {about['F']:g}$ ($T = {period:g}$), seed {about['seed']}")
    fig.suptitle(head)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    plotstyle.figure_legend(fig, [axes[0][0]], ncol=2)
    return plotstyle.save(fig, pathlib.Path(to) / "sweep_power_profile", formats)


def trace_files(profile, case=None, engines=None):
    """The trace files a sweep makes: one per engine setting of the profile's
    ``trace`` point (none if its case is not swept); with ``"from": "run"`` only
    for the settings whose grid holds that point, since the trace is that run's."""
    from .profile import points, setting_name
    if "trace" not in profile or case not in (None, profile["trace"]["case"]):
        return []
    keys = engines or profile.get("engines_default") or list(profile["engines"])
    out = []
    for e in keys:
        setting = setting_name(profile, e)
        if profile["trace"].get("from") == "run":
            if trace_point(profile, setting) not in points(profile, profile["trace"]["case"],
                                                           [e]):
                continue
        out.append(trace_file(profile, setting))
    return out


def trace_file(profile, engine_setting):
    tr = profile["trace"]
    from . import _text
    return (f"traces/{tr['case']}_{engine_setting}_D{_text(tr['dplus'])}_F{_text(tr['frequency'])}"
            f"_seed{tr['seed']}.csv")


def trace_point(profile, engine_setting):
    """The sweep point of the profile's ``trace`` in one engine setting."""
    from .profile import Point
    tr = profile["trace"]
    return Point(tr["case"], engine_setting, float(tr["dplus"]), float(tr["frequency"]),
                 int(tr["seed"]))


def trace_input(profile, engine_setting):
    """What the trace job needs: the run's result (a trace from the run's thermo
    file, ``"from": "run"``, EDMD), else the bed (a separate run)."""
    from .run import traced_by_run
    point = trace_point(profile, engine_setting)
    if engine_setting.startswith("edmd") and traced_by_run(profile, point):
        return point.result
    return point.bed(profile)


def run_trace(profile, engine_setting, out="."):
    """The profile's ``trace`` point in one engine: writes ``trace_file``; returns its path."""
    import os
    from .. import beds
    from ..crosscheck import write_csv
    from .profile import parse_setting
    from .run import run_scene, traced_by_run
    tr = profile["trace"]
    engine, _ = parse_setting(engine_setting)
    out = pathlib.Path(out).resolve()
    point = trace_point(profile, engine_setting)
    target = out / trace_file(profile, engine_setting)
    if engine == "edmd" and traced_by_run(profile, point):
        period = float(tr["dplus"]) / (4.0 * float(tr["frequency"]))
        rows, n = from_thermo(out / point.dir / "thermo.edmd", period,
                              int(tr.get("samples", 20)), int(profile.get("discard", 1)))
        write_csv(target, MEAN_COLUMNS, rows,
                  [f"sandswim sweep trace: profile {profile['name']}, {engine_setting}, case "
                   f"{tr['case']}, D+ {tr['dplus']}, F {tr['frequency']}, seed {tr['seed']}",
                   f"the mean over strokes {int(profile.get('discard', 1)) + 1}.."
                   f"{int(profile.get('discard', 1)) + n} of the run {point.dir} (its thermo "
                   f"rows, {tr.get('samples', 20)} windows a phase); t0, t1 in the stroke; "
                   "P = window work / length; *_sem over the strokes"])
        return target
    folder = target.with_suffix("")
    folder.mkdir(parents=True, exist_ok=True)
    scene = run_scene(profile, point, folder.relative_to(out), int(tr.get("warm", 1)) + 1,
                      out=out)
    scene.set("restart_every", 0)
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


# the inflating disk of each phase (the paper: anterior in B, posterior in D)
INFLATING = (("P_A", 2, "anterior, B"), ("P_P", 4, "posterior, D"))


def trace_claims(traces, ratio=2.0):
    """The inflating disk's power over its phase, from figure 4's trace files.

    Against a constant pressure p the disk's power is p dA/dt = p (pi/2) D dD/dt,
    and D grows linearly in time (``src/model/stroke.h``), so the power grows
    linearly from D- to D+: its end-to-start ratio is D+/D- (``ratio``, the
    paper's 2).  The line is fitted to the windows of the phase; the verdict
    asks for a slope above twice its standard error.
    """
    from ..crosscheck import read_csv
    from .fits import _fmt, linear_fit
    out = []
    for setting, path in sorted(traces.items()):
        rows = read_csv(path)
        t0 = rows[0]["t0"]
        period = (rows[-1]["t1"] - t0) / 4.0
        for key, phase, name in INFLATING:
            sel = [r for r in rows if int(r["phase"]) == phase]
            tau = np.array([0.5 * (r["t0"] + r["t1"]) - t0 for r in sel]) / period - (phase - 1)
            a, b, e = linear_fit(tau, np.array([r[key] for r in sel]))
            end, start = a + b, a
            out.append((f"The inflating disk's power grows linearly in time ({name})",
                        f"slope {_fmt(b, e)} per phase; fitted end/start {_fmt(end / start)} "
                        f"(constant pressure: {ratio:g})" if start > 0 else
                        f"slope {_fmt(b, e)} per phase; fitted start {_fmt(start)} <= 0",
                        "agrees" if b > 2 * e else "differs",
                        f"figure 4's trace {pathlib.Path(path).stem}"))
    return out
