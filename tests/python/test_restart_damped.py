"""fix swimmer: a damped bed resumes as the uninterrupted run (issue 9, "A LAMMPS
resume of a damped bed is not the uninterrupted run").

Velocity Verlet evaluates the forces of step n at v(n-1/2); the restart file
holds v(n), and LAMMPS' setup of the resumed run evaluated the pair style's
damping at v(n).  Measured on this scene (the elastic restart test's bed with
pair granular damping 0.3), before fix swimmer kept v(n-1/2) for the resume:
max |dv| 2.8e-6 ten steps after read_restart and 3.3e-2 after 1100 steps; the
same bed without fix swimmer gave 3.3e-7 after ten steps (LAMMPS, not the fix).
With the half-step velocities in the restart file: 2.5e-13 and 4.1e-9, the
round-off of the elastic resume (7.1e-9 after 1100 steps; the resumed setup
builds its neighbor lists afresh, which reorders the force sums).
"""

import re

import numpy as np
import pytest

from conftest import run_lammps
from test_fix_swimmer_support import PHYSICS, V, atoms, bed_script, fix_vector, make_lammps

N = 1100    # steps per half; period 0.25 at dt 5e-4 -> a stroke is 2000 steps
DAMP = 0.3
SCENE = dict(dplus=4.0, period=0.25, dt=5.0e-4, spacing=1.1, dmin=0.9, dmax=1.0, hole=0.5,
             box=24.0, kn=1.0e4, grain_damp=DAMP, swimmer="file {path}",
             commands="atom_modify sort 0 0.0")

REDECLARE = f"""atom_modify sort 0 0.0
pair_style granular
pair_coeff * * hooke 10000.0 {DAMP} tangential linear_nohistory 0 0
pair_coeff * 2 hooke 10000.0 {DAMP} tangential linear_nohistory 0 0 cutoff 1.0
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
fix sw g_sw swimmer dplus 4.0 period 0.25 kn 10000.0 file {{path}}
fix nve all nve/sphere disc
fix twod all enforce2d
timestep 0.0005
"""


def deck(path):
    scene = dict(SCENE)
    scene["swimmer"] = scene["swimmer"].format(path=path)
    return bed_script(**scene)


def min_image(d, box=24.0):
    return d - box * np.round(d / box)


def resume(tmp_path, steps, between=""):
    """N steps, write_restart (after ``between``), a new LAMMPS, ``steps`` more."""
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "first.txt"))
    lmp.command(f"run {N}")
    if between:
        lmp.commands_string(between)
    lmp.command(f"write_restart {tmp_path / 'swim.restart'}")
    lmp.close()
    lmp = make_lammps()
    lmp.command(f"read_restart {tmp_path / 'swim.restart'}")
    lmp.commands_string(REDECLARE.format(path=tmp_path / "second.txt"))
    lmp.command(f"run {steps}")
    out = fix_vector(lmp), atoms(lmp)
    lmp.close()
    return out


def straight(tmp_path, steps):
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "ref.txt"))
    lmp.command(f"run {steps}")
    out = fix_vector(lmp), atoms(lmp)
    lmp.close()
    return out


def test_damped_resume_continues_as_the_single_run(tmp_path):
    # ten steps after read_restart: round-off (2.5e-13 measured; 2.8e-6 before)
    _, ref_a = straight(tmp_path, N + 10)
    _, new_a = resume(tmp_path, 10)
    assert np.all(ref_a["id"] == new_a["id"])
    vmax = np.abs(ref_a["v"]).max()
    assert np.abs(new_a["v"] - ref_a["v"]).max() < 1.0e-11 * vmax

    # N steps after it, across the end of stroke 1: the elastic resume's tolerance
    # (1e-9 relative; 4.1e-9 absolute = 1.6e-10 of max |v| measured, 3.3e-2 before)
    ref_v, ref_a = straight(tmp_path, 2 * N)
    new_v, new_a = resume(tmp_path, N)
    assert ref_v[V["stroke"]] == 1 and ref_v[V["W"]] != 0.0
    scale = np.maximum(np.abs(ref_v), 1.0)
    names = {i: n for n, i in V.items()}
    bad = [i for i in PHYSICS if abs(new_v[i] - ref_v[i]) > 1.0e-9 * scale[i]]
    assert len(bad) == 0, [(names[i], ref_v[i], new_v[i]) for i in bad]
    ref_row = (tmp_path / "ref.txt").read_text().splitlines()[-1].split()
    new_row = (tmp_path / "second.txt").read_text().splitlines()[-1].split()
    assert ref_row[0] == new_row[0] == "1"
    assert np.allclose(np.array(new_row, float), np.array(ref_row, float), rtol=1e-9, atol=1e-9)
    assert np.abs(min_image(new_a["x"] - ref_a["x"])).max() < 1.0e-9
    assert np.abs(new_a["v"] - ref_a["v"]).max() < 1.0e-9 * max(1.0, np.abs(ref_a["v"]).max())


