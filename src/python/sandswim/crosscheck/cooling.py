"""Rung 2: homogeneous cooling at e = 0.9 without TC, DEM against EDMD and Haff.

A periodic 2D gas of equal disks (d = 1, area density 1, N = NX x NY on a
melted triangular lattice, area fraction PHI = 0.3, no gravity) starts from
one data file in both engines: LAMMPS with a preset's stiffness and
timestep and a Tsuji damping for e = 0.9 (contact.h), and EDMD with
``restitution_grain 0.9``, ``tc 0``.  The temperature T = KE/N (2D, k_B = 1)
is sampled on a log grid of times (the DEM at the nearest whole step).

Haff's law, T(t) = T0 / (1 + t/t0)^2 (P. K. Haff, J. Fluid Mech. 134, 401
(1983)), with the kinetic-theory t0 of a 2D gas of inelastic hard disks:
dT/dt = -zeta T, zeta = (1 - e^2) omega_E / 2, so

    t0 = 4 / ((1 - e^2) omega_E(T0)),
    omega_E = 2 n sigma g(sigma) sqrt(pi T0 / m)       (Enskog collision frequency),
    g(sigma) = (1 - 7 phi/16) / (1 - phi)^2           (Henderson's contact value),

(N. V. Brilliantov and T. Pöschel, Kinetic Theory of Granular Gases, Oxford
2004, ch. 6-7, to leading order in the Sonine coefficient a2, which
changes zeta by 3 a2/16, well below 1 % at e = 0.9; the 2D form as in
S. Luding et al., Phys. Rev. E 58, 3416 (1998); the same formula as the
EDMD test ``EdmdPhysics.HaffCoolingLaw``).  t0 is also fitted, per engine,
to T(t) for t <= T_FIT_MAX t0_KT: log T = log T0 - 2 log(1 + t/t0).

Regenerate ``results/crosscheck/cooling.csv``::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck cooling --out results/crosscheck
"""

import math
import pathlib

import numpy as np

from . import read_csv, write_csv
from .runs import run_all
from .. import _model, plotstyle, presets
from .. import lammps_deck as L
from ..stats import mean_sem as _mean_sem

E_GRAIN = 0.9
PHI = 0.3
NX, NY = 28, 28                # 784 disks
T0 = 16.0                      # so that t0 ~ 2: the DEM run stays cheap
MELT_TIME = 10.0               # elastic EDMD melt of the lattice (at T = 1)
SEEDS = (1, 2, 3, 4, 5)        # EDMD: the initial states of the seeds' spread
DEM_PRESETS = ("medium", "stiff", "hard")
T_END_OVER_T0 = 2.0            # run to 2 t0 (kinetic theory)
T_FIT_MAX = 1.0                # fit t0 on t <= t0
NGRID = 25
RUN_COLUMNS = ("t", "T", "E")    # T = KE/N; E = (KE + spring energy)/N (= T in EDMD)


def disk_mass(d=1.0):
    return _model.disk_mass(1.0, d, 2)


def haff_t0(T0=T0, phi=PHI, e=E_GRAIN, d=1.0):
    """Kinetic-theory t0 of Haff's law for equal disks (2D Enskog).

    Example:
        >>> round(haff_t0(1.0), 3)
        7.772
    """
    n = phi / (math.pi * d * d / 4.0)
    g = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
    omega = 2.0 * n * d * g * math.sqrt(math.pi * T0 / disk_mass(d))
    return 4.0 / ((1.0 - e * e) * omega)


def haff(t, t0, T0=T0):
    return T0 / (1.0 + np.asarray(t) / t0) ** 2


def fit_t0(t, T, t_max):
    """Least-squares t0 of log T = log T(0) - 2 log(1 + t/t0) on 0 < t <= t_max.

    T(0) is the run's own initial temperature (the first sample at t = 0).
    """
    t, T = np.asarray(t, float), np.asarray(T, float)
    keep = (t > 0.0) & (t <= t_max)
    y = np.log(T[keep] / T[0])

    def residual(inv):
        return float(np.sum((y + 2.0 * np.log1p(t[keep] * inv)) ** 2))

    # golden-section search on 1/t0 in (0, 10/t_max]
    lo, hi = 0.0, 10.0 / t_max
    g = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    for _ in range(200):
        if residual(a) < residual(b):
            hi = b
        else:
            lo = a
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    return 1.0 / (0.5 * (lo + hi))


