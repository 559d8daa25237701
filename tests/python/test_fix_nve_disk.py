"""fix nve/disk integrates what fix nve + fix enforce2d + fix gravity integrate.

The claims: velocity Verlet of x and y with the gravity keyword gives the
trajectory of ``fix nve`` + ``fix enforce2d`` + ``fix gravity G vector 0 -1
0`` bit for bit (fix nve's expressions, and gravity added in post_force at
the fix's place in the fix list, where fix gravity adds it, so every force
is summed in the same order), on 1, 2 and 4 MPI ranks; the rank counts agree
with each other to round-off (the pair forces of ghost atoms are summed in
another order); per-type masses work as per-atom ones; the group is
respected; every force of the bulk deck has fz = 0 exactly, so z and vz stay
0 without fix enforce2d; fix swimmer and fix wall/lid run with it (in.bulk
with the lean lines follows in.bulk bit for bit); a restart needs no state
of the fix; bad input is an error naming the keyword and value.
"""

import re
import shutil

import numpy as np
import pytest

from conftest import SOURCE, error_line, run_lammps
from test_pair_granular_disk import (DISK_HEAD, GRAIN_LINE, KN, read_atoms, read_atoms_from_data,
                                     write_bed)

FALLING_BED = DISK_HEAD + """read_data data.bed
pair_style granular/disk
pair_coeff * * {grain}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
{group}
{integrator}
fix floor all wall/gran granular hooke {kn} 0.0 damping velocity &
  tangential linear_nohistory 0 0 yplane 0.0 NULL
timestep 1.1e-4
run {steps}
write_dump all custom final.txt id x y z vx vy vz modify sort id format float %.17g
"""

OLD = ("fix integrate {group} nve\nfix gravity {group} gravity 1.0 vector 0 -1 0\n"
       "fix 2d all enforce2d")
NEW = "fix integrate {group} nve/disk gravity 1.0"


@pytest.fixture(scope="module")
def bed(tmp_path_factory):
    """169 polydisperse disks, jittered lattice, random velocities, y from 0.45:
    the lowest row starts on the floor."""
    tmp = tmp_path_factory.mktemp("bed")
    write_bed(tmp / "data.bed", type2=0.0)
    return tmp / "data.bed"


def run_bed(tmp_path, bed, name, integrator, nprocs=1, group="all", steps=1000, extra=""):
    work = tmp_path / name
    work.mkdir()
    shutil.copy(bed, work / "data.bed")
    script = FALLING_BED.format(grain=GRAIN_LINE, kn=2 * KN, steps=steps, group=extra,
                                integrator=integrator.format(group=group))
    run_lammps(script, work, nprocs=nprocs)
    return read_atoms(work / "final.txt")


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi),
                                    pytest.param(4, marks=pytest.mark.mpi)])
def test_follows_nve_enforce2d_gravity_bit_for_bit(tmp_path, bed, nprocs):
    """1000 steps of a bed falling under g = 1 onto the floor (a chaotic bed:
    any difference would grow): nve/disk gravity 1 ends where fix nve + fix
    enforce2d + fix gravity end, bit for bit, on each rank count."""
    old = run_bed(tmp_path, bed, "old", OLD, nprocs)
    new = run_bed(tmp_path, bed, "new", NEW, nprocs)
    start = read_atoms_from_data(bed)
    assert np.abs(new[:, 1:3] - start).max() > 1e-3    # the bed moved
    assert np.array_equal(new, old)


@pytest.mark.mpi
def test_rank_counts_agree_to_round_off(tmp_path, bed):
    """1, 2 and 4 ranks: the same trajectory to round-off (measured 4e-13 after
    1000 steps; the pair style sums ghost forces in another order, and the
    chaotic bed amplifies it), z and vz exactly 0 on all."""
    ends = [run_bed(tmp_path, bed, f"np{n}", NEW, n) for n in (1, 2, 4)]
    for end in ends[1:]:
        np.testing.assert_allclose(end, ends[0], rtol=0, atol=1e-9)
    for end in ends:
        assert (end[:, 3] == 0.0).all() and (end[:, 6] == 0.0).all()


def test_group_is_respected(tmp_path, bed):
    """Atoms outside the group neither move nor fall: the run equals fix nve +
    enforce2d + gravity on the same group bit for bit, and the others stay put."""
    group = "group moving id > 40"
    old = run_bed(tmp_path, bed, "old", OLD, group="moving", extra=group)
    new = run_bed(tmp_path, bed, "new", NEW, group="moving", extra=group)
    assert np.array_equal(new, old)
    start = read_atoms_from_data(bed)
    assert np.array_equal(new[:40, 1:3], start[:40])
    assert np.abs(new[40:, 1:3] - start[40:]).max() > 1e-3


