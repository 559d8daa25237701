"""Rung 1: the DEM restitution of head-on binary collisions.

For every preset and a step of t_c/N (N = 20, 30, 50, 100, 150; t_c =
``tc_grain``, the contact time of the lightest pair), LAMMPS collides many
separated grain pairs in one box, each preset's own ``pair_coeff`` line:
the paper's extreme sizes (0.85, 0.85), (1.15, 1.15), (0.85, 1.15), three
impact speeds, and ``NPHASE`` offsets of the contact's start against the
step grid.  The restitution of each collision is compared with the target
e = 0.7 (the paper's epsilon_sand).

The integrator's map.  LAMMPS' velocity Verlet (``fix nve/sphere``)
evaluates the dashpot with the half-step velocity.  Inside a contact the
overlap delta and the approach rate u obey, per step h, with w0^2 = kn/meff
and gamma = eta w0 (``damping tsuji``: F = kn delta + eta sqrt(meff kn) u)::

    u_(n+1/2) = (1 - h gamma) u_(n-1/2) - h w0^2 delta_n
    delta_(n+1) = delta_n + h u_(n+1/2)

a linear map with eigenvalues r exp(+-i theta), r^2 = 1 - h gamma,
cos(theta) = (2 - (h w0)^2 - h gamma) / (2 r).  Over the half period
pi/theta steps it shrinks the amplitude by r^(pi/theta): the restitution of
the discrete oscillator, :func:`verlet_restitution`, which differs from the
continuous exp(-pi zeta / sqrt(1 - zeta^2)) at first order in h (the dashpot
lags by half a step: the calibrated eta is smaller by about 0.040/N).  Calibrating
eta so that r^(pi/theta) = 0.7 (:func:`calibrated_eta`, ``verlet``) removes
that bias exactly for a linear spring.  What it cannot remove: the contact
opens and closes between two steps, and the dashpot force, which jumps to
eta sqrt(meff kn) u at the contact's start, acts for a whole step on a
contact that lasted a fraction of it.  That edge error is first order in h
and depends on the phase; :func:`discrete_restitution` iterates the exact
map of LAMMPS for one collision (and ``phase_mean`` calibrates eta on the
mean over phases of that map).

Regenerate ``results/crosscheck/binary.csv``::

    PYTHONPATH=build/python /usr/bin/python3 -m sandswim.crosscheck binary --out results/crosscheck
"""

import math
import pathlib

import numpy as np

from . import read_csv, write_csv
from .runs import run_all
from .. import _model, plotstyle, presets
from .. import lammps_deck as L

STEPS_PER_CONTACT = (20, 30, 50, 100, 150)
CALIBRATIONS = ("none", "verlet", "phase_mean")
PAIRS = ((0.85, 0.85), (1.15, 1.15), (0.85, 1.15))
SPEEDS = (0.3, 1.0, 3.0)
NPHASE = 16
TARGET = _model.PAPER["SAND_RESTITUTION"]
RUN_COLUMNS = ("d1", "d2", "speed", "phase", "e")
TABLE_COLUMNS = ("preset", "steps_per_contact", "calibration", "tsuji_input", "eta", "dt",
                 "n", "mean", "sem", "std", "min", "max", "mean_light", "mean_heavy",
                 "mean_mixed", "map_mean_light", "map_min_light", "map_max_light")


def disk_mass(d):
    """Mass of a grain of diameter d (area density 1), the model's rule."""
    return _model.disk_mass(1.0, d, 2)


def h_omega(steps_per_contact, d1=presets.SMALLEST_DIAMETER, d2=presets.SMALLEST_DIAMETER,
            e=TARGET):
    """h w0 of the pair (d1, d2) at a step of t_c / steps_per_contact.

    t_c is the preset's contact time of the lightest pair at restitution e,
    pi / (w0_light sqrt(1 - zeta^2)); a heavier pair has a smaller w0.

    Example:
        >>> round(h_omega(150), 6)
        0.021079
    """
    zeta = 0.5 * _model.hooke_eta_for_restitution(e)
    light = 0.5 * disk_mass(presets.SMALLEST_DIAMETER)
    m1, m2 = disk_mass(d1), disk_mass(d2)
    meff = m1 * m2 / (m1 + m2)
    return math.pi / (steps_per_contact * math.sqrt(1.0 - zeta * zeta)) * math.sqrt(light / meff)