def dem_dt(preset):
    return presets.read_preset(presets.preset_path(preset))["dt_preset"]


def time_grid(t_end, ngrid=NGRID):
    """0 and ngrid log-spaced times from t_end/100 to t_end.

    Example:
        >>> g = time_grid(2.0, 3)
        >>> [round(float(x), 6) for x in g]
        [0.0, 0.02, 0.2, 2.0]
    """
    return np.concatenate([[0.0], np.geomspace(0.01 * t_end, t_end, ngrid)])


def initial_state(path, seed, nx=NX, ny=NY, phi=PHI, T0=T0):
    """Write the shared initial state: a lattice melted elastically in EDMD at T = 1,
    its velocities scaled to T = T0 exactly (zero total momentum)."""
    from .. import datafile, edmd
    gas = edmd.hex_lattice(nx, ny, phi, seed=seed)
    melt = edmd.from_arrays(gas, boundary_y="periodic", temperature=1.0, restitution_grain=1.0,
                            tc=0.0, seed=seed)
    melt.run_until(MELT_TIME)
    x = np.asarray(melt.positions(), float)
    v = np.asarray(melt.velocities(), float)
    m = np.asarray(melt.masses(), float)
    v -= np.sum(m[:, None] * v, axis=0) / np.sum(m)
    ke = 0.5 * np.sum(m[:, None] * v * v)
    v *= math.sqrt(T0 * len(m) / ke)
    d = np.asarray(gas["diameters"], float)
    datafile.write_data_file(path, x, d, datafile.density_column(1.0, d), gas["box"],
                             velocities=v, title="sandswim crosscheck cooling gas",
                             comments=[f"seed {seed}", f"phi {phi}", f"T0 {T0}",
                                       f"melted elastically in EDMD to t = {MELT_TIME} at T = 1"])
    return path


def run_edmd(data, times):
    """EDMD temperatures at the grid times (restitution 0.9, tc 0)."""
    from .. import edmd
    sim = edmd.from_data_file(data, boundary_y="periodic", restitution_grain=E_GRAIN, tc=0.0)
    n = len(sim.masses())
    out = []
    for t in times:
        sim.run_until(float(t))
        out.append(sim.energy()["kinetic"] / n)
    return np.array(out)


def run_dem(data, times, preset):
    """LAMMPS temperatures at the grid times, each rounded to a whole step of the
    preset's dt_preset (preset's kn, Tsuji damping for e = 0.9)."""
    import sandswim
    kn = presets.STIFFNESS[preset]
    dt = dem_dt(preset)
    steps = np.round(np.asarray(times) / dt).astype(np.int64)
    tsuji = _model.tsuji_input_for_restitution(E_GRAIN)
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    out = []
    try:
        lmp.commands_string(L.deck(
            L.header(boundary="p p p"), L.command("read_data", str(data)),
            L.contact_law(kn, tsuji), L.neighbor(), L.integrator(),
            L.command("timestep", dt), "thermo 0", "run 0"))
        done = 0
        for s in steps:
            if s > done:
                lmp.command(f"run {int(s - done)} pre no post no")
                done = int(s)
            n = lmp.extract_global("nlocal")
            v = np.array(lmp.numpy.extract_atom("v", nelem=n, dim=3))[:, :2]
            m = np.array(lmp.numpy.extract_atom("rmass", nelem=n))
            x = np.array(lmp.numpy.extract_atom("x", nelem=n, dim=3))[:, :2]
            r = np.array(lmp.numpy.extract_atom("radius", nelem=n))
            ke = 0.5 * float(np.sum(m[:, None] * v * v))
            out.append((ke / n, (ke + elastic_energy(x, r, lmp.extract_box(), kn)) / n))
    finally:
        lmp.close()
    return np.array(out)


