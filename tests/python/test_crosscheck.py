"""The cross-check ladder, rungs 1 and 2 (sandswim.crosscheck): fast checks.

Each test states its claim; the references are the presets' calibration
(potentials/README.md), the exact discrete map of velocity Verlet
(sandswim.crosscheck.binary) and Haff's law (sandswim.crosscheck.cooling).
"""

import signal
import subprocess
import sys
import time

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import _model, presets  # noqa: E402
from sandswim.crosscheck import atomic_file, binary, cooling, read_csv  # noqa: E402

TARGET = 0.7


def preset_dt(name, steps_per_contact):
    return presets.read_preset(presets.preset_path(name))["tc_grain"] / steps_per_contact


def test_lammps_follows_the_exact_verlet_map():
    """LAMMPS' restitution of each collision is the discrete map's, to round-off
    (so the map explains the spread, and the calibrations rest on it)."""
    values = presets.read_preset(presets.preset_path("stiff"))
    cases, e = binary.measure("stiff", preset_dt("stiff", 20), values["tsuji_grain"],
                              speeds=(1.0,), nphase=8)
    eta = _model.tsuji_polynomial(values["tsuji_grain"])
    for (d1, d2, v, phase), x in zip(cases, e):
        assert x == pytest.approx(
            binary.discrete_restitution(eta, binary.h_omega(20, d1, d2), phase), abs=1e-9)


def test_hard_preset_at_tc_over_150_is_calibrated():
    """potentials/README.md: at t_c/150 every collision gives e = 0.70 +- 0.005."""
    values = presets.read_preset(presets.preset_path("hard"))
    _, e = binary.measure("hard", preset_dt("hard", 150), values["tsuji_grain"],
                          speeds=(0.3, 3.0), nphase=8)
    assert np.max(np.abs(e - TARGET)) <= 0.005, e


def test_step_calibration_fixes_the_mean_not_the_spread():
    """At t_c/20 the Verlet-calibrated damping brings the mean closer to 0.7
    (measured: 0.6980 -> 0.7000), but the spread over phases, an edge effect
    of the dashpot, stays (std 0.0094 either way)."""
    dt = preset_dt("medium", 20)
    plain = presets.read_preset(presets.preset_path("medium"))["tsuji_grain"]
    calibrated = binary.tsuji_input_for_eta(binary.calibrated_eta(20, "verlet"))
    _, e0 = binary.measure("medium", dt, plain, speeds=(1.0,), nphase=16)
    _, e1 = binary.measure("medium", dt, calibrated, speeds=(1.0,), nphase=16)
    assert abs(e1.mean() - TARGET) < 0.5 * abs(e0.mean() - TARGET)
    assert abs(e0.mean() - TARGET) > 0.001
    assert e1.std() == pytest.approx(e0.std(), rel=0.05)
    assert e1.std() > 0.005


def test_verlet_calibration_is_exact_for_the_discrete_oscillator():
    """r^(pi/theta) of the calibrated eta is 0.7, and the calibrated eta tends
    to contact.h's continuous one at first order in the step (the dashpot
    lags by half a step): eta0 - eta = 0.040/N within 15 % (measured 0.0356
    at N = 20, 0.0402 at N = 10000)."""
    eta0 = _model.hooke_eta_for_restitution(TARGET)
    for n in binary.STEPS_PER_CONTACT:
        eta = binary.calibrated_eta(n, "verlet")
        assert binary.verlet_restitution(eta, binary.h_omega(n)) == pytest.approx(TARGET,
                                                                                  abs=1e-12)
        assert (eta0 - eta) * n == pytest.approx(0.040, rel=0.15)
    assert binary.calibrated_eta(10000, "verlet") == pytest.approx(eta0, rel=1e-4)


def test_elastic_spring_spread_is_small():
    """The spread comes from the dashpot: an elastic spring at t_c/20 spreads
    10 times less than the damped one (measured 0.0009 against 0.010)."""
    hw = binary.h_omega(20)
    elastic = binary.map_phase_restitutions(0.0, hw, 32)
    damped = binary.map_phase_restitutions(_model.hooke_eta_for_restitution(TARGET), hw, 32)
    assert elastic.std() < 0.1 * damped.std()


