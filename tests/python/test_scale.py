"""The paper's-scale claims (``sandswim.sweep.scale``, issue 22) on made-up tables.

Each verdict rule is checked on a table built to pass it and one built to
fail it, so a rule that cannot fail is caught.  References:

* the no-slip step: the paper's no-slip line V = 1.25 F (its Fig. 2 caption),
  i.e. Delta L0 = 1.25 D+; exact (no tolerance: the derivation is arithmetic);
* the exponents: exact power laws with 1 % error bars, recovered to 1e-9
  (the weighted fit is exact on exact data);
* the committed figure: drawn from the committed tables.
"""

import math

import pytest

scale = pytest.importorskip("sandswim.sweep.scale")
from sandswim.sweep import load_profile  # noqa: E402

from conftest import SOURCE  # noqa: E402

TC = scale.PAPER_TC


def row(dplus, f, dx, w, engine=TC, rel=0.01, **extra):
    r = {"engine": engine, "dplus": float(dplus), "F": float(f), "dx": dx, "dx_sem": rel * dx,
         "W": w, "W_sem": rel * w, "V": dx * f / dplus, "V_sem": rel * dx * f / dplus,
         "E": math.pi * dplus ** 2 / 4 * dx / w, "E_sem": 0.0}
    r.update(extra)
    return r


def curves(rows):
    from sandswim.sweep.fits import curves as c
    return c(rows)


def none_missing():
    m = scale.Missing.__new__(scale.Missing)
    m.points, m.profile = [], {}
    return m


def test_noslip_step_is_the_papers_line():
    from sandswim.sweep.figures import NO_SLIP
    for d in (4.0, 10.0, 20.0):
        assert scale.noslip_step(d) == NO_SLIP * d == 1.25 * d


SIZES = (4.0, 6.0, 8.0, 10.0, 20.0)


def test_a_slip_that_shrinks_as_a_power_is_measured_and_called_partly():
    rows = [row(d, f, (1 - 0.5 * d ** -0.5) * 1.25 * d, 500 * math.pi * d * d / 4)
            for d in SIZES for f in scale.LOW_F]
    out = scale.slip_rows(curves(rows), none_missing())
    assert len(out) == 2
    for claim, number, verdict, _ in out:
        assert "D+^-0.5" in number, number
        assert verdict.startswith("partly"), verdict


def test_a_slip_that_closes_is_called_closed_and_one_that_stays_differs():
    closed = [row(d, f, 1.25 * d * (1 if d == 20 else 0.8), 1.0) for d in SIZES
              for f in scale.LOW_F]
    assert scale.slip_rows(curves(closed), none_missing())[0][2].startswith("agrees")
    flat = [row(d, f, 1.25 * d * 0.7, 1.0) for d in SIZES for f in scale.LOW_F]
    assert scale.slip_rows(curves(flat), none_missing())[0][2].startswith("differs")


def test_exponents_of_exact_power_laws_and_a_settling_work():
    rows = [row(d, f, 0.8 * d, 450 * math.pi * d * d / 4) for d in SIZES for f in scale.LOW_F]
    out = scale.exponent_rows(curves(rows), none_missing())
    by = {(c, s): (n, v) for c, n, v, s in out}
    assert [v for (c, _), (n, v) in by.items() if c.startswith("W ∝ S at")] == ["agrees: settled"] * 2
    dx = [n for (c, _), (n, v) in by.items() if c == "dx ∝ D+ over every size"]
    assert all(n.startswith("dx ~ D+^1 ") for n in dx), dx
    falling = [row(d, f, 0.8 * d, 450 * math.pi * d * d / 4 * (0.8 if d == 20 else 1))
               for d in SIZES for f in scale.LOW_F]
    verdicts = [v for c, n, v, s in scale.exponent_rows(curves(falling), none_missing())
                if c.startswith("W ∝ S at")]
    assert verdicts == ["differs: W/S still falls"] * 2


def test_extrema_that_stay_agree_and_extrema_that_move_are_named():
    fs = (0.125, 0.25, 0.5, 1.0, 2.0, 4.0)

    def curve(d, fpeak):
        return [row(d, f, 1.0 if f < fpeak else 0.5, 1.0 + (f == fpeak), V=f * (1 if f <= fpeak else 0.1))
                for f in fs]
    same = curves(curve(4.0, 1.0) + curve(20.0, 1.0))
    v = scale.extrema_rows([("x", same)])[0]
    assert v[0].startswith("The V maximum") and v[2] == "agrees", v
    moved = curves(curve(4.0, 1.0) + curve(20.0, 2.0))
    v = scale.extrema_rows([("x", moved)])[0]
    assert v[2].startswith("moves: over a factor 2"), v


def test_tc_bias_same_or_different():
    def both(d, f, ratio):
        return [row(d, f, 1.0, 100.0), row(d, f, 1.0, 100.0 * ratio, engine=scale.CONVERGED_TC)]
    small = curves(both(4.0, 0.5, 1.12))
    assert scale.tc_bias_rows(curves(both(10.0, 0.5, 1.12)), small, none_missing(),
                              fs=(0.5,))[0][2].startswith("agrees")
    assert scale.tc_bias_rows(curves(both(10.0, 0.5, 1.40)), small, none_missing(),
                              fs=(0.5,))[0][2] == "differs: the bias is larger at D+ = 10"


