"""Beds (sandswim.beds): masses from read_data alone, seeded, settled, packed
like the paper's bulk (phi 0.68-0.82; frictionless polydisperse disks under
the lid pack a little denser), a resting lid that holds steady, and a
swimmer carved in and relaxed.

Each bed is small (16 x 8, about 130 grains, medium preset) and settles in
seconds; the module builds it once.
"""

import math

import numpy as np
import pytest

sandswim = pytest.importorskip("sandswim")
from sandswim import beds, presets  # noqa: E402

WIDTH, DEPTH = 16.0, 8.0


@pytest.fixture(scope="module")
def bulk(tmp_path_factory):
    d = tmp_path_factory.mktemp("bulk")
    path = d / "bed.data"
    info = beds.make_bed(beds.BedSpec(width=WIDTH, depth=DEPTH, lid=True, preset="medium",
                                      seed=7), path)
    return path, info


@pytest.fixture(scope="module")
def swim(bulk, tmp_path_factory):
    d = tmp_path_factory.mktemp("swim")
    path = d / "swim.data"
    info = beds.insert_swimmer(bulk[0], path, dplus=3.0, depth=4.0, relax_time=5.0)
    return path, info


def read_with_lammps(path):
    """The atoms as LAMMPS' read_data gives them, with no set command."""
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_string(f"""
        dimension 2
        atom_style sphere
        atom_modify map array
        boundary p fm p
        read_data {path}
    """)
    n = lmp.extract_global("nlocal")
    out = {k: np.array(lmp.numpy.extract_atom(k, nelem=n)).copy()
           for k in ("id", "type", "radius", "rmass")}
    out["x"] = np.array(lmp.numpy.extract_atom("x", nelem=n, dim=3)).copy()
    box = lmp.extract_box()
    lmp.close()
    return out, box


def test_read_data_gives_disk_masses(bulk):
    atoms, box = read_with_lammps(bulk[0])
    d = 2.0 * atoms["radius"]
    # area density 1: m = pi d^2 / 4, to round-off of the 12-digit columns
    np.testing.assert_allclose(atoms["rmass"], math.pi * d ** 2 / 4.0, rtol=1e-10)
    assert d.min() >= 0.85 and d.max() <= 1.15
    # uniform on [0.85, 1.15]: mean 1 within 3 standard errors (0.087/sqrt(n))
    assert abs(d.mean() - 1.0) < 3 * 0.0866 / math.sqrt(len(d))
    assert box[0][0] == 0.0 and box[1][0] == WIDTH
    assert np.all(atoms["x"][:, 1] > 0.0)


def test_bulk_bed_is_settled_and_packed(bulk):
    _, info = bulk
    # frictionless disks 1 +- 0.15 under the lid: random close packing, a bit
    # above the paper's 0.82 (measured 0.84-0.86; overlaps add ~1 %)
    assert 0.80 < info["bed_phi"] < 0.88
    assert abs(info["bed_lid_velocity"]) < 1e-4
    assert info["bed_surface"] == pytest.approx(DEPTH, rel=0.15)
    # overlaps: a few times the mean contact load (p d = 100) over kn
    scale = 100.0 / presets.read_preset(presets.preset_path("medium"))["kn_grain"]
    for key in ("bed_overlap_grain", "bed_overlap_bottom", "bed_overlap_lid"):
        assert 0.3 * scale < info[key] < 6.0 * scale, (key, info[key])


def test_beds_are_seeded(tmp_path):
    spec = dict(width=10.0, depth=5.0, lid=False, preset="soft")
    beds.make_bed(beds.BedSpec(seed=3, **spec), tmp_path / "a.data")
    beds.make_bed(beds.BedSpec(seed=3, **spec), tmp_path / "b.data")
    beds.make_bed(beds.BedSpec(seed=4, **spec), tmp_path / "c.data")
    a, b, c = ((tmp_path / f"{n}.data").read_text() for n in "abc")
    assert a == b
    assert a != c


def test_free_surface_bed(tmp_path):
    info = beds.make_bed(beds.BedSpec(width=12.0, depth=6.0, lid=False, preset="medium",
                                      seed=5), tmp_path / "free.data")
    assert info["bed_lid"] == 0.0
    # gravity alone: small overlaps (weight of ~6 layers, 5 / kn) and a loose top
    assert info["bed_overlap_grain"] < 0.01
    assert 0.74 < info["bed_phi"] < 0.88


def test_resting_lid_holds_steady(bulk):
    """A lid on its settled bed, true dynamics, 20 time units: it stays within
    the overlap the preset predicts (contact load p d = 100 over kn), and the
    bed carries its weight."""
    path, info = bulk
    preset = presets.preset_path(info["bed_preset"])
    kn = presets.read_preset(preset)["kn_wall"]
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    beds._scene(lmp, path, preset, lid=True, lid_density=100.0,
                lid_height=info["bed_lid_height"], lid_velocity=info["bed_lid_velocity"])
    lmp.command("run 0")
    dt = lmp.extract_global("dt")
    heights, forces = [], []
    for _ in range(40):
        lmp.command(f"run {int(round(0.5 / dt))} pre no post no")
        heights.append(lmp.extract_fix("lid", 0, 1, 0))
        forces.append(lmp.extract_fix("lid", 0, 1, 2))
    lmp.close()
    drift = np.max(np.abs(np.array(heights) - info["bed_lid_height"]))
    assert drift < 100.0 / kn, drift
    # the weight 100 x 16: mean contact force within 2 %
    assert np.mean(forces) == pytest.approx(100.0 * WIDTH, rel=0.02)