def elastic_energy(x, radius, box, kn):
    """Spring energy kn delta^2 / 2 summed over the overlapping pairs (periodic x, y)."""
    lo, hi = np.asarray(box[0][:2]), np.asarray(box[1][:2])
    length = hi - lo
    dr = x[:, None, :] - x[None, :, :]
    dr -= length * np.round(dr / length)
    dist = np.sqrt(np.sum(dr * dr, axis=-1))
    delta = radius[:, None] + radius[None, :] - dist
    np.fill_diagonal(delta, 0.0)
    delta = np.maximum(delta, 0.0)
    return 0.25 * kn * float(np.sum(delta * delta))     # each pair twice


def _t0_comment(T0_value=T0):
    return f"t0_kinetic_theory {haff_t0(T0_value)!r}"


def run_one(out, engine, seed, t_end):
    """One engine and seed -> its T(t) file (skipped when it exists)."""
    out = pathlib.Path(out)
    path = out / "runs" / f"cooling_{engine}_seed{seed}.csv"
    if path.exists():
        return path, False
    data = out / "runs" / f"data.cooling_seed{seed}"
    if not data.exists():
        data.parent.mkdir(parents=True, exist_ok=True)
        tmp = data.with_name(data.name + ".tmp")
        initial_state(tmp, seed)
        tmp.replace(data)
    times = time_grid(t_end)
    if engine == "edmd":
        T = run_edmd(data, times)
        T = np.c_[T, T]
        note = "exact times"
    else:
        preset = engine.split("_", 1)[1]
        T = run_dem(data, times, preset)
        note = f"times rounded to whole steps of dt {dem_dt(preset)!r}"
    write_csv(path, RUN_COLUMNS, [(float(t), float(x), float(y)) for t, (x, y) in zip(times, T)],
              [f"engine {engine}", f"seed {seed}", note, f"N {NX * NY}",
               f"phi {PHI}", f"e {E_GRAIN}", f"T0 {T0}", _t0_comment()])
    return path, True


def gather(out, dem_presets=DEM_PRESETS, seeds=SEEDS):
    """Write ``cooling.csv`` from the run files; returns its path (None without EDMD runs).

    Columns: t; T_dem and E_dem (the stiff preset, seed 1: KE/N and
    (KE + spring energy)/N); T_edmd (seed 1, the same initial state); T_haff
    (kinetic-theory t0); T_haff_fit (t0 fitted to EDMD); T_edmd_mean and
    T_edmd_sem over the seeds; T_dem_NAME, E_dem_NAME for the other presets;
    E_dem_mean/sem, E_dem_NAME_mean/sem over the seeds.
    The fitted t0 values are in the header comments.
    """
    out = pathlib.Path(out)
    t0_kt = haff_t0()
    t_fit = T_FIT_MAX * t0_kt
    edmd_runs = [read_csv(p) for p in (out / "runs" / f"cooling_edmd_seed{s}.csv" for s in seeds)
                 if p.exists()]
    if not edmd_runs:
        return None
    first = seeds[0]
    t = np.array([r["t"] for r in edmd_runs[0]])
    allT = np.array([[r["T"] for r in run] for run in edmd_runs])
    dem, dem_e = {}, {}
    for name in dem_presets:
        p = out / "runs" / f"cooling_dem_{name}_seed{first}.csv"
        if p.exists():
            rows = read_csv(p)
            dem[name] = (np.array([r["T"] for r in rows]), np.array([r["E"] for r in rows]))
        runs = [read_csv(q) for q in (out / "runs" / f"cooling_dem_{name}_seed{s}.csv"
                                      for s in seeds) if q.exists()]
        if runs:
            dem_e[name] = np.array([[r["E"] for r in run] for run in runs])
    main = "stiff" if "stiff" in dem else None
    cols = {"t": t}
    if main:
        cols["T_dem"], cols["E_dem"] = dem[main]
    cols["T_edmd"] = allT[0]
    cols["T_haff"] = haff(t, t0_kt)
    fits = [fit_t0(t, T, t_fit) for T in allT]
    t0_fit = float(np.mean(fits))
    t0_fit_sem = float(np.std(fits, ddof=1) / math.sqrt(len(fits))) if len(fits) > 1 else 0.0
    cols["T_haff_fit"] = haff(t, t0_fit)
    cols["T_edmd_mean"] = allT.mean(axis=0)
    cols["T_edmd_sem"] = (allT.std(axis=0, ddof=1) / math.sqrt(len(allT)) if len(allT) > 1
                          else np.full(len(t), float("nan")))
    for name, (T, E) in dem.items():
        if name != main:
            cols[f"T_dem_{name}"], cols[f"E_dem_{name}"] = T, E
    for name, E in dem_e.items():
        key = "E_dem" if name == main else f"E_dem_{name}"
        cols[f"{key}_mean"] = E.mean(axis=0)
        cols[f"{key}_sem"] = (E.std(axis=0, ddof=1) / math.sqrt(len(E)) if len(E) > 1
                              else np.full(len(t), float("nan")))
    comments = [
        f"rung 2: homogeneous cooling, N = {NX * NY} equal disks (d = 1), phi = {PHI}, "
        f"e = {E_GRAIN}, no TC, periodic, g = 0; T = KE/N, T0 = {T0}",
        "DEM: preset kn and dt_preset, Tsuji damping for e = 0.9; E_dem = (KE + spring "
        "energy)/N; EDMD: restitution_grain 0.9, tc 0",
        f"T_dem*, E_dem*, T_edmd: seed {first} (one initial state, both engines); "
        f"*_mean/*_sem: mean and SEM over the seeds {', '.join(map(str, seeds))}",
        f"T_haff: t0 = {t0_kt!r} from kinetic theory (2D Enskog, Henderson g)",
        f"T_haff_fit: t0 fitted to EDMD on t <= {t_fit:.6g}, mean of {len(fits)} seeds: "
        f"t0_fit_edmd {t0_fit!r} sem {t0_fit_sem!r}",
    ]
    for name, (T, E) in dem.items():
        comments.append(f"t0_fit_dem_{name} {fit_t0(t, T, t_fit)!r} (from T), "
                        f"{fit_t0(t, E, t_fit)!r} (from E)")
    comments.append("regenerate: python -m sandswim.crosscheck cooling --out results/crosscheck")
    header = list(cols)
    rows = [[float(cols[k][i]) for k in header] for i in range(len(t))]
    table = out / "cooling.csv"
    write_csv(table, header, rows, comments)
    return table