def verlet_restitution(eta, hw):
    """Restitution of the Verlet map of a linear spring-dashpot: r^(pi/theta).

    Args:
        eta: the dimensionless damping (LAMMPS' eta after Tsuji's polynomial).
        hw: h w0, the step times the undamped angular frequency.

    Example (the continuous limit):
        >>> round(verlet_restitution(_model.hooke_eta_for_restitution(0.7), 1e-6), 6)
        0.7
    """
    hg = eta * hw
    # 2 r cos(theta) = trace, 2 r sin(theta) = hw sqrt(4 - (hw + eta)^2): no cancellation;
    # r^(pi/theta) = exp(pi ln(r^2) / (2 theta)), r^2 = 1 - h gamma
    theta = math.atan2(hw * math.sqrt(4.0 - (hw + eta) ** 2), 2.0 - hw * hw - hg)
    return math.exp(0.5 * math.pi * math.log1p(-hg) / theta)


def discrete_restitution(eta, hw, phase):
    """Restitution of one head-on collision under LAMMPS' velocity Verlet.

    Reduced units (w0 = 1, approach speed 1); the pair first overlaps
    ``phase`` (in [0, 1)) of a step before the force evaluation that sees
    the overlap.  The same operations as ``fix nve/sphere`` with
    ``pair granular hooke ... damping tsuji``: a half kick, a drift, the
    force from the new overlap and the half-step velocity, a half kick.

    Example (an elastic spring at a fine step):
        >>> abs(discrete_restitution(0.0, 0.01, 0.3) - 1.0) < 1e-4
        True
    """
    # the first step that overlaps: delta = phase * hw after the drift
    delta = (phase - 1.0) * hw
    u = 1.0                     # approach rate at the half step
    touched = False
    for _ in range(100000):
        delta += hw * u
        if delta > 0.0:
            touched = True
            u -= hw * (delta + eta * u)
        elif touched:
            return -u
    raise RuntimeError("discrete_restitution: the contact did not close")


def map_phase_restitutions(eta, hw, nphase=NPHASE):
    """discrete_restitution at the phases (k + 1/2) / nphase."""
    return np.array([discrete_restitution(eta, hw, (k + 0.5) / nphase) for k in range(nphase)])


