"""The committed bulk bed (examples/bulk/data.bulk) starts the EDMD engine.

Issue 3: "The same file must later serve the EDMD engine as its start", with
masses "really pi d^2/4".  The bed is a settled soft-disk packing (overlaps up
to 3.5% of a contact distance, recorded in data.bulk.lmp), so a hard-disk start
needs ``initial_overlap shrink``: the engine scales every grain diameter by the
one factor that removes every overlap (grain-grain, grain-swimmer, floor, lid)
and logs it; each grain keeps its area density, so its mass scales with its
area (docs/edmd.md, "Files").  Measured on this bed: factor 0.93505, about 1 -
2 x 0.0347 (a pair overlapping by delta of its contact distance needs 1 -
delta, the worst is 0.0378 of it); recorded in docs/beds.md.

Checks, each against an exact rule:
- masses: the engine's ``mass_rule volume`` is LAMMPS' read_data rule
  m = density * pi d^3 / 6 (to 1e-12 relative, the same arithmetic), which the
  bed tool's density column 1.5 rho/d makes the disk mass rho pi d^2 / 4 (to
  1e-11: the file prints 12 significant digits, see test_edmd_io.cpp's
  CommittedBedGivesLammpsMasses); after the shrink every grain mass is the
  unshrunk one times factor^2 and the swimmer disks keep 0.68 pi D^2 / 4;
- no overlaps after a short run (a quarter time unit under gravity, the lid on,
  the swimmer's stroke running): check_overlaps() finds no pair;
- the energy balance closes: the residual of docs/edmd.md's accounting is
  below 1e-12 of the total (measured 1.3e-16).
"""

import math
import re

import numpy as np
import pytest

from conftest import SOURCE

sandswim = pytest.importorskip("sandswim")
from sandswim import beds, datafile, edmd  # noqa: E402

BED = SOURCE / "examples" / "bulk" / "data.bulk"
FREQUENCY = 0.125          # F = D+/4T, the decks' default
RUN_TIME = 0.25            # time units: a fraction of one, a few hundred events
SWIMMER_DENSITY = 0.68     # the paper's swimmer area density (docs/beds.md)


def read_atoms(path):
    """{id: (type, diameter, density)} from the data file (sandswim.datafile)."""
    system = datafile.read_data_file(path)
    return {int(i): (int(t), float(d), float(rho)) for i, t, d, rho in
            zip(system["ids"], system["types"], system["diameters"], system["densities"])}


def engine(info, lid=True, **keys):
    if lid:
        keys.update(lid_height=info["bed_lid_height"], lid_density=info["bed_lid_density"])
    return edmd.from_data_file(
        BED, mass_rule="volume", gravity=1.0, lid=lid, swimmer=True,
        anterior=int(info["swimmer_anterior"]), posterior=int(info["swimmer_posterior"]),
        dplus=info["swimmer_dplus"], period=info["swimmer_dplus"] / (4.0 * FREQUENCY), **keys)


@pytest.fixture(scope="module")
def bed():
    info = beds.read_info(beds.info_path(BED))
    atoms = read_atoms(BED)
    # as read, without the shrink: accept the recorded soft-disk overlaps (up to
    # 0.035 of a contact distance, 0.026 of a diameter into the floor); no lid,
    # which the top grains also overlap; masses and radii only
    raw = engine(info, lid=False, overlap_tolerance=0.1)
    shrunk = engine(info, initial_overlap="shrink")
    return info, atoms, raw, shrunk


def test_masses_are_lammps_read_data_masses_and_disk_areas(bed):
    info, atoms, raw, _ = bed
    swimmer = {int(info["swimmer_anterior"]), int(info["swimmer_posterior"])}
    for atom_id, m in zip(raw.ids(), raw.masses()):
        atom_type, d, density = atoms[int(atom_id)]
        if atom_id in swimmer:
            # swimmer_mass area (default): the paper's 0.68 pi D^2/4 at all times
            assert m == pytest.approx(SWIMMER_DENSITY * math.pi * d * d / 4.0, rel=1e-12)
            continue
        assert atom_type == beds.GRAIN_TYPE
        assert m == pytest.approx(density * math.pi * d ** 3 / 6.0, rel=1e-12), atom_id
        assert m == pytest.approx(math.pi * d * d / 4.0, rel=1e-11), atom_id


