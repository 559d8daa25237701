"""Every figure of the package reads alone, as a journal figure does (issue 20).

Each figure function is drawn from the committed tables (no run) and its
figure is inspected before it is written (``plotstyle.save`` is wrapped):

- it is written as PNG and as PDF, each of a modest size;
- every panel has its axis labels, and a label that names a quantity with
  a dimension carries its unit in brackets (the paper's reduced units), or
  is scaled by one (``bed's top / D+``);
- no error bar on a log axis reaches zero or below (they end at a floor,
  marked one-sided);
- no text names a setting by its folder (``edmd_tc0.001``, ``lammps_hard``):
  settings are words ("EDMD, t_c = 10^-3", "DEM, hard preset");
- no text is smaller than ``plotstyle.MIN_FONT_SIZE`` points;
- the field plots draw their panels at one size and the swimmer one way.

Reference: the issue's list of what a reader could not read; no tolerance
beyond the stated sizes.
"""

import re

import numpy as np
import pytest

from conftest import SOURCE

sandswim = pytest.importorskip("sandswim")
pytest.importorskip("matplotlib")
from sandswim import plotstyle  # noqa: E402

CROSSCHECK = SOURCE / "results" / "crosscheck"
QUICK = SOURCE / "results" / "sweep" / "quick"
FOLDER_NAME = re.compile(r"edmd_tc|edmd_tau_|lammps_|dem_(soft|medium|stiff|hard)")
DIMENSIONAL = ("velocity", "work", "power", "drag", "cost", "frequency", "time scale", "speed",
               "$x$", "$y$", "height", "lid drop", "stiffness")
MAX_BYTES = 1_500_000


@pytest.fixture
def drawn(monkeypatch):
    """The figures given to plotstyle.save, with the paths it wrote."""
    out = []
    save = plotstyle.save

    def recording(fig, path, *args, **kwargs):
        checks = inspect(fig)
        written = save(fig, path, *args, **kwargs)
        out.append((checks, written))
        return written
    monkeypatch.setattr(plotstyle, "save", recording)
    return out


def inspect(fig):
    """What the tests check, read off a figure before it is written."""
    import matplotlib.collections as mc
    import matplotlib.text as mt
    texts = [t for t in fig.findobj(mt.Text) if t.get_visible() and t.get_text().strip()]
    panels, log_bars = [], []
    for ax in fig.axes:
        spec = getattr(ax, "get_subplotspec", lambda: None)()
        if not ax.get_visible() or spec is None or not (ax.lines or ax.collections or ax.images):
            continue
        panels.append(dict(xlabel=ax.get_xlabel(), ylabel=ax.get_ylabel(),
                           first_col=spec.is_first_col(), last_row=spec.is_last_row(),
                           size=tuple(np.round(ax.get_position().size, 4)),
                           patches=list(ax.patches)))
        if ax.get_yscale() == "log":
            for c in ax.collections:
                if isinstance(c, mc.LineCollection):
                    log_bars.extend(y for seg in c.get_segments() for y in np.asarray(seg)[:, 1])
    return dict(texts=[(t.get_text(), t.get_fontsize()) for t in texts], panels=panels,
                log_bars=log_bars)


def check_figure(checks, written, formats=("png", "pdf")):
    assert [p.suffix for p in written] == [f".{f}" for f in formats]
    for p in written:
        assert 1000 < p.stat().st_size < MAX_BYTES, (p, p.stat().st_size)
    assert checks["panels"], "no panel with data"
    for panel in checks["panels"]:
        if panel["first_col"]:
            assert panel["ylabel"].strip(), panel
        if panel["last_row"]:
            assert panel["xlabel"].strip(), panel
        for label in (panel["xlabel"], panel["ylabel"]):
            # a quantity with a dimension, unless scaled by one (" / D+")
            if any(word in label for word in DIMENSIONAL) and " / " not in label:
                assert "[" in label and "]" in label, f"no unit: {label!r}"
    assert all(y > 0 for y in checks["log_bars"]), min(checks["log_bars"])
    for text, size in checks["texts"]:
        assert not FOLDER_NAME.search(text), f"a folder name in {text!r}"
        assert size >= plotstyle.MIN_FONT_SIZE, (text, size)


# ---------------------------------------------------------------------------
# the style's own pieces
# ---------------------------------------------------------------------------

def test_settings_are_named_in_words():
    assert plotstyle.setting_label("edmd_tc0.001") == "EDMD, $t_c = 10^{-3}$"
    assert plotstyle.setting_label("edmd_tc3e-05") == "EDMD, $t_c = 3\\times10^{-5}$"
    assert plotstyle.setting_label("lammps_hard") == "DEM, hard preset"
    assert plotstyle.setting_label("dem_medium") == "DEM, medium preset"
    assert plotstyle.setting_label("dem_stiff_dt4") == "DEM, stiff preset, 4 Δt"
    assert "soft preset's contact time" in plotstyle.setting_label("edmd_tau_soft")
    with pytest.raises(ValueError, match="edmd_tcX"):
        plotstyle.setting_label("lammps_granite")
    names = ["lammps_medium", "edmd_tc3e-05", "lammps_hard", "edmd_tc0.001"]
    assert sorted(names, key=plotstyle.setting_order) == [
        "edmd_tc0.001", "edmd_tc3e-05", "lammps_medium", "lammps_hard"]


def test_numbers_in_labels():
    assert [plotstyle.power_of_ten(x) for x in (1e-3, 3e-5, 0.01, 0.125, 4.0, 1e4)] == [
        "10^{-3}", "3\\times10^{-5}", "10^{-2}", "0.125", "4", "10^{4}"]


