"""fix wall/disk computes what fix wall/gran computes for the decks' floor.

The claims: on random configurations of disks near the walls (centres above
the plane, below it within a radius, and beyond it, random velocities),
``fix wall/disk kn KN [damping G] yplane LO HI`` gives each atom the force of
``fix wall/gran granular hooke KN G damping velocity tangential
linear_nohistory 0 0 yplane LO HI``, bit for bit (its expressions in its
order; the terms it adds that are 0 change no bit), for a floor, a ceiling
and both, with and without the dashpot; 1000 steps of a bed falling on the
floor follow wall/gran's bit for bit on 1, 2 and 4 ranks; f_ID[1..4] (the
force on each wall, the contact counts) equal wall/gran's per-atom contact
sums, through thermo, fix ave/time and extract_fix; a disk at rest on a
damped floor presses it with its weight; bad input is an error naming the
keyword and value.
"""

import shutil
import subprocess
import sys

import numpy as np
import pytest

from conftest import env_with_python, error_line, run_lammps
from test_pair_granular_disk import DISK_HEAD, GRAIN_LINE, KN, read_atoms, write_bed

KN_WALL = 2.0e4

CONFIG = """
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p f p
read_data data.wall
pair_style none
{wall}
timestep 1e-5
compute fa all reduce sum {fsum}
thermo_style custom step {thermo}
thermo_modify norm no format float %.17g
dump d all custom 1 atoms.txt id fx fy fz
dump_modify d sort id format float %.17g
run 0
"""


def write_config(path, seed, lo=0.0, hi=6.0, n=400):
    """n disks (d on [0.5, 1.5]) with centres from lo - 1 to hi + 1 (above, on and
    beyond each plane), random velocities, box y from lo - 2 to hi + 2."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, 40.0, n)
    y = rng.uniform(lo - 1.0, hi + 1.0, n)
    d = rng.uniform(0.5, 1.5, n)
    v = rng.normal(0.0, 2.0, (n, 2))
    lines = ["wall/disk test configuration", "", f"{n} atoms", "1 atom types", "",
             "0 40 xlo xhi", f"{lo - 2.0!r} {hi + 2.0!r} ylo yhi", "-0.5 0.5 zlo zhi", "",
             "Atoms # sphere", ""]
    lines += [f"{k + 1} 1 {d[k]!r} {1.5 / d[k]!r} {x[k]!r} {y[k]!r} 0.0" for k in range(n)]
    lines += ["", "Velocities", ""]
    lines += [f"{k + 1} {v[k, 0]!r} {v[k, 1]!r} 0 0 0 0" for k in range(n)]
    path.write_text("\n".join(lines) + "\n")
    return y, d


def gran(gamma, lo, hi):
    return (f"fix w all wall/gran granular hooke {KN_WALL} {gamma} damping velocity "
            f"tangential linear_nohistory 0 0 yplane {lo} {hi} contacts")


def disk(gamma, lo, hi):
    return f"fix w all wall/disk kn {KN_WALL} damping {gamma} yplane {lo} {hi}"


def run_config(work, wall, outputs):
    fsum, thermo = outputs
    run_lammps(CONFIG.format(wall=wall, fsum=fsum, thermo=thermo), work)
    log = (work / "log.lammps").read_text().splitlines()
    row = next(log[k + 1] for k, ln in enumerate(log) if ln.split()[:1] == ["Step"])
    return read_atoms(work / "atoms.txt"), np.array([float(v) for v in row.split()[1:]])


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("gamma", [0.0, 3.0])
@pytest.mark.parametrize("lo, hi", [(0.0, "NULL"), ("NULL", 6.0), (0.0, 6.0)])
def test_forces_equal_wall_grans(tmp_path, seed, gamma, lo, hi):
    """Per-atom forces bit for bit wall/gran's; f_w[1..4] and the energy equal
    the sums of wall/gran's per-atom contacts (its fy, contact flag) to
    round-off, each contact booked to its wall (the nearer one)."""
    y, d = write_config(tmp_path / "data.wall", seed)
    lo_y = -np.inf if lo == "NULL" else lo
    hi_y = np.inf if hi == "NULL" else hi
    # the nearer wall and the signed distance, as wall/gran decides them
    lower = (y - lo_y) < (hi_y - y)
    dy = np.where(lower, y - lo_y, y - hi_y)
    touching = dy * dy <= (0.5 * d) ** 2
    assert touching.sum() >= 40 and (touching & (dy * np.where(lower, 1, -1) < 0)).sum() >= 10
    results = {}
    for name, wall, outputs in (
            # wall/gran's per-atom contacts: [1] the flag, [3] fy
            ("gran", gran(gamma, lo, hi), ("f_w[3] f_w[1]", "c_fa[1] c_fa[2]")),
            ("disk", disk(gamma, lo, hi), ("fx fy", "f_w f_w[1] f_w[2] f_w[3] f_w[4]"))):
        work = tmp_path / name
        work.mkdir()
        shutil.copy(tmp_path / "data.wall", work / "data.wall")
        results[name] = run_config(work, wall, outputs)
    (gran_atoms, (gran_fy, gran_count)), (disk_atoms, disk_row) = results["gran"], results["disk"]
    assert np.all(np.isfinite(gran_atoms))
    assert np.array_equal(disk_atoms, gran_atoms)
    assert int(gran_count) == touching.sum()
    energy, force_lo, force_hi, count_lo, count_hi = disk_row[:5]
    assert count_lo == (touching & lower).sum() and count_hi == (touching & ~lower).sum()
    assert count_lo + count_hi == gran_count
    # the force on the walls is the reaction to wall/gran's force on the atoms
    assert force_lo + force_hi == pytest.approx(-gran_fy, rel=1e-12, abs=1e-9)
    fy = disk_atoms[:, 2]
    assert force_lo == pytest.approx(-fy[touching & lower].sum(), rel=1e-12, abs=1e-9)
    assert force_hi == pytest.approx(-fy[touching & ~lower].sum(), rel=1e-12, abs=1e-9)
    delta = 0.5 * d[touching] - np.abs(dy[touching])
    assert energy == pytest.approx((0.5 * KN_WALL * delta ** 2).sum(), rel=1e-12)


def test_a_centre_on_the_plane_is_pushed_up(tmp_path):
    """y = 0 exactly: wall/gran's normal is 0/0 (NaN); wall/disk pushes the
    disk to the floor's side with kn r."""
    (tmp_path / "data.wall").write_text(
        "one disk on the plane\n\n1 atoms\n1 atom types\n\n0 4 xlo xhi\n-2 4 ylo yhi\n"
        "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n1 1 1.0 1.5 2.0 0.0 0.0\n")
    atoms, _ = run_config(tmp_path, disk(0.0, 0.0, "NULL"), ("fx", "c_fa"))
    assert atoms[0, 2] == KN_WALL * 0.5 and atoms[0, 1] == 0.0


