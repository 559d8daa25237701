"""fix swimmer: no contact is ever lost, and the pair style never sees the disks.

A disk grows from D- to D+ inside a bed (phase B, after phase A with the disks held).  At every
sampled step the fix's contact count and contact energy equal a brute-force
search over all grains (minimum image) of the dumped positions: also across
the periodic boundary, across MPI subdomains, and in 3D.  The stock way
(fix adapt on the diameter) misses grains beyond the neighbor cutoff of the
start of the run; here grains far beyond that distance are in contact.
"""

import numpy as np
import pytest

from conftest import run_lammps
from test_fix_swimmer_support import V, bed_script, fix_vector, make_lammps, min_image, phase_a_held

KN = 1.0e4
EVERY = 25


def read_dump(path):
    """Frames of a LAMMPS text dump: list of (step, box lengths, dict of columns)."""
    frames = []
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        assert lines[i].startswith("ITEM: TIMESTEP")
        step = int(lines[i + 1])
        natoms = int(lines[i + 3])
        lo_hi = [tuple(map(float, lines[i + 5 + k].split()[:2])) for k in range(3)]
        prd = np.array([hi - lo for lo, hi in lo_hi])
        names = lines[i + 8].split()[2:]
        data = np.array([list(map(float, l.split())) for l in lines[i + 9:i + 9 + natoms]])
        frames.append((step, prd, {n: data[:, k] for k, n in enumerate(names)}))
        i += 9 + natoms
    return frames


def read_print(path):
    rows = [l.split() for l in path.read_text().splitlines() if l and not l.startswith("#")]
    return {int(r[0]): (int(float(r[1])), float(r[2])) for r in rows}


def brute_force(cols, prd, dim, disk_ids):
    ids = cols["id"].astype(int)
    x = np.stack([cols["x"], cols["y"], cols["z"]], axis=1)
    rad = cols["radius"]
    grains = ~np.isin(ids, disk_ids) & (rad > 0.0)
    count, energy, touched = 0, 0.0, set()
    for tid in disk_ids:
        i = int(np.nonzero(ids == tid)[0][0])
        d = min_image(x[grains] - x[i], prd, dim)
        dist = np.sqrt((d * d).sum(axis=1))
        delta = rad[i] + rad[grains] - dist
        hit = delta > 0.0
        count += int(hit.sum())
        energy += 0.5 * KN * float((delta[hit] ** 2).sum())
        touched |= set(ids[grains][hit].tolist())
    return count, energy, touched


def growing_disk_deck(dim, centre, box, nprocs_grid="", neigh=""):
    # period T = 0.4; phase A (4000 steps) with the disks held at rest in the
    # bed at rest brings the clock to the start of phase B, where the anterior
    # inflates from D- = 2 to D+ = 4 while the posterior deflates; the disks
    # stand at the phase's bond length L0+ = 10
    scene = dict(dim=dim, box=box, spacing=1.0, dmin=0.85, dmax=1.0, hole=0.5, dplus=4.0,
                 period=0.4, dt=1.0e-4, kn=KN, centre=centre, swimmer="",
                 separation=10.0)
    deck = bed_script(**scene)
    if nprocs_grid:
        deck = deck.replace("create_box 2 box", f"processors {nprocs_grid}\ncreate_box 2 box")
    deck += phase_a_held(4000)
    deck += (
        f"{neigh}\n"
        f"dump d all custom {EVERY} dump.bed id type x y z radius\n"
        "dump_modify d sort id format float %.17g\n"
        f'fix pr all print {EVERY} "$(step) $(f_sw[32]) $(f_sw[31]:%.17g)" '
        "file contacts.txt screen no\n"
        "run 4000\n"
    )
    return deck


def check_no_contact_lost(tmp_path, dim, centre, box, nprocs=1, grid="", neigh=""):
    run_lammps(growing_disk_deck(dim, centre, box, grid, neigh), tmp_path, nprocs=nprocs)
    frames = read_dump(tmp_path / "dump.bed")
    fixrows = read_print(tmp_path / "contacts.txt")
    step0, prd0, cols0 = frames[0]
    ids = cols0["id"].astype(int)
    # the disks are type 2; the anterior starts phase B at D- (the smaller one)
    disks = np.nonzero(cols0["type"] == 2)[0]
    disks = disks[np.argsort(cols0["radius"][disks])]
    disk_ids = [int(ids[k]) for k in disks]
    assert cols0["radius"][disks[0]] == pytest.approx(1.0)
    assert cols0["radius"][disks[1]] == pytest.approx(2.0)

    # the cutoff a neighbor list of the first step would have used for the
    # anterior disk: D-/2 + largest grain radius + skin 0.3 (what stock fix
    # adapt on the diameter keeps using for the whole run)
    initial_cut = 1.0 + 0.5 + 0.3
    far = 0
    max_count = 0
    nchecked = 0
    for step, prd, cols in frames:
        if step not in fixrows:
            continue
        count, energy, touched = brute_force(cols, prd, dim, disk_ids)
        fcount, fenergy = fixrows[step]
        assert fcount == count, f"step {step}: fix has {fcount} contacts, brute force {count}"
        assert fenergy == pytest.approx(energy, rel=1.0e-9, abs=1.0e-9), step
        max_count = max(max_count, count)
        nchecked += 1
        # contacts of the anterior at centre distances beyond the initial cutoff
        x = np.stack([cols["x"], cols["y"], cols["z"]], axis=1)
        ia = int(np.nonzero(cols["id"].astype(int) == disk_ids[0])[0][0])
        d = min_image(x - x[ia], prd, dim)
        r = np.sqrt((d * d).sum(axis=1))
        delta = cols["radius"][ia] + cols["radius"] - r
        far += int(np.sum((delta > 0.0) & (r > initial_cut) & (cols["type"] == 1)))
    assert nchecked == len(frames) >= 100
    assert max_count >= 6
    # the disk reached grains beyond where a first-step neighbor list ends
    assert far >= 100, far
    return frames


