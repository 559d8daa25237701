"""sandswim._model, the model headers (src/model/*.h) for Python.

Each value is checked against an independent reference: the paper's text
(Shimada et al., Eq. (1) and the bulk case), a closed-form formula written
out here, or the C++ header's documented contract.
"""

import math

import pytest

from sandswim import _model

P = _model.PAPER


def test_paper_constants():
    # the paper: D+/D- = 2, L0+/L0- = 2, L0- = 2.5 D-, rho_swimmer 0.68,
    # epsilon_sand 0.7, rho_wall 100, grains 1 +- 0.15, V = 1.25 F (no slip)
    assert (P["DIAMETER_RATIO"], P["LENGTH_RATIO"], P["LMINUS_PER_DMINUS"]) == (2.0, 2.0, 2.5)
    assert (P["SWIMMER_DENSITY"], P["SAND_RESTITUTION"], P["LID_LINE_DENSITY"]) == (0.68, 0.7,
                                                                                  100.0)
    assert (P["GRAIN_DIAMETER"], P["GRAIN_POLYDISPERSITY"]) == (1.0, 0.15)
    assert P["NO_SLIP_VELOCITY_PER_F"] == 1.25
    assert (_model.grain_diameter_min(), _model.grain_diameter_max()) == (0.85, 1.15)


def test_derive_takes_the_papers_proportions_and_overrides():
    p = _model.StrokeParams.derive(8.0, 16.0)
    assert (p.dplus, p.dminus, p.lminus, p.lplus, p.period, p.deflate) == (8, 4, 10, 20, 16, 1)
    assert p.problem() == ""
    assert _model.StrokeParams.paper(8.0, 16.0).as_dict() == p.as_dict()
    # an override feeds what derives from it: L0- = 2.5 * 3, L0+ = 2 L0-
    q = _model.StrokeParams.derive(8.0, 16.0, dminus=3.0, deflate=0.5)
    assert (q.dminus, q.lminus, q.lplus, q.deflate) == (3.0, 7.5, 15.0, 0.5)
    r = _model.StrokeParams.derive(8.0, 16.0, lminus=11.0)
    assert (r.dminus, r.lminus, r.lplus) == (4.0, 11.0, 22.0)
    # NaN is "the paper's", like None
    assert _model.StrokeParams.derive(8.0, 16.0, lplus=math.nan).lplus == 20.0
    # F = D+/4T, S = pi D+^2/4
    assert p.frequency() == 0.125 and p.max_area() == pytest.approx(16 * math.pi, rel=1e-15)
    bad = _model.StrokeParams.derive(8.0, 16.0, dminus=9.0)
    assert bad.problem() == "dminus 9 must be smaller than dplus 8"
    with pytest.raises(ValueError, match="stroke: deflate 0 must be in"):
        _model.Stroke(_model.StrokeParams.derive(8.0, 16.0, deflate=0.0))


def test_stroke_at_reports_phase_numbers_and_eq1():
    s = _model.Stroke(_model.StrokeParams.paper(8.0, 16.0))
    a = s.at(8.0)     # halfway through A: L0 = L0- + (L0+ - L0-) / 2
    assert (a["stroke"], a["phase"], a["L0"], a["D_A"], a["D_P"]) == (0, 1, 15.0, 4.0, 8.0)
    assert a["L0_rate"] == 10.0 / 16.0
    b = s.at(20.0)    # B, 4 into it: anterior grows, posterior shrinks at 4/16
    assert (b["phase"], b["tphase"], b["D_A"], b["D_P"]) == (2, 4.0, 5.0, 7.0)
    d = s.at(64.0 + 48.0 + 1.0)    # stroke 1 open, phase D
    assert (d["stroke"], d["phase"]) == (1, 4)
    assert s.phase_start(5) == 80.0


def test_phase_segments_with_deflate():
    fast = _model.StrokeParams.derive(8.0, 16.0, deflate=0.25)
    # B and D split at deflate T = 4; A and C are one segment
    assert _model.phase_segments(fast, 1) == [(0.0, 4.0), (4.0, 16.0)]
    assert _model.phase_segments(fast, 3) == [(0.0, 4.0), (4.0, 16.0)]
    assert _model.phase_segments(fast, 0) == [(0.0, 16.0)]
    assert _model.phase_segment_count(fast, 2) == 1
    assert _model.phase_segments(_model.StrokeParams.paper(8.0, 16.0), 1) == [(0.0, 16.0)]
    with pytest.raises(IndexError):
        _model.phase_segment(fast, 0, 1)
    with pytest.raises(IndexError):
        _model.phase_segment(fast, 4, 0)


def test_mass_rules():
    p = _model.StrokeParams.paper(8.0, 16.0)
    area = lambda rho, d: rho * math.pi * d * d / 4.0   # noqa: E731
    assert _model.disk_mass(0.68, 5.0, 2) == pytest.approx(area(0.68, 5.0), rel=1e-15)
    assert _model.disk_mass(1.0, 2.0, 3) == pytest.approx(math.pi * 8 / 6, rel=1e-15)
    fixed, follow = _model.SwimmerMass.FIXED, _model.SwimmerMass.AREA
    # FIXED: the start shape, anterior at D-, posterior at D+, whatever d now
    assert _model.swimmer_disk_mass(fixed, 0.68, p, 0, 6.0, 2) == pytest.approx(area(0.68, 4.0))
    assert _model.swimmer_disk_mass(fixed, 0.68, p, 1, 6.0, 2) == pytest.approx(area(0.68, 8.0))
    assert _model.swimmer_disk_mass(follow, 0.68, p, 0, 6.0, 2) == pytest.approx(area(0.68, 6.0))
    assert _model.parse_swimmer_mass("fixed") == fixed
    assert _model.swimmer_mass_name(follow) == "area"
    with pytest.raises(ValueError, match="swimmer_mass 'heavy'"):
        _model.parse_swimmer_mass("heavy")
    # the data file's column: read_data's volume rule on 1.5 rho/d gives the area mass
    rho = _model.data_density_for_area(1.0, 0.9)
    assert rho == 1.5 / 0.9
    vol = _model.DataDensity.VOLUME
    assert _model.data_file_mass(vol, rho, 0.9) == pytest.approx(area(1.0, 0.9), rel=1e-15)
    assert _model.data_file_mass(_model.DataDensity.AREA, 1.0, 0.9) == area(1.0, 0.9)
    assert _model.parse_data_density("area") == _model.DataDensity.AREA


