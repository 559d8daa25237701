"""The example decks: examples/bulk/in.bulk and examples/free_surface/in.free_surface.

- Shortened (-var steps), each deck runs to completion on 1 and 2 MPI ranks
  with its committed bed, and writes its dump, its per-stroke file and a PNG
  in which the swimmer is coloured apart.
- Physics (Shimada et al., Fig. 4): a swimmer in a stiff bulk bed (medium
  preset: overlaps ~1 % of a grain under the lid) at the slow stroke
  F = 0.125 moves forward, with V below the no-slip line V = 1.25 F.
"""


import numpy as np
import pytest

from conftest import SOURCE, run_lammps

sandswim = pytest.importorskip("sandswim")
from sandswim import beds  # noqa: E402

DECKS = {"bulk": ("in.bulk", "data.bulk"), "free_surface": ("in.free_surface", "data.free_surface")}


def deck_args(name, bed=None, **var):
    deck, data = DECKS[name]
    src = SOURCE / "examples" / name
    args = ["-var", "potentials", str(SOURCE / "potentials"),
            "-var", "bed", str(bed or src / data)]
    for k, v in var.items():
        args += ["-var", k, str(v)]
    return (src / deck).read_text(), args


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("name", sorted(DECKS))
def test_deck_runs_to_completion(tmp_path, name, nprocs):
    script, args = deck_args(name, steps=1200, image="yes" if nprocs == 1 else "no")
    proc = run_lammps(script, tmp_path, nprocs=nprocs, args=args, name=DECKS[name][0])
    log = (tmp_path / "log.lammps").read_text()
    assert "done after" in log
    assert "1200 steps" in log
    frames = (tmp_path / f"dump.{name}.lammpstrj").read_text().count("ITEM: TIMESTEP")
    assert frames >= 1
    header = (tmp_path / "strokes.txt").read_text()
    assert header.startswith("#")
    if nprocs == 1:
        png = sorted(tmp_path.glob(f"{name}.*.png"))
        assert png, proc.stdout[-2000:]
        import matplotlib.image as mpimg
        img = mpimg.imread(png[0])[:, :, :3]
        red = (img[:, :, 0] > 0.6) & (img[:, :, 1] < 0.25) & (img[:, :, 2] < 0.25)
        tan = (img[:, :, 0] > 0.5) & (img[:, :, 1] > 0.4) & (img[:, :, 2] > 0.3) & \
              (img[:, :, 0] - img[:, :, 2] > 0.1)
        # the swimmer (red) apart from the grains (tan)
        assert red.sum() > 1000 and tan.sum() > red.sum()


@pytest.fixture(scope="module")
def small_bulk(tmp_path_factory):
    """A bulk bed 20 x 10 (medium preset) with a swimmer of D+ = 4 at mid-depth."""
    d = tmp_path_factory.mktemp("smallbulk")
    beds.make_bed(beds.BedSpec(width=20.0, depth=10.0, lid=True, preset="medium", seed=11),
                  d / "bed.data")
    beds.insert_swimmer(d / "bed.data", d / "swim.data", dplus=4.0, depth=5.0, relax_time=5.0)
    return d / "swim.data"


def stroke_rows(path):
    """fix swimmer's per-stroke file (src/model/stroke_file.h): '# columns: ...' names them."""
    names, rows = None, []
    for line in path.read_text().splitlines():
        if line.startswith("# columns:"):
            names = line.split(":", 1)[1].split()
        elif line.strip() and not line.startswith("#"):
            rows.append([float(v) for v in line.split()])
    return names, np.array(rows)


def test_bulk_swimmer_moves_forward_below_no_slip(tmp_path, small_bulk):
    frequency = 0.125
    script, args = deck_args("bulk", bed=small_bulk, strokes=2, frequency=frequency, image="no")
    run_lammps(script, tmp_path, args=args, name="in.bulk", timeout=900)
    names, rows = stroke_rows(tmp_path / "strokes.txt")
    assert rows.shape[0] == 2, rows
    col = {n: i for i, n in enumerate(names)}
    dx = rows[:, col["dx"]]
    v = rows[:, col["V"]]
    # forward every stroke, and slower than the no-slip line (paper, Fig. 4)
    assert np.all(dx > 0.0), dx
    assert np.all(v < 1.25 * frequency), v
    np.testing.assert_allclose(v, dx / (4 * 4.0 / (4 * frequency)), rtol=1e-9)


@pytest.mark.validation
def test_stiff_preset_swimmer_moves_forward_below_no_slip(tmp_path):
    """The same claim in the stiff preset (kn = 1e5, overlaps ~0.1 % of a grain)."""
    beds.make_bed(beds.BedSpec(width=24.0, depth=12.0, lid=True, preset="stiff", seed=12),
                  tmp_path / "bed.data")
    beds.insert_swimmer(tmp_path / "bed.data", tmp_path / "swim.data", dplus=4.0, depth=6.0,
                        relax_time=5.0)
    frequency = 0.125
    script, args = deck_args("bulk", bed=tmp_path / "swim.data", strokes=2,
                             frequency=frequency, image="no")
    run = tmp_path / "run"
    run.mkdir()
    run_lammps(script, run, args=args, name="in.bulk", timeout=3000)
    names, rows = stroke_rows(run / "strokes.txt")
    col = {n: i for i, n in enumerate(names)}
    assert np.all(rows[:, col["dx"]] > 0.0)
    assert np.all(rows[:, col["V"]] < 1.25 * frequency)