def contact_time(preset, e=E_GRAIN, d=1.0):
    """Duration of a collision of two disks of diameter d at the preset's kn and e."""
    return _model.HookeContact.with_restitution(presets.STIFFNESS[preset], e).contact_time(
        0.5 * disk_mass(d))


def enskog_frequency(T=T0, phi=PHI, d=1.0):
    """omega_E = 2 n sigma g(sigma) sqrt(pi T / m) (2D), Henderson's g."""
    n = phi / (math.pi * d * d / 4.0)
    g = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi) ** 2
    return 2.0 * n * d * g * math.sqrt(math.pi * T / disk_mass(d))


T0_COLUMNS = ("engine", "kn", "t_c", "t_c_omega_E", "seeds", "t0_fit", "t0_fit_sem",
              "t0_fit_from_E", "t0_fit_from_E_sem", "ratio_to_edmd", "ratio_to_edmd_sem",
              "ratio_to_kinetic_theory", "ratio_to_kinetic_theory_sem")


def gather_t0(out, dem_presets=DEM_PRESETS, seeds=SEEDS):
    """Write ``cooling_t0.csv``: Haff's t0 fitted per engine and seed (t <= t0 of
    kinetic theory), mean +- SEM over seeds, and the ratio to EDMD paired by seed
    (the same initial state).  DEM: t0 from T = KE/N and from E (spring energy in)."""
    out = pathlib.Path(out)
    t0_kt = haff_t0()
    t_fit = T_FIT_MAX * t0_kt

    def load(engine):
        got = {}
        for s in seeds:
            p = out / "runs" / f"cooling_{engine}_seed{s}.csv"
            if p.exists():
                rows = read_csv(p)
                t = np.array([r["t"] for r in rows])
                got[s] = (fit_t0(t, np.array([r["T"] for r in rows]), t_fit),
                          fit_t0(t, np.array([r["E"] for r in rows]), t_fit))
        return got

    edmd = load("edmd")
    if not edmd:
        return None
    rows = []
    for engine in ["edmd"] + [f"dem_{p}" for p in dem_presets]:
        fits = edmd if engine == "edmd" else load(engine)
        if not fits:
            continue
        preset = engine.split("_", 1)[1] if engine != "edmd" else None
        kn = presets.STIFFNESS[preset] if preset else float("inf")
        tc = contact_time(preset) if preset else 0.0
        paired = [fits[s][1] / edmd[s][0] for s in fits if s in edmd]
        rows.append((engine, kn, tc, tc * enskog_frequency(), len(fits),
                     *_mean_sem([f[0] for f in fits.values()]),
                     *_mean_sem([f[1] for f in fits.values()]),
                     *_mean_sem(paired),
                     *_mean_sem([f[1] / t0_kt for f in fits.values()])))
    table = out / "cooling_t0.csv"
    write_csv(table, T0_COLUMNS, rows, [
        f"rung 2: Haff's t0 fitted on t <= {t_fit:.6g} (the kinetic-theory t0 = {t0_kt!r}), "
        f"N = {NX * NY}, phi = {PHI}, e = {E_GRAIN}, T0 = {T0}",
        "t_c: contact time of a d = 1 pair at the preset's kn and e = 0.9; t_c_omega_E: "
        "times the Enskog collision frequency at T0",
        "ratio_to_edmd: t0 (from E) / EDMD's t0, paired by seed (one initial state); "
        "ratio_to_kinetic_theory: t0 (from E) / t0 of kinetic theory; mean +- SEM over seeds",
        "regenerate: python -m sandswim.crosscheck cooling --out results/crosscheck"])
    return table