def test_log_error_bars_never_reach_zero():
    """A bar longer than its value ends at the floor and is marked one-sided; a
    value at or below zero is left out; a bar that stays positive is untouched."""
    plt = plotstyle.pyplot()
    fig, ax = plt.subplots()
    ax.set_yscale("log")
    container, floor = plotstyle.log_errorbar(ax, [1, 2, 3, 4], [0.5, 1.0, -1.0, 2.0],
                                              [0.7, 0.1, 0.1, 0.5], color="k")
    segments = container.lines[2][0].get_segments()
    assert len(segments) == 3                                    # the negative value left out
    lows = sorted(float(np.asarray(s)[:, 1].min()) for s in segments)
    assert lows[0] == pytest.approx(floor) and floor > 0
    assert lows[1:] == pytest.approx([0.9, 1.5])
    carets = [ln for ln in ax.lines if ln.get_label() == plotstyle.ONE_SIDED]
    assert len(carets) == 1 and list(carets[0].get_xdata()) == [1.0]
    handles, labels = plotstyle.handles(ax)
    assert labels[-1] == plotstyle.ONE_SIDED
    plt.close(fig)


def test_save_writes_png_and_pdf_and_closes(tmp_path):
    plt = plotstyle.pyplot()
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    written = plotstyle.save(fig, tmp_path / "a.png")
    assert written == [tmp_path / "a.png", tmp_path / "a.pdf"]
    assert all(p.stat().st_size > 500 for p in written)
    assert not plt.fignum_exists(fig.number)


# ---------------------------------------------------------------------------
# every figure, from the committed tables
# ---------------------------------------------------------------------------

def test_sweep_figures(drawn, tmp_path):
    from sandswim.sweep import figures
    figures.draw(QUICK / "tables" / "bulk.csv", tmp_path, "bulk")
    assert len(drawn) == 5
    for checks, written in drawn:
        check_figure(checks, written)
    velocity = drawn[0][0]
    assert any(text == plotstyle.ONE_SIDED for text, _ in velocity["texts"])  # F = 4's bars
    assert any("EDMD, $t_c = 10^{-3}$, $D^+ = 4$" == text for text, _ in velocity["texts"])


def test_power_profile(drawn, tmp_path):
    from sandswim.sweep import trace
    files = {}
    for path in sorted((QUICK / "traces").glob("bulk_*_D4_F0.125_seed1.csv")):
        files[path.name[len("bulk_"):-len("_D4_F0.125_seed1.csv")]] = path
    assert len(files) == 4
    trace.plot(files, tmp_path)
    (checks, written), = drawn
    check_figure(checks, written)
    texts = " ".join(t for t, _ in checks["texts"])
    assert "$D^+ = 4$" in texts and "$F = 0.125$" in texts and "DEM, hard preset" in texts


@pytest.mark.parametrize("name", ["plot_map", "plot_timescale"])
def test_cost_map_figures(drawn, tmp_path, name):
    from sandswim.crosscheck import costmap
    getattr(costmap, name)(CROSSCHECK, tmp_path / f"{name}.png")
    (checks, written), = drawn
    check_figure(checks, written)
    if name == "plot_timescale":
        assert all("EDMD: $t_c$" in p["xlabel"] and "DEM: contact time" in p["xlabel"]
                   for p in checks["panels"] if p["last_row"])


@pytest.mark.parametrize("rung", ["binary", "cooling", "settled", "drag"])
def test_rung_figures(drawn, tmp_path, rung):
    import importlib
    module = importlib.import_module(f"sandswim.crosscheck.{rung}")
    module.plot(CROSSCHECK, tmp_path / f"{rung}.png")
    (checks, written), = drawn
    check_figure(checks, written)
    if rung == "binary":
        # the title counts what it names: the presets of the table (rung 1's rows),
        # three calibrations in the legend
        from sandswim.crosscheck import read_csv
        n = len({r["preset"] for r in read_csv(CROSSCHECK / "binary.csv")})
        title = next(t for t, _ in checks["texts"] if t.startswith("stiff preset"))
        assert f"the {n} presets' means agree" in title, (n, title)


def test_field_plots_have_equal_panels_and_one_swimmer_convention(drawn, tmp_path):
    """Two frames of different heights (a lid lifted by a fast stroke), one with
    the swimmer's area in the field and one without: the panels are the same
    size and both draw the swimmer's disks filled white."""
    from sandswim import packing
    ms = []
    for height, group in ((15.0, None), (26.0, np.array([True, True, False, False]))):
        frame = {"box": ((0.0, 32.0), (0.0, height), (-0.5, 0.5)),
                 "id": np.array([1.0, 2.0, 3.0, 4.0]), "type": np.array([1.0, 1.0, 2.0, 2.0]),
                 "radius": np.array([0.5, 0.5, 1.0, 2.0]),
                 "x": np.array([3.0, 20.0, 12.0, 18.0]), "y": np.array([2.0, 9.0, 7.0, 8.0])}
        m = packing.measure_frame(frame, nx=64, ny=int(2 * height), sigma=0.5, threshold=0.7,
                                  radius=2.0, group=group)
        m.update(threshold=0.7, radius=2.0)
        ms.append(m)
    packing.plot_frames(ms, tmp_path / "field.png", titles=["a", "b"], window=(14.0, 16.0),
                        ncols=2, formats=("pdf",))
    (checks, written), = drawn
    check_figure(checks, written)
    assert len({p["size"] for p in checks["panels"]}) == 1
    for panel in checks["panels"]:
        disks = [c for c in panel["patches"]
                 if c.get_fill() and tuple(c.get_facecolor()) == (1.0, 1.0, 1.0, 1.0)]
        assert len(disks) == 2