FALLING = DISK_HEAD + """read_data data.bed
pair_style granular/disk
pair_coeff * * {grain}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix integrate all nve
fix gravity all gravity 1.0 vector 0 -1 0
{floor}
fix 2d all enforce2d
timestep 1.1e-4
run 1000
write_dump all custom final.txt id x y vx vy modify sort id format float %.17g
"""


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi),
                                    pytest.param(4, marks=pytest.mark.mpi)])
def test_trajectory_follows_wall_grans(tmp_path, nprocs):
    """1000 steps of a bed falling on the floor: wall/disk ends where wall/gran
    ends, bit for bit, on each rank count."""
    write_bed(tmp_path / "data.bed", type2=0.0)
    ends = {}
    for name, floor in (
            ("gran", f"fix floor all wall/gran granular hooke {KN_WALL} 0.0 damping velocity "
                     "tangential linear_nohistory 0 0 yplane 0.0 NULL"),
            ("disk", f"fix floor all wall/disk kn {KN_WALL} yplane 0.0 NULL")):
        work = tmp_path / name
        work.mkdir()
        shutil.copy(tmp_path / "data.bed", work / "data.bed")
        run_lammps(FALLING.format(grain=GRAIN_LINE, floor=floor), work, nprocs=nprocs)
        ends[name] = read_atoms(work / "final.txt")
    assert np.array_equal(ends["disk"], ends["gran"])


RESTING = """
units lj
dimension 2
atom_style sphere
boundary p f p
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 single 2.0 2.0 0.0
set atom 1 diameter 1.0 density 1.5
fix integrate all nve/disk gravity 1.0
fix floor all wall/disk kn {kn} damping 50.0 yplane 0.0 NULL
timestep 5e-4
fix ave all ave/time 1 100 40000 f_floor[1] f_floor[3] file ave.txt format " %.17g"
run 40000
"""

EXTRACT = """
import sys
import sandswim
lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
lmp.file(sys.argv[1])
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR
values = [lmp.extract_fix("floor", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, n) for n in range(4)]
values.append(lmp.extract_fix("floor", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR))
print(" ".join(repr(v) for v in values))
"""