def sweep(out, dem_presets=DEM_PRESETS, seeds=SEEDS, progress=True):
    """EDMD and every DEM preset for every seed, then the tables.

    All runs sample the same log grid of times."""
    t_end = T_END_OVER_T0 * haff_t0()
    jobs = [("edmd", s) for s in seeds] + [(f"dem_{p}", s) for p in dem_presets for s in seeds]
    run_all(jobs, lambda engine, seed: run_one(out, engine, seed, t_end),
            lambda engine, seed: f"{engine} seed {seed}", "cooling", progress)
    gather_t0(out, dem_presets, seeds)
    return gather(out, dem_presets, seeds)


@plotstyle.styled
def plot(out, path):
    """Figure: T(t)/T0 of both engines against Haff's law, and the ratio to Haff.
    Writes PNG and PDF; returns ``path``."""
    plt = plotstyle.pyplot()
    rows = read_csv(pathlib.Path(out) / "cooling.csv")
    col = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    t, t0 = col["t"][1:], haff_t0()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
    series = [("T_edmd_mean", "EDMD (no TC)", "k-"),
              ("E_dem_medium_mean", plotstyle.setting_label("dem_medium"), "C0--"),
              ("E_dem_mean", plotstyle.setting_label("dem_stiff"), "C1--"),
              ("E_dem_hard_mean", plotstyle.setting_label("dem_hard"), "C2--")]
    for key, label, style in series:
        if key in col:
            ax.loglog(t / t0, col[key][1:] / T0, style, label=label)
            bx.semilogx(t / t0, col[key][1:] / col["T_haff"][1:], style, label=label)
    ax.loglog(t / t0, col["T_haff"][1:] / T0, "k:", label="Haff's law, kinetic-theory $t_0$")
    ax.set_xlabel("time $t/t_0$ ($t_0$: Haff's time, kinetic theory)")
    ax.set_ylabel("granular temperature $T/T_0$")
    plotstyle.legend(ax, loc="lower left")
    bx.fill_between(t / t0, (col["T_edmd_mean"] - col["T_edmd_sem"])[1:] / col["T_haff"][1:],
                    (col["T_edmd_mean"] + col["T_edmd_sem"])[1:] / col["T_haff"][1:],
                    color="0.8", label="EDMD ± SEM over the seeds")
    bx.axhline(1.0, color="k", lw=0.8)
    bx.set_xlabel("time $t/t_0$ ($t_0$: Haff's time, kinetic theory)")
    bx.set_ylabel(r"$T/T_{\rm Haff}$ (DEM: $T$ from kinetic + spring energy)")
    plotstyle.legend(bx, loc="upper left")
    fig.suptitle(f"Rung 2: homogeneous cooling, N = {NX * NY}, φ = {PHI}, e = {E_GRAIN}, "
                 f"no TC; mean of {len(SEEDS)} seeds")
    fig.tight_layout()
    return plotstyle.save(fig, path)[0]