def test_swimmer_is_carved_and_relaxed(swim):
    path, info = swim
    atoms, _ = read_with_lammps(path)
    sw = atoms["type"] == beds.SWIMMER_TYPE
    assert sw.sum() == 2
    ids = atoms["id"][sw]
    assert sorted(ids) == [info["swimmer_anterior"], info["swimmer_posterior"]]
    order = np.argsort(atoms["id"])
    ant = order[np.searchsorted(atoms["id"][order], info["swimmer_anterior"])]
    post = order[np.searchsorted(atoms["id"][order], info["swimmer_posterior"])]
    # initial shape (L0-, D-, D+) = (3.75, 1.5, 3), anterior ahead along +x
    assert 2 * atoms["radius"][ant] == pytest.approx(1.5)
    assert 2 * atoms["radius"][post] == pytest.approx(3.0)
    sep = atoms["x"][ant] - atoms["x"][post]
    # the bond (K = 1e4) holds L0- against contact forces of order 100: 1e-2
    assert np.hypot(sep[0], sep[1]) == pytest.approx(3.75, abs=0.02)
    assert sep[0] > 3.5    # still pointing along +x
    # swimmer density 0.68
    np.testing.assert_allclose(atoms["rmass"][sw], 0.68 * math.pi * (2 * atoms["radius"][sw])
                               ** 2 / 4.0, rtol=1e-10)
    # the bed touches the disks with overlaps of the preset's scale, never more
    grains = ~sw
    for k in (ant, post):
        dx = atoms["x"][grains, 0] - atoms["x"][k, 0]
        dx -= WIDTH * np.round(dx / WIDTH)
        dist = np.hypot(dx, atoms["x"][grains, 1] - atoms["x"][k, 1])
        overlap = atoms["radius"][grains] + atoms["radius"][k] - dist
        assert overlap.max() > 0.0          # the bed closed in on the disk
        assert overlap.max() < 6 * 100.0 / 1.0e4
    assert 2.0 < info["swimmer_depth"] < 6.0


# ---------------------------------------------------------------------------
# the paper's numbers come from the model, and the bed's files from datafile

PAPER_NUMBERS = {0.68, 0.7, 0.85, 1.15, 0.15, 100.0, 1.5, 2.5}


def numeric_literals(module):
    """Every number written in a module's code (docstrings and comments aside)."""
    import tokenize
    with open(module.__file__) as fh:
        return {float(t.string) for t in tokenize.generate_tokens(fh.readline)
                if t.type == tokenize.NUMBER}


def test_beds_and_presets_retype_no_paper_number():
    # issue 8: "the paper's constants are retyped in beds.py, presets.py"
    from sandswim import _model
    for module in (beds, presets):
        assert numeric_literals(module) & PAPER_NUMBERS == set(), module.__name__
    assert (beds.DMIN, beds.DMAX) == (0.85, 1.15)
    assert beds.SWIMMER_DENSITY == _model.PAPER["SWIMMER_DENSITY"] == 0.68
    assert beds.LID_LINE_DENSITY == 100.0
    assert beds.sphere_density(0.68, 4.0) == 1.5 * 0.68 / 4.0


def test_write_and_read_data_round_trip(tmp_path):
    path = tmp_path / "bed.data"
    box = [[0.0, 0.0], [6.0, 4.0]]
    atoms = {"id": np.array([1, 2, 3]), "type": np.array([1, 1, 1]),
             "diameter": np.array([0.9, 1.1, 1.0]), "area_density": np.array([1.0, 1.0, 0.68]),
             "x": np.array([[1.0, 1.0, 0.0], [2.5, 1.0, 0.0], [4.0, 1.2, 0.0]]),
             "v": np.array([[0.1, -0.2, 0.0], [0.0, 0.0, 0.0], [1.0 / 3.0, 0.0, 0.0]])}
    beds.write_data(path, box, atoms, comments=["seed 7"])
    text = path.read_text()
    # one grain type only, yet the header declares the swimmer's type 2 too
    assert "\n2 atom types\n" in text and "# seed 7\n" in text
    back_box, back, comments = beds.read_data(path)
    assert back_box == box and comments == ["seed 7"]
    for key in ("id", "type", "diameter", "x", "v"):
        np.testing.assert_array_equal(back[key], atoms[key], err_msg=key)
    np.testing.assert_allclose(back["area_density"], atoms["area_density"], rtol=1e-15)
    # LAMMPS' read_data gives the disk masses rho pi d^2 / 4
    lammps_atoms, _ = read_with_lammps(path)
    np.testing.assert_allclose(lammps_atoms["rmass"], atoms["area_density"] * math.pi
                               * atoms["diameter"] ** 2 / 4.0, rtol=1e-14)