def test_edmd_cooling_follows_haff_early_on(tmp_path):
    """EDMD, the rung's gas (N = 784, phi = 0.3, e = 0.9, no TC), mean of three
    seeds, to t = t0: T(t) within 2.5 % of Haff's law with a t0 fitted on the
    run (measured at most 1.7 %), and the fitted t0 within 6 % of the
    kinetic-theory t0 (Enskog collision frequency with Henderson's g;
    measured +1.0 to +4.3 % for four triples of seeds; EdmdPhysics.HaffCoolingLaw
    found -0.3 to +4.0 % with 2500 disks).  Early times only: clustering
    slows the decay later."""
    t0 = cooling.haff_t0()
    times = np.concatenate([[0.0], np.linspace(0.05, 1.0, 12) * t0])
    runs = []
    for seed in (11, 12, 13):
        data = tmp_path / f"data.gas{seed}"
        cooling.initial_state(data, seed=seed)
        runs.append(cooling.run_edmd(data, times))
    T = np.mean(runs, axis=0)
    assert T[0] == pytest.approx(cooling.T0, rel=1e-12)
    fitted = cooling.fit_t0(times, T, t0)
    assert fitted == pytest.approx(t0, rel=0.06)
    np.testing.assert_allclose(T, cooling.haff(times, fitted, T[0]), rtol=0.025)


def test_dem_medium_cools_slower_than_edmd(tmp_path):
    """One initial state in both engines: at t = 0.39 (0.2 t0) the medium
    preset's E = (KE + spring energy)/N is above EDMD's T by more than 3 %
    (rung 2 measured +6.2 % over 5 seeds, SEM 0.8 %), and the DEM's own
    restitution at its step is 0.9 to 3e-5 (the exact map), so the gap is not
    the step's: it is the contact's duration."""
    data = tmp_path / "data.gas"
    cooling.initial_state(data, seed=1)
    times = np.array([0.0, 0.2 * cooling.haff_t0()])
    T_edmd = cooling.run_edmd(data, times)
    T_dem, E_dem = cooling.run_dem(data, times, "medium").T
    assert E_dem[0] == pytest.approx(cooling.T0, rel=1e-12)
    assert E_dem[1] > 1.03 * T_edmd[1]
    assert E_dem[1] < 1.10 * T_edmd[1]


def test_dem_cools_slower_as_contacts_last_longer():
    """The committed rung-2 table: DEM's fitted t0 exceeds EDMD's, and the
    excess shrinks with the contact time (medium > stiff > hard)."""
    rows = {r["engine"]: r for r in read_csv(
        presets.source_dir() / "results" / "crosscheck" / "cooling_t0.csv")}
    ratios = [rows[f"dem_{p}"]["ratio_to_edmd"] for p in ("medium", "stiff", "hard")]
    assert ratios[0] > ratios[1] > ratios[2] > 1.0


def test_atomic_file_leaves_nothing_when_interrupted(tmp_path):
    """A run that fails while writing leaves neither its file nor a temporary."""
    path = tmp_path / "x.csv"
    with pytest.raises(KeyboardInterrupt):
        with atomic_file(path) as fh:
            fh.write("half a ")
            raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_run_interrupted_in_measure_leaves_no_file(tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(binary, "measure", interrupted)
    with pytest.raises(KeyboardInterrupt):
        binary.run_one(tmp_path, "soft", 150, "none")
    assert not (tmp_path / "runs" / binary.run_name("soft", 150, "none")).exists()


def _cli(out, *args):
    return [sys.executable, "-m", "sandswim.crosscheck", "binary", "--out", str(out), "--quiet",
            "--presets", "soft", *args]


def test_cli_skips_a_finished_run(tmp_path):
    """A second sweep finds the run file and leaves it untouched."""
    subprocess.run(_cli(tmp_path, "--steps", "150", "--calibrations", "none"), check=True,
                   timeout=120)
    run = tmp_path / "runs" / binary.run_name("soft", 150, "none")
    stamp = run.stat().st_mtime_ns
    rows = read_csv(tmp_path / "binary.csv")
    assert len(rows) == 1 and abs(rows[0]["mean"] - TARGET) < 0.001
    subprocess.run(_cli(tmp_path, "--steps", "150", "--calibrations", "none"), check=True,
                   timeout=120)
    assert run.stat().st_mtime_ns == stamp


def test_cli_killed_leaves_only_whole_files(tmp_path):
    """SIGKILL in the middle of a sweep: every run file there is whole (all its
    rows), and a rerun completes the sweep."""
    args = _cli(tmp_path, "--steps", "20", "30", "50", "100", "150", "--calibrations", "none")
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    runs = tmp_path / "runs"
    deadline = time.time() + 120
    while time.time() < deadline and not (runs.exists() and any(runs.glob("*.csv"))):
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_rows = len(binary.PAIRS) * len(binary.SPEEDS) * binary.NPHASE
    done = sorted(runs.glob("*.csv"))
    assert done, "no run finished before the kill"
    for path in done:
        assert len(read_csv(path)) == n_rows, path
    subprocess.run(args, check=True, timeout=120)
    assert len(list(runs.glob("*.csv"))) == 5
    assert len(read_csv(tmp_path / "binary.csv")) == 5