def test_growing_disk_every_contact_found_2d(tmp_path):
    check_no_contact_lost(tmp_path, 2, [12.0, 12.0, 0.0], 24.0)


def test_growing_disk_without_the_displacement_bound(tmp_path):
    # neighbor settings that give no bound on how far atoms move between
    # reneighborings: the fix then searches every local grain on every step
    check_no_contact_lost(tmp_path, 2, [12.0, 12.0, 0.0], 24.0,
                          neigh="neigh_modify every 4 delay 0 check no")


def test_growing_disk_in_a_frozen_bed(tmp_path):
    # nothing moves (no integrator), so LAMMPS never reneighbors: only the fix's
    # own rebuild of its candidates as the disk grows keeps the contacts complete
    check_no_contact_lost(tmp_path, 2, [12.0, 12.0, 0.0], 24.0, neigh="unfix nve")


def test_growing_disk_across_periodic_boundary_2d(tmp_path):
    # the anterior sits on x = 0: half of its grains are periodic images
    frames = check_no_contact_lost(tmp_path, 2, [24.0 - 5.0 + 0.2, 12.0, 0.0], 24.0)
    cols = frames[0][2]
    xa = cols["x"][(cols["type"] == 2) & (cols["radius"] < 1.5)][0]
    assert min(xa, 24.0 - xa) < 0.5


@pytest.mark.mpi
def test_growing_disk_across_subdomains_2_ranks(tmp_path):
    # 2 x 1 ranks: the anterior straddles both the periodic boundary and the
    # boundary between the two subdomains
    check_no_contact_lost(tmp_path, 2, [24.0 - 5.0 + 0.2, 12.0, 0.0], 24.0, nprocs=2, grid="2 1 1")


@pytest.mark.mpi
def test_growing_disk_across_subdomains_4_ranks_interior(tmp_path):
    # 2 x 2 ranks, the anterior on the corner where the four subdomains meet
    check_no_contact_lost(tmp_path, 2, [12.0 - 5.0, 12.0, 0.0], 24.0, nprocs=4, grid="2 2 1")


def test_growing_disk_every_contact_found_3d(tmp_path):
    check_no_contact_lost(tmp_path, 3, [7.0, 7.0, 7.0], 14.0)


def test_pair_style_excludes_the_disks():
    # one grain pressed against a resting disk: the grain's force is the fix's
    # kn delta alone (a pair style that also saw the pair would double it)
    deck = bed_script(dim=2, box=40.0, grains=False, dplus=4.0, period=1.0, kn=KN,
                      swimmer="mass fixed")
    # the anterior (D- = 2) sits at x = 20 + 2.5; a grain of diameter 1 at overlap 0.1
    deck += ("create_atoms 1 single 23.9 20.0 0.0 units box\n"
             "set atom 3 diameter 1.0\n"
             "set atom 3 density/disc 1.0\n"
             "run 0 post no\n")
    # a pair cutoff large enough that the pair style's lists do reach the pair
    deck = deck.replace("cutoff 1.0", "cutoff 3.0")
    lmp = make_lammps()
    lmp.commands_string(deck)
    tag = np.array(lmp.numpy.extract_atom("id", nelem=3))
    grain = int(np.nonzero(tag == 3)[0][0])
    f = np.array(lmp.numpy.extract_atom("f", nelem=3, dim=3))[grain].copy()
    v = fix_vector(lmp)
    assert v[V["contacts"]] == 1.0
    assert f[0] == pytest.approx(KN * 0.1, rel=1.0e-9)
    assert v[V["E_contact"]] == pytest.approx(0.5 * KN * 0.01, rel=1.0e-9)
    # control: unfix removes the exclusion, and the pair style alone gives the
    # same force, so with both the force would have doubled
    lmp.command("unfix sw")
    lmp.command("run 0 post no")
    f = np.array(lmp.numpy.extract_atom("f", nelem=3, dim=3))[grain].copy()
    lmp.close()
    assert f[0] == pytest.approx(KN * 0.1, rel=1.0e-9)