def test_a_disk_at_rest_presses_the_floor_with_its_weight(tmp_path):
    """A disk of mass pi/4 settled on a damped floor under g = 1: f_floor[1] =
    -m g (1e-9: the dashpot has damped the bounce), its overlap m g / kn (the
    scalar: kn delta^2 / 2), one contact; the same numbers through fix
    ave/time and Python's extract_fix."""
    (tmp_path / "in.resting").write_text(RESTING.format(kn=KN_WALL))
    run_lammps(RESTING.format(kn=KN_WALL), tmp_path)
    row = np.loadtxt(tmp_path / "ave.txt")
    weight = np.pi / 4
    assert row[1] == pytest.approx(-weight, rel=1e-9) and row[2] == 1.0
    (tmp_path / "extract.py").write_text(EXTRACT)
    out = subprocess.run([sys.executable, "extract.py", "in.resting"], cwd=tmp_path, check=True,
                         capture_output=True, text=True, env=env_with_python(), timeout=300)
    force_lo, force_hi, count_lo, count_hi, energy = (float(v) for v in out.stdout.split())
    assert force_lo == pytest.approx(-weight, rel=1e-9)
    assert (force_hi, count_lo, count_hi) == (0.0, 1.0, 0.0)
    assert energy == pytest.approx(0.5 * weight ** 2 / KN_WALL, rel=1e-6)


ERRORS = """
units lj
dimension {dim}
atom_style {atom_style}
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 single 1 1 0
{mass}
{fix}
timestep {dt}
run 0
"""


@pytest.mark.parametrize("fix, message, extra", [
    ("fix w all wall/disk kn 1e4 yplane 0 NULL",
     "Fix wall/disk: is for 2d disks (dimension 2), this run is dimension 3; use fix wall/gran",
     {"dim": 3}),
    ("fix w all wall/disk kn 1e4 yplane 0 NULL",
     "Fix wall/disk: needs the atoms' radius (atom_style sphere)", {"atom_style": "atomic", "mass": "mass 1 1.0"}),
    ("fix w all wall/disk kn -5 yplane 0 NULL", "Fix wall/disk: kn -5 must be positive", {}),
    ("fix w all wall/disk kn stiff yplane 0 NULL", "Fix wall/disk: kn stiff must be a number", {}),
    ("fix w all wall/disk kn 1e4 damping -1 yplane 0 NULL",
     "Fix wall/disk: damping -1 must not be negative", {}),
    ("fix w all wall/disk kn 1e4 yplane 0", "Fix wall/disk: yplane needs two values, lo and hi "
     "(NULL: no wall)", {}),
    ("fix w all wall/disk kn 1e4 yplane NULL NULL",
     "Fix wall/disk: yplane NULL NULL gives no wall; give lo, hi or both", {}),
    ("fix w all wall/disk kn 1e4 yplane 3 1", "Fix wall/disk: yplane lo 3 must be below hi 1", {}),
    ("fix w all wall/disk kn 1e4 yplane low NULL", "Fix wall/disk: yplane lo low must be a number",
     {}),
    ("fix w all wall/disk yplane 0 NULL", "Fix wall/disk: needs kn (the wall's stiffness)", {}),
    ("fix w all wall/disk kn 1e4", "Fix wall/disk: needs yplane lo hi (NULL: no wall)", {}),
    ("fix w all wall/disk kn 1e4 kn 2e4 yplane 0 NULL",
     "Fix wall/disk: keyword kn given twice (kn 1e4 and kn 2e4)", {}),
    ("fix w all wall/disk kn 1e4 yplane 0 NULL tangential linear_nohistory",
     "Fix wall/disk: unknown keyword tangential (kn, damping or yplane; the disks are "
     "frictionless and the walls flat: use fix wall/gran for the rest)", {}),
    ("fix w all wall/disk kn 1e4 yplane 0 NULL",
     "Fix wall/disk: timestep 0.1 exceeds the stability limit", {"dt": 0.1}),
])
def test_bad_input_is_named(tmp_path, fix, message, extra):
    opts = {"dim": 2, "atom_style": "sphere", "dt": 0.001, "mass": "", **extra}
    script = ERRORS.format(fix=fix, **opts)
    if opts["dim"] == 3:
        script = script.replace("-0.5 0.5", "0 4")
    proc = run_lammps(script, tmp_path, check=False)
    assert proc.returncode != 0
    assert message in error_line(proc), error_line(proc)