def test_work_back_is_a_fraction_of_the_work_spent():
    ok = curves([row(20.0, 0.125, 1.0, 1.0, WP_B=-40.0, WP_B_sem=1.0, WP_D=100.0, WP_D_sem=1.0,
                     WA_D=-50.0, WA_D_sem=1.0, WA_B=100.0, WA_B_sem=1.0)])
    assert [r[2] for r in scale.work_back_rows(ok)] == ["agrees", "agrees"]
    back = curves([row(20.0, 0.125, 1.0, 1.0, WP_B=-100.0, WP_B_sem=1.0, WP_D=100.0,
                       WP_D_sem=1.0, WA_D=-50.0, WA_D_sem=1.0, WA_B=100.0, WA_B_sem=1.0)])
    assert [r[2] for r in scale.work_back_rows(back)] == ["differs", "agrees"]


def test_a_row_without_its_runs_says_not_tested_with_their_cost(tmp_path):
    profile = load_profile("paper_subset")
    missing = scale.Missing(profile, tmp_path)         # an empty folder: every run missing
    assert len(missing.points) > 0
    text = missing.text(missing.at(dplus=20.0, frequency=0.125))
    assert text.startswith("not tested: ") and "core-hours" in text and "D+ = 20" in text


def test_the_committed_figure_draws(tmp_path):
    profile = load_profile("paper_subset")
    files = scale.plot(profile, SOURCE / "results" / "sweep" / "paper_subset", tmp_path)
    assert sorted(f.suffix for f in files) == [".pdf", ".png"]
    assert all(f.stat().st_size > 10_000 for f in files)


def test_the_dem_against_edmd_at_the_papers_scale():
    def both(w_dem):
        return curves([row(20.0, 2.0, 18.0, 100.0, cpu_seconds=200.0, seeds=2.0),
                       row(20.0, 2.0, 18.0, w_dem, engine="lammps_hard", cpu_seconds=2000.0,
                           seeds=1.0)])
    same = scale.dem_rows(both(101.0), none_missing())
    assert same[0][2] == "agrees within 2 error bars" and "20x" in same[0][1], same
    assert scale.dem_rows(both(120.0), none_missing())[0][2] == "differs"


def test_the_fig3_at_every_size_puts_the_small_swimmer_first_in_reduced_units(tmp_path):
    """The Fig. 3 figure of the paper's scale: the compared profile's trace (quick,
    D+ = 4, committed) and this profile's, one row each, smallest first.  Its
    units are checked on the size rule: a trace whose power and velocity are
    the D+ = 4 trace's times the sizes' ratios of W/4T and Delta L0/T draws the
    same curves (the figure's point: sizes share the axes)."""
    import shutil
    from sandswim.crosscheck import read_csv, write_csv
    profile = load_profile("paper_subset")
    root = tmp_path / "sweep"
    quick = SOURCE / "results" / "sweep" / "quick" / "traces" / "bulk_edmd_tc0.001_D4_F0.125_seed1.csv"
    (root / "quick" / "traces").mkdir(parents=True)
    shutil.copy(quick, root / "quick" / "traces" / quick.name)
    rows = read_csv(quick)
    k_p, k_t = 40.0, 2.5
    k_v = scale.noslip_step(20.0) / scale.noslip_step(4.0) / k_t     # Delta L0 / T
    big = tmp_path / "bulk_edmd_tc0.001_D20_F0.125_seed1.csv"     # a trace file's name
    write_csv(big, list(rows[0]), [[r["t0"] * k_t, r["t1"] * k_t, r["phase"], r["P_A"] * k_p,
                                    r["P_P"] * k_p, r["vA_x"] * k_v, r["vP_x"] * k_v]
                                   for r in rows],
              ["sandswim sweep trace: profile paper_subset, edmd_tc0.001, case bulk, D+ 20, "
               "F 0.125, seed 1"])
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    drawn = {}
    real_save = scale._ps.save

    def keep(fig, path, formats=scale._ps.FORMATS):
        drawn["axes"] = fig.axes
        drawn["lines"] = [[ln.get_ydata().copy() for ln in ax.lines[:2]] for ax in fig.axes[:4]]
        return real_save(fig, path, formats)
    scale._ps.save = keep
    try:
        files = scale.plot_traces(profile, root / "paper_subset", tmp_path,
                                  {"edmd_tc0.001": big})
    finally:
        scale._ps.save = real_save
    assert sorted(f.suffix for f in files) == [".pdf", ".png"]
    small_p, small_v, big_p, big_v = drawn["lines"]
    for a, b in zip(small_p + small_v, big_p + big_v):
        assert max(abs(a - b)) < 1e-9 * max(abs(a)), "reduced units differ between sizes"
    assert scale.plot_traces(profile, tmp_path / "none" / "paper_subset", tmp_path, {}) == []
    plt.close("all")


def test_the_figures_verb_draws_the_papers_scale_figures(tmp_path):
    """``sweep figures --profile paper_subset`` draws the two paper's-scale
    figures beside the profile's own; a trace whose run has not finished is
    skipped with its name on stderr, not an error (the page says the point is
    not finished)."""
    import subprocess
    import sys
    from conftest import env_with_python
    folder = SOURCE / "results" / "sweep" / "paper_subset"
    proc = subprocess.run([sys.executable, "-m", "sandswim", "sweep", "figures", "--profile",
                           "paper_subset", "--out", str(folder), "--to", str(tmp_path)],
                          capture_output=True, text=True, env=env_with_python(), timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    for name in ("scale_sizes", "scale_power_profile", "sweep_bulk_velocity"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000, name
    trace = folder / "traces" / "bulk_edmd_tc0.001_D20_F0.125_seed1.csv"
    if trace.exists():
        assert (tmp_path / "sweep_power_profile.png").exists()
    else:
        assert f"figure 4 (edmd_tc0.001) skipped: its run has not finished, no trace" in \
            proc.stderr, proc.stderr