def test_velocities_changed_before_write_restart_resume_as_lammps_does(tmp_path):
    # a velocity set after the run: the kept v(n-1/2) no longer belongs to this
    # state; the resume says so and evaluates the setup at v(n), as LAMMPS does
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "first.txt"))
    lmp.command(f"run {N}")
    lmp.command("set atom 3 vx 0.5")
    lmp.command(f"write_restart {tmp_path / 'swim.restart'}")
    lmp.close()
    script = (f"read_restart {tmp_path / 'swim.restart'}\n"
              + REDECLARE.format(path=tmp_path / "second.txt") + "run 10\n")
    proc = run_lammps(script, tmp_path)
    assert re.search(r"WARNING: Fix swimmer: the restart file holds no half-step velocities "
                     r"for some atoms", proc.stdout), proc.stdout[-2000:]
    # an untouched file resumes without that warning
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "first.txt"))
    lmp.command(f"run {N}")
    lmp.command(f"write_restart {tmp_path / 'swim.restart'}")
    lmp.close()
    proc = run_lammps(script, tmp_path)
    assert "half-step velocities" not in proc.stdout, proc.stdout[-2000:]


@pytest.mark.mpi
def test_damped_resume_on_two_ranks(tmp_path):
    # the kept velocities travel with their atoms (read_restart spreads them over
    # the ranks, the setup's exchange moves them): 4.1e-9 measured, as on one rank
    scene = dict(SCENE)
    scene["swimmer"] = "file s.txt"
    base = bed_script(**scene)
    dump = "write_dump all custom {} id x y vx vy modify sort id format float %.17g\n"
    run_lammps(base + f"run {2 * N}\n" + dump.format("ref.dump"), tmp_path, nprocs=2,
               name="in.ref")
    run_lammps(base + f"run {N}\nwrite_restart r.restart\n", tmp_path, nprocs=2,
               name="in.first")
    proc = run_lammps("read_restart r.restart\n" + REDECLARE.format(path="s2.txt")
                      + f"run {N}\n" + dump.format("res.dump"), tmp_path, nprocs=2,
                      name="in.second")
    assert "half-step velocities" not in proc.stdout
    ref = np.loadtxt(tmp_path / "ref.dump", skiprows=9)
    res = np.loadtxt(tmp_path / "res.dump", skiprows=9)
    assert np.all(ref[:, 0] == res[:, 0])
    assert np.abs(min_image(res[:, 1:3] - ref[:, 1:3])).max() < 1.0e-9
    vmax = np.abs(ref[:, 3:5]).max()
    assert np.abs(res[:, 3:5] - ref[:, 3:5]).max() < 1.0e-9 * max(1.0, vmax)


def test_damped_resume_with_two_swimmers(tmp_path):
    # the first swimmer fix keeps and restores the bed's velocities, the second
    # neither (nor warns): both swimmers continue as in the single run
    two = dict(SCENE)
    del two["swimmer"]
    two["swimmers"] = [("sw", [12.0, 6.0, 0.0], 0, ""), ("sw2", [12.0, 18.0, 0.0], 0, "")]
    base = bed_script(**two)
    redeclare = REDECLARE.replace(" file {path}", "") + (
        "fix sw2 g_sw2 swimmer dplus 4.0 period 0.25 kn 10000.0\n")
    dump = "write_dump all custom {} id x y vx vy modify sort id format float %.17g\n"
    run_lammps(base + f"run {N + 10}\n" + dump.format("ref.dump"), tmp_path, name="in.ref")
    run_lammps(base + f"run {N}\nwrite_restart r.restart\n", tmp_path, name="in.first")
    proc = run_lammps("read_restart r.restart\n" + redeclare + "run 10\n" + dump.format("res.dump"),
                      tmp_path, name="in.second")
    assert "half-step velocities" not in proc.stdout, proc.stdout[-2000:]
    ref = np.loadtxt(tmp_path / "ref.dump", skiprows=9)
    res = np.loadtxt(tmp_path / "res.dump", skiprows=9)
    assert np.all(ref[:, 0] == res[:, 0])
    assert np.abs(res[:, 3:5] - ref[:, 3:5]).max() < 1.0e-11 * np.abs(ref[:, 3:5]).max()


def test_two_run_commands_continue_as_one(tmp_path):
    # the same setup at v(n) between two run commands of one input: run N + 10
    # equals run N, run 10 (2.8e-6 apart before, measured; now round-off)
    _, ref_a = straight(tmp_path, N + 10)
    lmp = make_lammps()
    lmp.commands_string(deck(tmp_path / "split.txt"))
    lmp.command(f"run {N}")
    lmp.command("run 10")
    new_a = atoms(lmp)
    lmp.close()
    assert np.all(ref_a["id"] == new_a["id"])
    assert np.abs(new_a["v"] - ref_a["v"]).max() < 1.0e-11 * np.abs(ref_a["v"]).max()
