"""compute packing/grid: the LAMMPS compute against itself on 1, 2 and 4
ranks, against the offline sandswim.packing (the same C++ code) on the same
configuration, extract_compute, work only when asked, and bad input.

References: the field is one deterministic function of the positions, so
(a) 1, 2 and 4 ranks give the same field up to the order of the sum over
ranks (round-off, 1e-15; tolerance 1e-12), (b) the offline code on a dump
written with 17 digits gives the same numbers (same positions, same code;
only the order of the deposits differs: 1e-12), (c) the field file's 9
digits compare to 1e-8.  The conservation and the analytic checks of the
field itself are in tests/cpp/test_packing_field.cpp.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import SOURCE, env_with_python, error_line, run_lammps
from test_fix_swimmer_support import bed_script

from sandswim import packing

BULK = SOURCE / "examples" / "bulk" / "data.bulk"
# the bulk bed: 48 x 23.98, walls in y (boundary p fm p); cells 0.25 x 0.25
GRID = dict(nx=192, ny=96, sigma=0.5, threshold=0.7, radius=3.0, nshell=3, nprofile=16)
COMPUTE = ("compute pg all packing/grid {nx} {ny} sigma {sigma} swimmer {swimmer} "
           "threshold {threshold} radius {radius} shells {nshell} profile {nprofile}")


def bulk_deck(extra="", compute_extra="file phi.txt", swimmer="swimmer", run="run 0"):
    c = COMPUTE.format(swimmer=swimmer, **GRID)
    return f"""units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p fm p