PER_TYPE = """
units lj
dimension 2
atom_style atomic
boundary p p p
lattice sq 0.8
region box block 0 12 0 12 -0.5 0.5
create_box 2 box
create_atoms 1 box
set type 1 type/fraction 2 0.3 2021
mass 1 1.0
mass 2 2.5
velocity all create 1.0 4928459 loop geom
pair_style lj/cut 2.5
pair_coeff * * 1.0 1.0
{integrator}
timestep 0.005
run 500
write_dump all custom final.txt id x y z vx vy vz modify sort id format float %.17g
"""


def test_per_type_masses(tmp_path):
    """atom_style atomic with per-type masses (a Lennard-Jones liquid, two
    masses): bit for bit fix nve + enforce2d + gravity."""
    ends = {}
    for name, integrator in (("old", OLD.format(group="all").replace("1.0 vector", "0.5 vector")),
                             ("new", NEW.format(group="all").replace("1.0", "0.5"))):
        work = tmp_path / name
        work.mkdir()
        run_lammps(PER_TYPE.format(integrator=integrator), work)
        ends[name] = read_atoms(work / "final.txt")
    assert np.array_equal(ends["new"], ends["old"])


def test_gravitational_energy_is_fix_gravitys(tmp_path, bed):
    """The scalar f_ID is the gravitational energy sum m g y, fix gravity's."""
    work = tmp_path / "energy"
    work.mkdir()
    shutil.copy(bed, work / "data.bed")
    script = FALLING_BED.format(grain=GRAIN_LINE, kn=2 * KN, steps=100, group="",
                                integrator=NEW.format(group="all") +
                                "\nfix g all gravity 1.0 vector 0 -1 0\nfix_modify g energy no\n"
                                "compute z all property/atom z\n")
    script = script.replace("run 100", "run 100\nvariable gravity_disk equal f_integrate\n"
                            "variable gravity_fix equal f_g\n"
                            'print "$(v_gravity_disk:%.17g) $(v_gravity_fix:%.17g)" '
                            "file energy.txt")
    run_lammps(script, work)
    ours, theirs = np.loadtxt(work / "energy.txt")
    assert theirs > 10.0
    assert ours == pytest.approx(theirs, rel=1e-13)


def bulk_deck(lean, steps, extra=""):
    """examples/bulk/in.bulk, which runs the lean lines (fix nve/disk gravity 1
    and fix wall/disk); not lean: the stock lines they replace (fix nve,
    fix enforce2d, fix gravity and fix wall/gran at the same places)."""
    text = (SOURCE / "examples" / "bulk" / "in.bulk").read_text()
    if not lean:
        for new, old in (
                ("fix             integrate all nve/disk gravity 1\n",
                 "fix             integrate all nve\nfix             twod all enforce2d\n"),
                ("fix             guard grains check/timestep/gran 1000\n",
                 "fix             guard grains check/timestep/gran 1000\n"
                 "fix             gravity all gravity 1 vector 0 -1 0\n"),
                ("fix             bottom all wall/disk kn ${kn_wall} yplane 0.0 NULL\n",
                 "fix             bottom all wall/gran granular hooke ${kn_wall} 0.0 damping "
                 "velocity tangential linear_nohistory 0 0 yplane 0.0 NULL\n")):
            assert new in text, new
            text = text.replace(new, old)
    return text.replace("dump_modify     traj sort id\n", "dump_modify     traj sort id\n" + extra)


def run_bulk(tmp_path, name, lean, steps=400, extra="", nprocs=1):
    work = tmp_path / name
    work.mkdir()
    for f in ("data.bulk", "data.bulk.lmp"):
        shutil.copy(SOURCE / "examples" / "bulk" / f, work / f)
    run_lammps(bulk_deck(lean, steps, extra), work, name="in.bulk", nprocs=nprocs,
               args=["-var", "potentials", str(SOURCE / "potentials"), "-var", "steps",
                     str(steps), "-var", "image", "no", "-var", "restart_every", "0"])
    return work