def test_shrink_keeps_area_density(bed):
    info, atoms, raw, shrunk = bed
    match = re.search(r"grain diameters scaled by ([0-9.eE+-]+)", shrunk.log)
    assert match, shrunk.log
    factor = float(match.group(1))
    # the worst recorded overlap (grain-grain 0.0347 of a diameter) bounds it
    assert 1.0 - 2.5 * info["bed_overlap_grain"] < factor < 1.0 - info["bed_overlap_grain"]
    swimmer = {int(info["swimmer_anterior"]), int(info["swimmer_posterior"])}
    grain = np.array([int(i) not in swimmer for i in shrunk.ids()])
    np.testing.assert_array_equal(shrunk.ids(), raw.ids())
    np.testing.assert_allclose(shrunk.radii()[grain], factor * raw.radii()[grain], rtol=1e-9)
    np.testing.assert_allclose(shrunk.masses()[grain], factor ** 2 * raw.masses()[grain],
                               rtol=1e-9)
    d = 2.0 * shrunk.radii()[grain]
    np.testing.assert_allclose(shrunk.masses()[grain], math.pi * d * d / 4.0, rtol=1e-11)
    # the swimmer disks are not shrunk: they keep the stroke's start shape and mass
    np.testing.assert_array_equal(shrunk.radii()[~grain], raw.radii()[~grain])
    np.testing.assert_array_equal(shrunk.masses()[~grain], raw.masses()[~grain])


def test_short_run_has_no_overlaps_and_closes_energy(bed):
    _, _, _, shrunk = bed
    assert shrunk.check_overlaps()["pairs"] == 0
    shrunk.run(RUN_TIME)
    report = shrunk.check_overlaps()
    assert report["pairs"] == 0, report
    assert shrunk.counters()["collisions"] > 0       # the run did something
    e = shrunk.energy()
    assert abs(e["residual"]) < 1e-12 * abs(e["total"]), e


def test_relax_starts_the_bed_with_its_own_grain_sizes(bed):
    """initial_overlap relax moves the grains apart (FIRE on the overlap
    energy) instead of shrinking them: every radius and mass as in the file,
    no overlap, the lid raised so the bed can expand, and the moves a
    fraction of a diameter.  Measured: 1079 FIRE steps, lid raised by 0.84,
    grains moved up to 0.81 (the top ones, with the expansion); the shrink
    alone would scale every diameter by 0.935 (area 0.879 of the file's)."""
    info, _, raw, _ = bed
    relaxed = engine(info, initial_overlap="relax")
    assert "initial_overlap relax: " in relaxed.log and "-> none" in relaxed.log, relaxed.log
    assert "grain diameters scaled" not in relaxed.log
    np.testing.assert_array_equal(relaxed.radii(), raw.radii())
    np.testing.assert_array_equal(relaxed.masses(), raw.masses())
    assert relaxed.check_overlaps()["pairs"] == 0
    raised = float(re.search(r"lid raised by ([0-9.eE+-]+)", relaxed.log).group(1))
    assert 0.0 < raised < 2.0 * info["bed_overlap_grain"] * 20    # ~ overlap x layers
    assert relaxed.lid_height == pytest.approx(info["bed_lid_height"] + raised, rel=1e-9)
    dx = np.abs(relaxed.positions() - raw.positions())
    dx[:, 0] = np.minimum(dx[:, 0], relaxed.box_width - dx[:, 0])
    assert dx.max() < 1.0
    relaxed.run(RUN_TIME)
    assert relaxed.check_overlaps()["pairs"] == 0
    e = relaxed.energy()
    assert abs(e["residual"]) < 1e-12 * abs(e["total"]), e