comm_modify vel yes
read_data {BULK}
group swimmer type 2
pair_style zero 2.0
pair_coeff * *
{c} {compute_extra}
fix av all ave/time 1 1 1 c_pg file vector.txt mode vector format ' %.17g'
dump d all custom 1 dump.txt id type radius x y
dump_modify d sort id format float %.17g
{extra}
{run}
"""


def ave_time_vector(path):
    """The vector of the first block of a fix ave/time mode vector file."""
    lines = [l.split() for l in path.read_text().splitlines() if l and not l.startswith("#")]
    n = int(lines[0][1])
    return np.array([float(r[1]) for r in lines[1:1 + n]])


def test_offline_equals_the_compute(tmp_path):
    """The same bed measured by the compute (in LAMMPS) and by sandswim.packing on its dump."""
    run_lammps(bulk_deck(), tmp_path)
    vec = ave_time_vector(tmp_path / "vector.txt")
    names = packing.vector_names(GRID["nshell"], GRID["nprofile"])
    assert len(vec) == len(names)
    frames = packing.read_field_file(tmp_path / "phi.txt")
    assert len(frames) == 1 and frames[0]["step"] == 0
    off = packing.measure_dump(tmp_path / "dump.txt", **GRID)
    assert len(off) == 1
    m = off[0]
    # the swimmer is the two atoms of type 2, the lower ID (1109) the anterior: as the group
    assert np.allclose(m["vector"], vec, rtol=1e-12, atol=1e-12), (m["vector"] - vec)
    assert np.abs(m["phi"] - frames[0]["phi"]).max() < 1e-8
    # the measures are not trivial on this bed: some void near the swimmer, the
    # bulk around phi_bed = 0.862 (data.bulk.lmp) and the area conserved
    v = dict(zip(names, vec))
    assert 0 < v["void_area"] < v["region_area"]
    assert abs(np.median(frames[0]["phi"][10:70]) - 0.862) < 0.03
    from sandswim.edmd import read_dump
    fr = read_dump(tmp_path / "dump.txt")[0]
    area = float(np.sum(np.pi * fr["radius"] ** 2))
    assert abs((v["deposited"] + v["outside"]) / area - 1) < 1e-12
    # the command line writes the same vector as a CSV row
    g = GRID
    proc = subprocess.run(
        [sys.executable, "-m", "sandswim.packing", "measure", "dump.txt", "--nx", str(g["nx"]),
         "--ny", str(g["ny"]), "--sigma", str(g["sigma"]), "--threshold", str(g["threshold"]),
         "--radius", str(g["radius"]), "--shells", str(g["nshell"]), "--profile",
         str(g["nprofile"]), "--out", "void.csv"],
        cwd=tmp_path, env=env_with_python(), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    from sandswim.crosscheck import read_csv
    row = read_csv(tmp_path / "void.csv")[0]
    assert row["step"] == 0 and row["void_area"] == m["void_area"]
    assert [row[k] for k in names] == list(m["vector"])


@pytest.mark.mpi
def test_one_two_four_ranks_agree(tmp_path):
    """Fix swimmer mode, a bed periodic in x and y, 100 steps of a stroke: the
    vector every 50 steps and the final field on 1, 2 and 4 ranks."""
    deck = bed_script(dim=2, box=24.0, spacing=1.1, dmin=0.9, dmax=1.0, hole=0.5, dplus=4.0,
                      period=0.05, dt=5.0e-4, kn=1.0e4, centre=[12.0, 12.0, 0.0],
                      grain_damp=0.2)
    deck += ("atom_modify sort 0 0.0\n"
             "compute pg all packing/grid 96 96 sigma 0.5 swimmer sw threshold 0.8 radius 2.5 "
             "shells 2 profile 8 file phi.txt\n"
             "fix av all ave/time 50 1 50 c_pg file vector.txt mode vector format ' %.17g'\n"
             "run 100\n")
    out = {}
    for n in (1, 2, 4):
        work = tmp_path / f"np{n}"
        work.mkdir()
        run_lammps(deck, work, nprocs=n)
        fields = packing.read_field_file(work / "phi.txt")
        assert [f["step"] for f in fields] == [0, 50, 100]    # only when fix ave/time asked
        lines = [l.split() for l in (work / "vector.txt").read_text().splitlines()
                 if l and not l.startswith("#")]
        out[n] = (np.array([float(r[1]) for r in lines if len(r) == 2]),
                  np.array([f["phi"] for f in fields]))
    vec1, phi1 = out[1]
    assert vec1[0] > 0    # a void near the swimmer (hole 0.5 around the disks)
    for n in (2, 4):
        vec, phi = out[n]
        assert vec.shape == vec1.shape
        assert np.allclose(vec, vec1, rtol=1e-12, atol=1e-12), (n, np.abs(vec - vec1).max())
        assert np.abs(phi - phi1).max() < 1e-8, n


@pytest.mark.mpi
def test_walls_bed_on_two_ranks(tmp_path):
    """Group mode, walls in y (the bulk bed: some disks overlap the floor, so
    the outside area is summed over ranks too): 2 ranks = 1 rank (4 ranks:
    test_one_two_four_ranks_agree, periodic in y)."""
    ref = None
    for n in (1, 2):
        work = tmp_path / f"np{n}"
        work.mkdir()
        run_lammps(bulk_deck(), work, nprocs=n)
        vec = ave_time_vector(work / "vector.txt")
        phi = packing.read_field_file(work / "phi.txt")[0]["phi"]
        if ref is None:
            ref = vec, phi
            assert vec[4] > 0    # outside: the floor overlaps (0.026 of a diameter at most)
            continue
        assert np.allclose(vec, ref[0], rtol=1e-12, atol=1e-12), (n, np.abs(vec - ref[0]).max())
        assert np.abs(phi - ref[1]).max() < 1e-8, n


def test_extract_compute_and_work_only_when_asked(tmp_path):
    """extract_compute gives the scalar, the vector and the field array; a run
    whose outputs never ask for the compute evaluates it never."""
    script = """
import json, sys
import numpy as np
import sandswim
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR
lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
for line in open("in.deck").read().splitlines():
    lmp.command(line)
