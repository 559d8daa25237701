"""sandswim.datafile, the package's one reader and writer of LAMMPS data files:
it reads with the EDMD engine's own parser, writes the engine's layout (byte
for byte what the C++ DataFile::write gives) plus comments, and a system
written and read again holds the same bits."""

import numpy as np
import pytest

from sandswim import _edmd, datafile, edmd


@pytest.fixture
def bed():
    return _edmd.lattice_bed(columns=6, layers=3, swimmer=True, dplus=3.0, seed=2)


def test_edmd_module_uses_it():
    assert edmd.read_data_file is datafile.read_data_file
    assert edmd.write_data_file is datafile.write_data_file


def test_layout_is_the_engines(tmp_path, bed):
    a, b = tmp_path / "python.data", tmp_path / "cpp.data"
    datafile.write(a, bed, title="a bed", comments=())
    _edmd.write_data_file(str(b), bed["positions"], list(bed["diameters"]),
                          list(bed["densities"]), list(bed["box"]), bed["velocities"],
                          list(bed["ids"]), list(bed["types"]), "a bed")
    assert a.read_text() == b.read_text()


def test_round_trip_keeps_every_bit(tmp_path, bed):
    path = tmp_path / "bed.data"
    v = np.random.default_rng(1).normal(size=(len(bed["ids"]), 2))
    datafile.write_data_file(path, bed["positions"], bed["diameters"], bed["densities"],
                             bed["box"], velocities=v, ids=bed["ids"], types=bed["types"],
                             title="bed", comments=["seed 2", "made here"], atom_types=3)
    back = datafile.read_data_file(path)
    assert back["title"] == "bed" and back["comments"] == ["seed 2", "made here"]
    for key in ("positions", "diameters", "densities", "ids", "types"):
        np.testing.assert_array_equal(back[key], bed[key], err_msg=key)
    np.testing.assert_array_equal(back["velocities"], v)
    assert tuple(back["box"]) == tuple(bed["box"])
    assert "\n3 atom types\n" in path.read_text()


def test_reader_errors_name_file_and_line(tmp_path):
    path = tmp_path / "data.bad"
    path.write_text("title\n\n1 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n\nAtoms\n\n1 1 1 1 x 2 0\n")
    with pytest.raises(_edmd.InputError, match=r"data.bad:9: expected a number, got 'x'"):
        datafile.read_data_file(path)


def test_area_densities_invert_the_density_column():
    d = np.array([0.85, 1.0, 1.15])
    column = datafile.density_column(np.array([1.0, 0.68, 1.0]), d)
    np.testing.assert_array_equal(column, 1.5 * np.array([1.0, 0.68, 1.0]) / d)
    back = datafile.area_densities({"diameters": d, "densities": column})
    np.testing.assert_allclose(back, [1.0, 0.68, 1.0], rtol=1e-15)