def _bisect(f, lo, hi, iterations=100):
    """Root of a monotone f on [lo, hi]."""
    flo = f(lo)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if (f(mid) > 0.0) == (flo > 0.0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def calibrated_eta(steps_per_contact, calibration, e=TARGET):
    """eta that gives restitution e at a step of t_c / steps_per_contact.

    ``none``: the continuous-time eta of contact.h (the presets');
    ``verlet``: r^(pi/theta) = e for the lightest pair (exact for the
    discrete linear oscillator, edges aside); ``phase_mean``: the mean over
    64 phases of :func:`discrete_restitution` of the lightest pair = e.

    Example:
        >>> eta0 = calibrated_eta(20, "none")
        >>> calibrated_eta(20, "verlet") < eta0
        True
    """
    eta0 = _model.hooke_eta_for_restitution(e)
    if calibration == "none":
        return eta0
    hw = h_omega(steps_per_contact, e=e)
    if calibration == "verlet":
        return _bisect(lambda eta: verlet_restitution(eta, hw) - e, 0.0, 2.0 * eta0)
    if calibration == "phase_mean":
        return _bisect(lambda eta: float(np.mean(map_phase_restitutions(eta, hw, 64))) - e,
                       0.0, 2.0 * eta0, iterations=60)
    raise ValueError(f"calibration {calibration!r}: one of {', '.join(CALIBRATIONS)}")


def tsuji_input_for_eta(eta):
    """The value to type after ``hooke kn`` with ``damping tsuji`` for this eta.

    Inverts Tsuji's polynomial as LAMMPS evaluates it (contact.h), the way
    contact.h's tsuji_input_for_restitution does.

    Example:
        >>> eta = _model.hooke_eta_for_restitution(0.7)
        >>> abs(tsuji_input_for_eta(eta) - _model.tsuji_input_for_restitution(0.7)) < 1e-12
        True
    """
    return _bisect(lambda c: _model.tsuji_polynomial(c) - eta, 0.01, 1.0, iterations=200)


def measure(preset, dt, tsuji_input, pairs=PAIRS, speeds=SPEEDS, nphase=NPHASE):
    """Restitution of every (pair, speed, phase) collision, in one LAMMPS run.

    Returns (cases, e): cases a list of (d1, d2, speed, phase), e an array.
    """
    import sandswim
    values = presets.read_preset(presets.preset_path(preset))
    kn = values["kn_grain"]
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        nrow = len(pairs) * len(speeds) * nphase
        lmp.commands_string(L.deck(
            L.header(boundary="s s p", comm_vel=False),
            L.command("region", "box block -20 20 -5", str(10 * nrow), "-0.5 0.5"),
            "create_box 1 box"))
        cases, t_end, row = [], 0.0, 0
        for (d1, d2) in pairs:
            for v in speeds:
                for k in range(nphase):
                    phase = (k + 0.5) / nphase
                    # the gap closes phase of a step before a force evaluation
                    gap = (10.0 + 1.0 - phase) * v * dt
                    y = 10.0 * row
                    lmp.command(f"create_atoms 1 single {-0.5 * d1 - 0.5 * gap!r} {y} 0 units box")
                    lmp.command(f"create_atoms 1 single {0.5 * d2 + 0.5 * gap!r} {y} 0 units box")
                    i = 2 * row + 1
                    lmp.command(f"set atom {i} diameter {d1} density/disc 1.0 vx {0.5 * v!r}")
                    lmp.command(f"set atom {i + 1} diameter {d2} density/disc 1.0 vx {-0.5 * v!r}")
                    cases.append((d1, d2, v, phase))
                    t_end = max(t_end, gap / v)
                    row += 1
        # long enough for the heaviest pair's contact to close, twice over
        meff_max = 0.5 * disk_mass(max(max(p) for p in pairs))
        t_end += 2.0 * math.pi * math.sqrt(meff_max / kn)
        lmp.commands_string(L.deck(
            L.command("comm_modify", "vel yes"), L.contact_law(kn, tsuji_input),
            L.neighbor(skin=0.5), L.integrator(), L.command("timestep", dt),
            L.command("run", str(int(math.ceil(t_end / dt)) + 10))))
        n = lmp.extract_global("nlocal")
        tag = np.array(lmp.numpy.extract_atom("id", nelem=n))
        vel = np.array(lmp.numpy.extract_atom("v", nelem=n, dim=3))[np.argsort(tag)]
    finally:
        lmp.close()
    e = np.array([(vel[2 * r + 1][0] - vel[2 * r][0]) / c[2] for r, c in enumerate(cases)])
    return cases, e


def run_name(preset, steps_per_contact, calibration):
    return f"binary_{preset}_n{steps_per_contact}_{calibration}.csv"


def run_one(out, preset, steps_per_contact, calibration, speeds=SPEEDS, nphase=NPHASE):
    """One run configuration -> its result file (skipped when it exists).

    Returns (path, ran): ran is False when the file was there already.
    """
    path = pathlib.Path(out) / "runs" / run_name(preset, steps_per_contact, calibration)
    if path.exists():
        return path, False
    values = presets.read_preset(presets.preset_path(preset))
    dt = values["tc_grain"] / steps_per_contact
    eta = calibrated_eta(steps_per_contact, calibration)
    tsuji_input = (values["tsuji_grain"] if calibration == "none"
                   else tsuji_input_for_eta(eta))
    eta = _model.tsuji_polynomial(tsuji_input)     # what LAMMPS uses
    cases, e = measure(preset, dt, tsuji_input, speeds=speeds, nphase=nphase)
    comments = [f"preset {preset}", f"steps_per_contact {steps_per_contact}",
                f"calibration {calibration}", f"tsuji_input {tsuji_input!r}", f"eta {eta!r}",
                f"dt {dt!r}", f"kn {values['kn_grain']!r}", f"tc_grain {values['tc_grain']!r}",
                f"speeds {' '.join(map(repr, speeds))}", f"nphase {nphase}",
                "sandswim.crosscheck.binary: one head-on collision a row, e = -dv_after/dv_before"]
    write_csv(path, RUN_COLUMNS, [(*c, float(x)) for c, x in zip(cases, e)], comments)
    return path, True


def _comments(path):
    out = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith("# "):
                break
            parts = line[2:].split(None, 1)
            if len(parts) == 2:
                out[parts[0]] = parts[1].strip()
    return out


def summarize(path):
    """The table row of one run file."""
    meta = _comments(path)
    rows = read_csv(path)
    e = np.array([r["e"] for r in rows])
    n_steps = int(meta["steps_per_contact"])
    eta = float(meta["eta"])

    def pair_mean(d1, d2):
        return float(np.mean([r["e"] for r in rows if (r["d1"], r["d2"]) == (d1, d2)]))

    light = map_phase_restitutions(eta, h_omega(n_steps), 64)
    return (meta["preset"], n_steps, meta["calibration"], float(meta["tsuji_input"]), eta,
            float(meta["dt"]), len(e), float(e.mean()), float(e.std(ddof=1) / math.sqrt(len(e))),
            float(e.std(ddof=1)), float(e.min()), float(e.max()), pair_mean(0.85, 0.85),
            pair_mean(1.15, 1.15), pair_mean(0.85, 1.15), float(light.mean()),
            float(light.min()), float(light.max()))


def gather(out):
    """Write ``binary.csv`` from the run files there are; returns its path."""
    out = pathlib.Path(out)
    rows = []
    for preset in presets.ORDER:
        for n_steps in STEPS_PER_CONTACT:
            for cal in CALIBRATIONS:
                path = out / "runs" / run_name(preset, n_steps, cal)
                if path.exists():
                    rows.append(summarize(path))
    table = out / "binary.csv"
    write_csv(table, TABLE_COLUMNS, rows, [
        "rung 1: DEM restitution of head-on binary collisions, target e = 0.7",
        "n collisions = 3 pairs (0.85/0.85, 1.15/1.15, 0.85/1.15) x 3 speeds x 16 phases;",
        "dt = tc_grain / steps_per_contact; calibration: none (contact.h's eta), verlet",
        "(r^(pi/theta) = 0.7), phase_mean (mean over phases of the exact map = 0.7);",
        "map_*_light: the same collision (0.85/0.85) by the exact Verlet map, 64 phases",
        "regenerate: python -m sandswim.crosscheck binary --out results/crosscheck"])
    return table


def sweep(out, preset_names=presets.ORDER, steps=STEPS_PER_CONTACT, calibrations=CALIBRATIONS,
          progress=True):
    """Every (preset, step, calibration) run not yet done, then the table."""
    jobs = [(p, n, c) for p in preset_names for n in steps for c in calibrations]
    run_all(jobs, lambda p, n, c: run_one(out, p, n, c), lambda p, n, c: f"{p} t_c/{n} {c}",
            "binary", progress)
    return gather(out)


CALIBRATION_LABELS = {"none": "η of the contact law (no calibration)",
                      "verlet": "η calibrated on the Verlet map",
                      "phase_mean": "η calibrated on the mean over phases"}


@plotstyle.styled
def plot(out, path):
    """Figure: e against the step (mean, min-max over the phases) per calibration,
    and e against the phase at t_c/20 (LAMMPS points, the exact map as a line).
    The left panel is the stiff preset's; its title says how far the four
    presets' means differ (from the table).  Writes PNG and PDF; returns ``path``."""
    plt = plotstyle.pyplot()
    table = read_csv(pathlib.Path(out) / "binary.csv")
    rows = [r for r in table if r["preset"] == "stiff"]
    groups = {}
    for r in table:
        groups.setdefault((r["steps_per_contact"], r["calibration"]), []).append(r["mean"])
    spread = max(max(v) - min(v) for v in groups.values())
    npresets = len({r["preset"] for r in table})
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
    for k, cal in enumerate(CALIBRATIONS):
        sel = sorted((r for r in rows if r["calibration"] == cal),
                     key=lambda r: r["steps_per_contact"])
        n = np.array([r["steps_per_contact"] for r in sel]) * (1.0 + 0.04 * (k - 1))
        mean = np.array([r["mean"] for r in sel])
        lo = mean - np.array([r["min"] for r in sel])
        hi = np.array([r["max"] for r in sel]) - mean
        ax.errorbar(n, mean, yerr=[lo, hi], marker="os^"[k], capsize=3,
                    label=CALIBRATION_LABELS[cal])
    ax.axhline(TARGET, color="k", lw=0.8)
    ax.axhspan(TARGET - 0.005, TARGET + 0.005, color="0.9", zorder=0, label="e = 0.7 ± 0.005")
    ax.set_xscale("log")
    ax.set_xlabel(r"steps per contact time, $t_{\rm contact}/\Delta t$")
    ax.set_xticks(STEPS_PER_CONTACT, [str(n) for n in STEPS_PER_CONTACT])
    ax.minorticks_off()
    ax.set_ylabel("restitution e (mean; bars: min to max)")
    ax.set_title(f"stiff preset (the {npresets} presets' means agree to "
                 f"${plotstyle.power_of_ten(float(f'{spread:.0e}'))}$)")
    plotstyle.legend(ax, loc="upper right")
    for cal, style, color in (("none", "o", "C0"), ("verlet", "s", "C1")):
        run = read_csv(pathlib.Path(out) / "runs" / run_name("stiff", 20, cal))
        light = [r for r in run if (r["d1"], r["d2"]) == (0.85, 0.85)]
        bx.plot([r["phase"] for r in light], [r["e"] for r in light], style, color=color,
                label=f"LAMMPS, {CALIBRATION_LABELS[cal]}")
        eta = _model.tsuji_polynomial(float(_comments(
            pathlib.Path(out) / "runs" / run_name("stiff", 20, cal))["tsuji_input"]))
        ph = np.linspace(0.001, 0.999, 400)
        bx.plot(ph, [discrete_restitution(eta, h_omega(20), p) for p in ph], "-", color=color,
                lw=0.8)
    bx.plot(ph, [discrete_restitution(0.0, h_omega(20), p) - (1.0 - TARGET) for p in ph], "k:",
            lw=0.8, label="an elastic spring's e − 0.3")
    bx.plot([], [], "-", color="0.4", lw=0.8, label="lines: the exact Verlet map")
    bx.axhline(TARGET, color="k", lw=0.8)
    bx.set_xlabel("phase of the contact's start within the step")
    bx.set_ylabel("restitution e")
    bx.set_title(r"grains of 0.85 d and 0.85 d at $\Delta t = t_{\rm contact}/20$")
    plotstyle.legend(bx, loc="center left", bbox_to_anchor=(0.0, 0.62))
    fig.suptitle("Rung 1: the DEM restitution of head-on binary collisions (target e = 0.7)")
    fig.tight_layout()
    return plotstyle.save(fig, path)[0]