arr = lmp.numpy.extract_compute("pg", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY)
vec = lmp.numpy.extract_compute("pg", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
s = lmp.extract_compute("pg", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
np.save("array.npy", np.array(arr))
json.dump({"scalar": s, "vector": list(map(float, vec))}, open("out.json", "w"))
"""
    deck = bulk_deck(run="run 0").replace(
        "fix av all ave/time 1 1 1 c_pg file vector.txt mode vector format ' %.17g'\n", "")
    deck = deck.replace("dump d all custom 1 dump.txt", "dump d all custom 10 dump.txt")
    # a run of 20 steps with no output asking: no frame is added by it
    deck += "fix nve all nve/sphere disc\nrun 20\nrun 0\n"
    (tmp_path / "in.deck").write_text(deck)
    (tmp_path / "x.py").write_text(script)
    proc = subprocess.run([sys.executable, "x.py"], cwd=tmp_path, env=env_with_python(),
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    arr = np.load(tmp_path / "array.npy")
    res = json.loads((tmp_path / "out.json").read_text())
    assert arr.shape == (GRID["ny"], GRID["nx"])
    # the extract (at step 20, the last run 0) evaluated the compute; the
    # runs before wrote no frame (nothing asked for the compute)
    frames = packing.read_field_file(tmp_path / "phi.txt")
    assert [f["step"] for f in frames] == [20]
    assert np.abs(arr - frames[0]["phi"]).max() < 1e-8
    assert res["scalar"] == res["vector"][0] == frames[0]["void_area"]
    # and the offline code on the dump's frame at step 20 agrees
    from sandswim.edmd import read_dump
    fr = [f for f in read_dump(tmp_path / "dump.txt") if f["step"] == 20][0]
    m = packing.measure_frame(fr, **GRID)
    assert np.abs(m["phi"] - arr).max() < 1e-12
    assert np.allclose(m["vector"], res["vector"], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("compute, message", [
    ("compute pg all packing/grid 192 96 sigma 0.5 swimmer nosuch threshold 0.7 radius 3",
     "swimmer nosuch is neither a fix swimmer ID nor a group ID"),
    ("compute pg all packing/grid 192 96 sigma 0.5 swimmer grains threshold 0.7 radius 3",
     "swimmer group grains holds 1108 atoms, needs exactly 2"),
    ("compute pg all packing/grid 192 96 sigma 0.5 threshold 0.7 radius 3",
     "missing keyword swimmer"),
    ("compute pg all packing/grid 192 96 sigma -0.5 swimmer swimmer threshold 0.7 radius 3",
     "sigma -0.5 must be > 0"),
    ("compute pg all packing/grid 192 96 sigma 0 swimmer swimmer threshold 0.7 radius 3",
     "sigma 0 must be > 0"),
    ("compute pg all packing/grid 192 96 sigma 0.5 swimmer swimmer threshold 0.7 radius -3",
     "radius -3 must be > 0"),
    ("compute pg all packing/grid 100000 50000 sigma 0.5 swimmer swimmer threshold 0.7 radius 3",
     "grid 100000 x 50000 needs 2.8000"),
    ("compute pg all packing/grid 48 24 sigma 0.5 swimmer swimmer threshold 0.7 radius 3",
     "the grid does not fit the box: grid 48 x 24 over 48 x 23.98"),
    ("compute pg all packing/grid 192 96 sigma 0.5 swimmer swimmer threshold 0.7 radius 3 "
     "ybounds 0 30", "ybounds 0 30 do not fit the box's y range 0 23.98"),
    ("compute pg all packing/grid 0 96 sigma 0.5 swimmer swimmer threshold 0.7 radius 3",
     "nx 0 must be >= 1"),
    ("compute pg all packing/grid 192 96 sigma 0.5 swimmer swimmer threshold 0.7 radius 3 "
     "bogus 1", "unknown keyword bogus"),
])
def test_bad_input_is_an_error(tmp_path, compute, message):
    deck = f"""units lj
dimension 2
atom_style sphere
boundary p fm p
read_data {BULK}
group swimmer type 2
group grains type 1
pair_style zero 2.0
pair_coeff * *
{compute}
thermo_style custom step c_pg
run 0
"""
    proc = run_lammps(deck, tmp_path, check=False)
    assert proc.returncode != 0
    line = error_line(proc)
    assert "Compute packing/grid" in line and message in line, line


def test_3d_is_refused(tmp_path):
    deck = """units lj
dimension 3
atom_style sphere
boundary p p p
region box block 0 10 0 10 0 10
create_box 1 box
compute pg all packing/grid 40 40 sigma 0.5 swimmer all threshold 0.7 radius 3
"""
    proc = run_lammps(deck, tmp_path, check=False)
    assert proc.returncode != 0
    assert "Compute packing/grid is 2d only (dimension 3)" in error_line(proc)


def test_offline_errors():
    f = packing.PackingField(16, 8, 0.5)
    with pytest.raises(ValueError, match="wider than sigma 0.5"):
        f.set_box(0.0, 16.0, 0.0, 8.0)
    with pytest.raises(ValueError, match="sigma -1 must be > 0"):
        packing.PackingField(16, 8, -1.0)
    with pytest.raises(ValueError, match="grid 100000 x 100000 needs"):
        packing.PackingField(100000, 100000, 0.5)


def test_one_ruler_for_both_engines(tmp_path):
    """An EDMD engine's dump (a swimmer in a bed under a lid, after one phase)
    measured offline equals compute packing/grid on the same configuration in
    LAMMPS (its data file written from that dump's numbers): one code, one
    ruler.  The grid's y extent is the dump's (to the lid) in both (ybounds)."""
    from sandswim import datafile, edmd
    bed = edmd.lattice_bed(columns=24, layers=12, swimmer=True, dplus=4.0, seed=3)
    sim = edmd.from_arrays(bed, gravity=1.0, lid=True, swimmer=True, anterior=1, posterior=2,
                           dplus=4.0, period=1.0, temperature=0.2)
    sim.run(1.0)
    sim.write_dump(str(tmp_path / "dump.edmd"))
    fr = edmd.read_dump(tmp_path / "dump.edmd")[0]
    (xlo, xhi), (ylo, ytop) = fr["box"][0], fr["box"][1]
    n = len(fr["x"])
    datafile.write_data_file(tmp_path / "data.bed", np.column_stack([fr["x"], fr["y"]]),
                             2.0 * fr["radius"], np.ones(n), (xlo, xhi, ylo, bed["box"][3]),
                             ids=fr["id"].astype(int), types=fr["type"].astype(int),
                             atom_types=2)
    grid = dict(nx=96, ny=40, sigma=0.5, threshold=0.75, radius=2.0, nshell=2, nprofile=12)
    deck = f"""units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p f p
read_data data.bed
group swimmer type 2
pair_style zero 2.0
pair_coeff * *
compute pg all packing/grid {grid['nx']} {grid['ny']} sigma {grid['sigma']} swimmer swimmer &
  threshold {grid['threshold']} radius {grid['radius']} shells {grid['nshell']} &
  profile {grid['nprofile']} ybounds {ylo!r} {ytop!r} file phi.txt
fix av all ave/time 1 1 1 c_pg file vector.txt mode vector format ' %.17g'
run 0
"""
    run_lammps(deck, tmp_path)
    vec = ave_time_vector(tmp_path / "vector.txt")
    off = packing.measure_dump(tmp_path / "dump.edmd", ybounds=(ylo, ytop), **grid)[0]
    assert off["swimmer"][0][2] == 1.0 and off["swimmer"][1][2] == 2.0    # D- = 2, D+ = 4
    assert np.allclose(off["vector"], vec, rtol=1e-12, atol=1e-12), off["vector"] - vec
    phi = packing.read_field_file(tmp_path / "phi.txt")[0]["phi"]
    assert np.abs(off["phi"] - phi).max() < 1e-8
    assert vec[0] > 0 and vec[1] > vec[0]    # a void, not all of the region


def test_field_file_torn_frame_and_3d_frame(tmp_path):
    """read_field_file keeps whole frames only; a 3d frame is refused offline."""
    head = "# step {} time 0 nx 3 ny 2 xlo 0 xhi 3 ylo 0 yhi 2 sigma 1 void_area 0\n"
    text = "# compute pg packing/grid ...\n"
    text += head.format(0) + "0.1 0.2 0.3\n0.4 0.5 0.6\n"
    text += head.format(10) + "0.7 0.8 0.9\n"    # a run killed while writing
    (tmp_path / "phi.txt").write_text(text)
    frames = packing.read_field_file(tmp_path / "phi.txt")
    assert [f["step"] for f in frames] == [0]
    assert frames[0]["phi"].tolist() == [[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]]
    frame = {"box": ((0.0, 8.0), (0.0, 4.0), (0.0, 4.0)), "id": np.array([1.0, 2.0]),
             "type": np.array([2.0, 2.0]), "radius": np.array([0.5, 0.5]),
             "x": np.array([1.0, 4.0]), "y": np.array([2.0, 2.0]), "z": np.array([1.0, 3.0])}
    with pytest.raises(ValueError, match="2d only"):
        packing.measure_frame(frame, nx=32, ny=16, sigma=0.5, threshold=0.5, radius=1.0)