def test_bulk_deck_with_swimmer_and_lid(tmp_path):
    """in.bulk (fix swimmer integrated by the group-all integrator, its radii
    and masses changing each step; fix wall/lid, which takes g from fix
    nve/disk; the floor) as committed, with fix nve/disk gravity 1 and fix
    wall/disk, against the stock fix nve, enforce2d, gravity and wall/gran:
    the same dump and the same swimmer and lid outputs, bit for bit."""
    outputs = ("fix lean_out all print 100 \"$(f_sw[3]:%.17g) $(f_sw[5]:%.17g) "
               "$(f_lid[1]:%.17g) $(f_lid[4]:%.17g)\" file outputs.txt screen no\n"
               "dump final all custom 400 final.txt id x y vx vy fx fy\n"
               "dump_modify final sort id format float %.17g\n")
    old = run_bulk(tmp_path, "old", False, extra=outputs)
    new = run_bulk(tmp_path, "new", True, extra=outputs)
    assert (new / "final.txt").read_text() == (old / "final.txt").read_text()
    assert (new / "outputs.txt").read_text() == (old / "outputs.txt").read_text()
    assert len((new / "outputs.txt").read_text().splitlines()) >= 4


def test_every_force_of_the_bulk_deck_has_fz_zero(tmp_path):
    """Without fix enforce2d: the pair style, fix swimmer (its contacts' dz = 0),
    fix wall/disk's yplane floor (dz = 0), fix wall/lid (y only) and the
    gravity keyword add no z force, exactly; z and vz stay 0."""
    dump = ("dump zcheck all custom 20 z.txt id z vz fz\n"
            "dump_modify zcheck format float %.17g\n")
    work = run_bulk(tmp_path, "z", True, steps=200, extra=dump)
    rows = [ln.split() for ln in (work / "z.txt").read_text().splitlines()
            if re.match(r"^\d+ ", ln)]
    values = np.array([[float(v) for v in r[1:]] for r in rows])
    assert len(values) >= 10 * 1110
    assert (values == 0.0).all()


RESTART = DISK_HEAD + """{setup}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix integrate all nve/disk gravity 1.0
fix floor all wall/gran granular hooke {kn} 0.0 damping velocity &
  tangential linear_nohistory 0 0 yplane 0.0 NULL
timestep 1.1e-4
{before}
run 300
write_dump all custom final.txt id x y vx vy modify sort id format float %.17g
"""


def test_restart_needs_no_state(tmp_path, bed):
    """The fix keeps no state: a run read from a restart file, the fix declared
    again, continues the written run bit for bit."""
    setup = f"read_data data.bed\npair_style granular/disk\npair_coeff * * {GRAIN_LINE}"
    ends = {}
    for name, script in (("written", RESTART.format(setup=setup, kn=2 * KN,
                                                    before="run 300\nwrite_restart bed.restart")),
                         ("read", RESTART.format(setup="read_restart bed.restart", kn=2 * KN,
                                                 before=""))):
        work = tmp_path / name
        work.mkdir()
        shutil.copy(bed, work / "data.bed")
        if name == "read":
            shutil.copy(tmp_path / "written" / "bed.restart", work / "bed.restart")
        run_lammps(script, work)
        ends[name] = read_atoms(work / "final.txt")
    assert np.array_equal(ends["read"], ends["written"])


ERRORS = """
units lj
dimension {dim}
atom_style sphere
region box block 0 4 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 single 1 1 0
{fix}
run 0
"""


@pytest.mark.parametrize("dim, fix, message", [
    (3, "fix i all nve/disk",
     "Fix nve/disk: is for 2d disks (dimension 2), this run is dimension 3; use fix nve or "
     "fix nve/sphere"),
    (2, "fix i all nve/disk gravity abc", "Fix nve/disk: gravity abc must be a number"),
    (2, "fix i all nve/disk gravity 1e400", "Fix nve/disk: gravity 1e400 must be a finite number"),
    (2, "fix i all nve/disk gravity", "Fix nve/disk: keyword gravity needs a value"),
    (2, "fix i all nve/disk gravity 1 gravity 2",
     "Fix nve/disk: keyword gravity given twice (gravity 1 and gravity 2)"),
    (2, "fix i all nve/disk angmom 1",
     "Fix nve/disk: unknown keyword angmom (the one keyword is gravity g)"),
    (2, "fix i all nve/disk\nrun_style respa 2 2",
     "Fix nve/disk: run_style respa is not supported (use run_style verlet)"),
])
def test_bad_input_is_named(tmp_path, dim, fix, message):
    script = ERRORS.format(dim=dim, fix=fix)
    if dim == 3:
        script = script.replace("-0.5 0.5", "0 4")
    proc = run_lammps(script, tmp_path, check=False)
    assert proc.returncode != 0
    assert message in error_line(proc), error_line(proc)