def test_contact_law():
    e = 0.7
    eta = _model.hooke_eta_for_restitution(e)
    # e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = eta / 2 (contact.h, closed form)
    zeta = -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)
    assert eta == pytest.approx(2 * zeta, rel=1e-15)
    assert _model.hooke_restitution_for_eta(eta) == pytest.approx(e, rel=1e-14)
    assert _model.hooke_eta_for_restitution(1.0) == 0.0
    c = _model.tsuji_input_for_restitution(e)
    assert _model.tsuji_polynomial(c) == pytest.approx(eta, rel=1e-12)
    # LAMMPS' Tsuji polynomial at 0: its constant term
    assert _model.tsuji_polynomial(0.0) == 1.2728
    hc = _model.HookeContact.with_restitution(1.0e4, e)
    meff = _model.effective_mass(2.0, 3.0)
    assert meff == 1.2
    assert hc.contact_time(meff) == pytest.approx(
        math.pi / math.sqrt(1.0e4 / 1.2 * (1 - zeta ** 2)), rel=1e-14)
    assert _model.HookeContact(100.0).energy(0.1) == pytest.approx(0.5)
    assert _model.restitution_problem("restitution_swimmer", 0.0) == \
        "restitution_swimmer 0 must be in (0, 1]"
    assert _model.restitution_problem("restitution_swimmer", 1.0) == ""
    # the presets' grain pair: two grains of 0.85 at area density 1
    m = math.pi * 0.85 ** 2 / 4
    assert _model.grain_pair_effective_mass(0.85) == pytest.approx(m / 2, rel=1e-15)
    assert _model.grain_contact_time(1.0e4, 0.85) == \
        _model.HookeContact.with_restitution(1.0e4, 0.7).contact_time(
            _model.grain_pair_effective_mass(0.85))
    assert _model.grain_tsuji_input() == c


def test_output_tables_and_phase_numbers():
    assert [_model.phase_number(i) for i in (-1, 0, 1, 2, 3)] == [0, 1, 2, 3, 4]
    assert _model.phase_letter(3) == "D"
    cols = _model.STROKE_COLUMNS
    assert cols[:7] == ("stroke", "time", "dx", "W", "V", "E", "F") and cols[-1] == "W_actuator"
    assert len(cols) == 16
    assert _model.stroke_file_columns() == " ".join(cols)
    out = _model.SWIMMER_OUTPUTS
    # fix swimmer: f_ID[2] = phase, f_ID[3] = L, f_ID[4] = L0 (docs, test_loading)
    assert len(out) == 45 and out[1] == "phase" and out[2] == "L" and out[3] == "L0"
    # the shortest text that reads back as the same double (Python's repr is one)
    assert _model.number_text(1 / 3) == repr(1 / 3) == "0.3333333333333333"
    assert (_model.number_text(0.1), _model.number_text(1.0e4)) == ("0.1", "10000")


def test_ledger_round_trip():
    led = _model.StrokeLedger()
    assert led.start((3.0, 4.0, 0.0), (1.0, 1.0, 0.0), 0)
    assert led.direction == (0.6, 0.8, 0.0)
    led.add_work(0, 1, 2.5)
    led.add_work(1, 3, -1.0)
    led.add_actuator(4.0)
    r = led.close(64.0, (1.6, 1.8, 0.0))
    # dx = (0.6, 0.8) . (0.6, 0.8) = 1
    assert (r.stroke, r.time, r.dx, r.work(), r.work_actuator) == (1, 64.0, pytest.approx(1.0),
                                                                   1.5, 4.0)
    assert led.completed == 1 and led.work_total(0, 1) == 2.5
    copy = _model.StrokeLedger()
    copy.set_fields(led.fields())
    assert copy.fields() == led.fields() and len(led.fields()) == _model.LEDGER_NFIELD
    assert not _model.StrokeLedger().start((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0)


def test_stroke_file_writer_errors_are_os_errors(tmp_path):
    p = _model.StrokeParams.paper(8.0, 16.0)
    w = _model.StrokeFileWriter()
    with pytest.raises(OSError, match="cannot open stroke file .*/no/such/dir/s.txt"):
        w.open(str(tmp_path / "no" / "such" / "dir" / "s.txt"), "edmd", p)
    other = tmp_path / "log.txt"
    other.write_text("step temp\n")
    with pytest.raises(OSError, match="is not a sandswim stroke file"):
        w.resume(str(other), "edmd", p, 1)
    assert other.read_text() == "step temp\n"     # not overwritten
    # a missing file is started fresh, header first
    fresh = tmp_path / "fresh.txt"
    w.resume(str(fresh), "lammps", p, 3)
    w.close()
    assert fresh.read_text() == _model.stroke_file_header("lammps", p)
    assert _model.StrokeFileWriter.resume_keep("step", 0) is None
