"""fix swimmer's virial goes through Fix::v_tally: the global pressure is what
it was, and the per-atom virial (compute stress/atom) sums to the global one.

A damped 2D bed around a stroking swimmer with inelastic swimmer contacts,
grains with thermal velocities; 300 steps cross all four phases (T = 0.05 at
dt 5e-4 is 100 steps).  Thermo prints every 50 steps:
  press, the virial pressure (compute pressure NULL virial), the fix's part
  alone (compute pressure NULL fix), and the sums of compute stress/atom with
  the keywords virial and fix.
Sum rule: sum_i stress_i[ab] = -V P_virial[ab] (stress/atom is -(virial),
the pressure compute divides by the area V = 24 x 24) for the whole virial
and for the fix's part alone, exact up to round-off.
"""

import re

import numpy as np
import pytest

from conftest import run_lammps
from test_fix_swimmer_support import bed_script

AREA = 24.0 * 24.0
COLUMNS = ["step", "press", "pv1", "pv2", "pv4", "sv1", "sv2", "sv4", "pf1", "pf2", "pf4",
           "sf1", "sf2", "sf4", "contacts"]

# the same deck with the build before the virial went through v_tally
# (/work/base-build/lmp_sandswim, 2026-12-15): press and the fix's pressure
# tensor (xx, yy, xy) at steps 50 .. 300.  The trajectory does not depend on
# how the virial is tallied, so these agree to the round-off of the sums.
BEFORE = {
    50: (118.73551358688134, 168.32552277967559, 14.69244908120498, -0.2874128984584744),
    100: (206.34320796481529, 175.88750170454998, 17.228768932181303, -1.6441893895345736),
    150: (50.509911595686596, -219.74764156094454, 12.741493181489673, -1.944296737337176),
    200: (184.83258316848978, -45.34343698243574, 21.330748501065326, -0.73086393447132669),
    250: (249.01197637921004, -19.983521605194451, 2.4674153424614222, 0.68368079379169588),
    300: (284.15843407673367, -6.6629685633489917, 6.7567568105324369, -0.40416749250924039),
}


def deck():
    text = bed_script(box=24.0, dplus=4.0, period=0.05, dt=5.0e-4, grain_damp=0.3,
                      swimmer="restitution 0.8", hole=0.2,
                      commands="velocity grains create 0.5 4321 loop geom")
    return text + """compute s all stress/atom NULL virial
compute ssum all reduce sum c_s[1] c_s[2] c_s[4]
compute sf all stress/atom NULL fix
compute sfsum all reduce sum c_sf[1] c_sf[2] c_sf[4]
compute pv all pressure NULL virial
compute pf all pressure NULL fix
thermo_style custom step press c_pv[1] c_pv[2] c_pv[4] c_ssum[1] c_ssum[2] c_ssum[3] &
  c_pf[1] c_pf[2] c_pf[4] c_sfsum[1] c_sfsum[2] c_sfsum[3] f_sw[32]
thermo_modify norm no format float %.17g
thermo 50
run 300
"""


def thermo_rows(tmp_path, nprocs):
    proc = run_lammps(deck(), tmp_path, nprocs=nprocs)
    rows = {}
    for line in proc.stdout.splitlines():
        parts = line.split()
        if len(parts) == len(COLUMNS) and re.fullmatch(r"\d+", parts[0]):
            rows[int(parts[0])] = dict(zip(COLUMNS, map(float, parts)))
    assert sorted(rows) == [0, 50, 100, 150, 200, 250, 300]
    return rows


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi)])
def test_per_atom_virial_sums_to_the_global_virial(tmp_path, nprocs):
    rows = thermo_rows(tmp_path, nprocs)
    for step in (50, 100, 150, 200, 250, 300):
        r = rows[step]
        assert r["contacts"] > 0, step
        for k in ("1", "2", "4"):
            # the fix's part alone, and the whole virial (pair + fix)
            assert r["sf" + k] == pytest.approx(-AREA * r["pf" + k], rel=1e-10, abs=1e-9), \
                (step, k)
            assert r["sv" + k] == pytest.approx(-AREA * r["pv" + k], rel=1e-10, abs=1e-9), \
                (step, k)
        # the fix's virial is a real part of the pressure here
        assert abs(r["pf1"]) > 1.0


def test_global_pressure_is_unchanged(tmp_path):
    rows = thermo_rows(tmp_path, 1)
    for step, (press, pf1, pf2, pf4) in BEFORE.items():
        r = rows[step]
        assert r["press"] == pytest.approx(press, rel=1e-12), step
        got = np.array([r["pf1"], r["pf2"], r["pf4"]])
        assert np.allclose(got, [pf1, pf2, pf4], rtol=1e-12, atol=1e-12), (step, got)


@pytest.mark.mpi
def test_global_pressure_on_2_ranks_is_the_1_rank_pressure(tmp_path):
    one = tmp_path / "one"
    two = tmp_path / "two"
    one.mkdir()
    two.mkdir()
    r1 = thermo_rows(one, 1)
    r2 = thermo_rows(two, 2)
    for step in (50, 100, 150, 200, 250, 300):
        # summation order differs across ranks; 300 steps of a damped bed keep
        # that round-off small
        assert r2[step]["press"] == pytest.approx(r1[step]["press"], rel=1e-8), step
        assert r2[step]["pf1"] == pytest.approx(r1[step]["pf1"], rel=1e-8, abs=1e-8), step
