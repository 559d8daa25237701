"""pair granular/disk computes what the presets' pair granular lines compute.

The claim: for frictionless 2D disks (the presets' ``hooke ... damping tsuji
tangential linear_nohistory 0 0`` and the swimmer type's ``damping velocity
... cutoff``), pair granular/disk gives pair granular's per-atom forces,
per-atom virial and global virial bit for bit (the same expressions in the
same order), on 1, 2 and 4 MPI ranks, with newton_pair on and off, with
contacts across the periodic boundaries and between ranks, and with fix
freeze (meff = the other atom's mass).  Since it applies no torque, ``fix
nve`` with it follows ``fix nve/sphere`` with pair granular bit for bit.  It
adds the elastic energy kn delta^2 / 2 (pair granular tallies none), checked
against a brute-force sum; restart files restore it fully.

Every bed is a seeded jittered lattice of polydisperse disks (d on
[0.85, 1.15], spacing 0.9: nearly every neighbour overlaps) with random
velocities, periodic in x and y.
"""

import shutil
import subprocess

import numpy as np
import pytest

import sandswim
from conftest import env_with_python, run_lammps

KN, TSUJI = 1.0e4, 0.6352235565347779     # potentials/medium.lmp
KN_SWIMMER, GAMMA_SWIMMER = 2.0e4, 3.0     # velocity damping, a nonzero coefficient
GRAIN_LINE = f"hooke {KN} {TSUJI} damping tsuji tangential linear_nohistory 0 0"
SWIMMER_LINE = (f"hooke {KN_SWIMMER} {GAMMA_SWIMMER} damping velocity tangential "
                "linear_nohistory 0 0 cutoff 1.0")
SIDE, SPACING = 13, 0.9
BOX = SIDE * SPACING


def write_bed(path, seed=1, side=SIDE, spacing=SPACING, type2=0.1, speed=0.5):
    """A periodic data file (atom_style sphere): jittered lattice, d on
    [0.85, 1.15], mass pi d^2/4 (density column 1.5/d), a fraction type2 of
    type 2, Gaussian velocities.  Returns (ids, types, diameters, x, y)."""
    rng = np.random.default_rng(seed)
    n = side * side
    a, b = np.meshgrid(np.arange(side), np.arange(side), indexing="ij")
    x = (a.ravel() + 0.5) * spacing + rng.uniform(-0.05, 0.05, n)
    y = (b.ravel() + 0.5) * spacing + rng.uniform(-0.05, 0.05, n)
    d = rng.uniform(0.85, 1.15, n)
    t = np.where(rng.random(n) < type2, 2, 1)
    v = rng.normal(0.0, speed, (n, 2))
    box = side * spacing
    lines = ["granular/disk test bed", "", f"{n} atoms", "2 atom types", "",
             f"0 {box!r} xlo xhi", f"0 {box!r} ylo yhi", "-0.5 0.5 zlo zhi", "",
             "Atoms # sphere", ""]
    lines += [f"{k + 1} {t[k]} {d[k]!r} {1.5 / d[k]!r} {x[k]!r} {y[k]!r} 0.0" for k in range(n)]
    lines += ["", "Velocities", ""]
    lines += [f"{k + 1} {v[k, 0]!r} {v[k, 1]!r} 0 0 0 0" for k in range(n)]
    path.write_text("\n".join(lines) + "\n")
    return np.arange(1, n + 1), t, d, x, y


def contacts(types, d, x, y, box):
    """Brute force: every pair in contact (minimum image) as (i, j, delta, crosses
    a periodic boundary)."""
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    wrap = (np.abs(dx) > 0.5 * box) | (np.abs(dy) > 0.5 * box)
    dx -= box * np.round(dx / box)
    dy -= box * np.round(dy / box)
    delta = 0.5 * (d[:, None] + d[None, :]) - np.hypot(dx, dy)
    i, j = np.nonzero(np.triu(delta > 0.0, 1))
    return i, j, delta[i, j], wrap[i, j]


def deck(style, newton="on", freeze=False, extra="", run="run 0"):
    return "\n".join([
        "units lj", "dimension 2", "atom_style sphere", "atom_modify map array",
        "boundary p p p", f"newton {newton}", "comm_modify vel yes",
        "read_data data.bed",
        f"pair_style {style}",
        f"pair_coeff * * {GRAIN_LINE}",
        f"pair_coeff * 2 {SWIMMER_LINE}",
        "neighbor 0.3 bin",
        "group frozen id <= 12" if freeze else "",
        "fix freeze frozen freeze" if freeze else "",
        "compute p all pressure NULL virial",
        "compute s all stress/atom NULL virial",
        "thermo_style custom step c_p[1] c_p[2] c_p[4] pe",
        "thermo_modify norm no",
        extra,
        "dump d all custom 1 atoms.txt id fx fy c_s[1] c_s[2] c_s[4]",
        "dump_modify d sort id format float %.17g",
        run,
        'print "$(c_p[1]:%.17g) $(c_p[2]:%.17g) $(c_p[4]:%.17g) $(pe:%.17g)" '
        "file virial.txt screen no",
        ""])


def read_atoms(path):
    """The last frame of a sorted text dump (atoms or local entries), as an array."""
    lines = path.read_text().splitlines()
    start = max(i for i, ln in enumerate(lines)
                if ln.startswith(("ITEM: ATOMS", "ITEM: ENTRIES"))) + 1
    return np.array([[float(v) for v in ln.split()] for ln in lines[start:]])


def run_style(tmp_path, style, name, nprocs=1, **kw):
    work = tmp_path / name
    work.mkdir()
    (work / "data.bed").write_text((tmp_path / "data.bed").read_text())
    run_lammps(deck(style, **kw), work, nprocs=nprocs)
    return read_atoms(work / "atoms.txt"), np.loadtxt(work / "virial.txt")


@pytest.fixture(scope="module")
def bed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("bed")
    ids, types, d, x, y = write_bed(tmp / "data.bed")
    return tmp, (types, d, x, y)


@pytest.fixture(scope="module")
def reference(bed):
    """pair granular on one rank, newton on: forces, per-atom and global virial."""
    tmp, _ = bed
    return run_style(tmp, "granular", "reference")


def test_the_bed_has_the_contacts_that_matter(bed):
    """The claim needs contacts across the periodic boundaries, between the
    ranks' subdomains (the box cut in halves and quarters), and of both laws."""
    _, (types, d, x, y) = bed
    i, j, delta, wrap = contacts(types, d, x, y, BOX)
    assert len(i) > 1.5 * len(d)                          # a dense bed: > 3 contacts a disk
    assert wrap.sum() >= 20                               # across the periodic boundaries
    half = 0.5 * BOX
    assert ((x[i] < half) != (x[j] < half)).sum() >= 10   # across the 2-rank cut
    assert ((y[i] < half) != (y[j] < half)).sum() >= 10   # and the 4-rank one
    assert ((types[i] == 2) | (types[j] == 2)).sum() >= 10  # velocity-damped swimmer pairs


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi),
                                    pytest.param(4, marks=pytest.mark.mpi)])
@pytest.mark.parametrize("newton", ["on", "off"])
def test_forces_and_virial_equal_pair_granulars(tmp_path, bed, reference, nprocs, newton):
    """Per-atom forces and virial, and the global virial, equal pair granular's
    (one rank, newton on) to round-off on every rank count and newton setting
    (bit for bit where the summation order is the same: one rank, newton on)."""
    tmp, _ = bed
    ref_atoms, ref_virial = reference
    (tmp_path / "data.bed").write_text((tmp / "data.bed").read_text())
    atoms, virial = run_style(tmp_path, "granular/disk", "disk", nprocs=nprocs, newton=newton)
    scale = np.abs(ref_atoms[:, 1:]).max()
    np.testing.assert_allclose(atoms[:, 1:], ref_atoms[:, 1:], rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(virial[:3], ref_virial[:3], rtol=1e-13)
    if nprocs == 1 and newton == "on":
        assert np.array_equal(atoms, ref_atoms) and np.array_equal(virial[:3], ref_virial[:3])
    # and pair granular itself on the same ranks and newton: the same numbers
    granular, gvirial = run_style(tmp_path, "granular", "granular", nprocs=nprocs, newton=newton)
    assert np.array_equal(atoms, granular)
    assert np.array_equal(virial[:3], gvirial[:3])


def test_frozen_atoms_use_the_other_mass(tmp_path, bed):
    """With fix freeze, meff is the moving atom's mass, as in pair granular."""
    tmp, _ = bed
    (tmp_path / "data.bed").write_text((tmp / "data.bed").read_text())
    disk = run_style(tmp_path, "granular/disk", "disk", freeze=True)
    granular = run_style(tmp_path, "granular", "granular", freeze=True)
    assert np.array_equal(disk[0], granular[0])
    assert np.array_equal(disk[1][:3], granular[1][:3])


def test_energy_is_the_elastic_energy(bed, reference, tmp_path):
    """pe = sum over contacts of kn delta^2 / 2 (kn of the type pair), by brute
    force over the minimum images; pair granular reports none."""
    tmp, (types, d, x, y) = bed
    (tmp_path / "data.bed").write_text((tmp / "data.bed").read_text())
    _, virial = run_style(tmp_path, "granular/disk", "disk")
    i, j, delta, _ = contacts(types, d, x, y, BOX)
    kn = np.where((types[i] == 2) | (types[j] == 2), KN_SWIMMER, KN)
    assert virial[3] == pytest.approx((0.5 * kn * delta ** 2).sum(), rel=1e-12)
    assert reference[1][3] == 0.0


def test_single_for_compute_pair_local(tmp_path, bed):
    """compute pair/local through single(): each contact's force components
    equal pair granular's single(), its energy is kn delta^2 / 2, and the
    entries p10, p11 are delx, dely as in pair granular's layout."""
    tmp, (types, d, x, y) = bed
    local = ("compute pl all pair/local fx fy eng dist p10 p11\n"
             "compute pi all property/local patom1 patom2\n"
             "dump l all local 1 local.txt c_pi[1] c_pi[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] "
             "c_pl[5] c_pl[6]\n"
             "dump_modify l format float %.17g")
    tables = {}
    for style, name in (("granular/disk", "disk"), ("granular", "granular")):
        work = tmp_path / name
        work.mkdir()
        (work / "data.bed").write_text((tmp / "data.bed").read_text())
        run_lammps(deck(style, extra=local), work)
        rows = read_atoms(work / "local.txt")
        # contacts only (pair/local lists every pair within the cutoff), one order
        rows = rows[np.lexsort((rows[:, 1], rows[:, 0]))]
        tables[name] = rows
    disk, granular = tables["disk"], tables["granular"]
    assert np.array_equal(disk[:, [0, 1, 2, 3, 5, 6, 7]], granular[:, [0, 1, 2, 3, 5, 6, 7]])
    touching = disk[:, 2] != 0.0
    i, j, delta, _ = contacts(types, d, x, y, BOX)
    assert touching.sum() > 0.8 * len(i)    # the * 2 cutoff 1.0 hides the widest swimmer pairs
    pid = disk[touching, 0].astype(int) - 1
    qid = disk[touching, 1].astype(int) - 1
    kn = np.where((types[pid] == 2) | (types[qid] == 2), KN_SWIMMER, KN)
    overlap = 0.5 * (d[pid] + d[qid]) - disk[touching, 5]
    np.testing.assert_allclose(disk[touching, 4], 0.5 * kn * overlap ** 2, rtol=1e-9)
    assert (granular[:, 4] == 0.0).all()


# the head of these tests' decks: 2D disks, a floor at y = 0, periodic x
DISK_HEAD = """
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p fm p
comm_modify vel yes
"""


NVE_BED = DISK_HEAD + """read_data data.bed
pair_style {style}
pair_coeff * * {grain}
pair_coeff * 2 {swimmer}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix integrate all {integrator}
fix gravity all gravity 1.0 vector 0 -1 0
fix floor all wall/gran granular hooke {kn} 0.0 damping velocity &
  tangential linear_nohistory 0 0 yplane 0.0 NULL
fix 2d all enforce2d
timestep 1.1e-4
run 1000
write_dump all custom final.txt id x y vx vy modify sort id format float %.17g
"""


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.mpi)])
def test_fix_nve_follows_nve_sphere_with_pair_granular(tmp_path, nprocs, bed):
    """The disks never spin: 1000 steps of a bed falling on a floor with fix
    nve and granular/disk end where fix nve/sphere and pair granular end, bit
    for bit (a chaotic bed: any difference would have grown)."""
    tmp, _ = bed
    ends = {}
    for style, integrator in (("granular", "nve/sphere"), ("granular/disk", "nve")):
        work = tmp_path / integrator.replace("/", "_")
        work.mkdir()
        (work / "data.bed").write_text((tmp / "data.bed").read_text())
        run_lammps(NVE_BED.format(style=style, integrator=integrator, grain=GRAIN_LINE,
                                  swimmer=SWIMMER_LINE, kn=KN), work, nprocs=nprocs)
        ends[integrator] = read_atoms(work / "final.txt")
    start = read_atoms_from_data(tmp / "data.bed")
    assert np.abs(ends["nve"][:, 1:3] - start).max() > 1e-3    # the bed moved
    assert np.array_equal(ends["nve"], ends["nve/sphere"])


def read_atoms_from_data(path):
    lines = path.read_text().splitlines()
    start = lines.index("Atoms # sphere") + 2
    rows = []
    for ln in lines[start:]:
        if not ln.strip():
            break
        rows.append([float(v) for v in ln.split()[4:6]])
    return np.array(rows)


RESTART = """
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
{setup}
neighbor 0.3 bin
fix integrate all nve
fix 2d all enforce2d
timestep 1.1e-4
compute pl all pair/local dist
compute n all reduce sum c_pl
thermo_style custom step c_n
{before}
run 200
print "$(c_n:%.17g)" file listed.txt screen no
write_dump all custom final.txt id x y vx vy fx fy modify sort id format float %.17g
"""


def test_restart_restores_the_style(tmp_path, bed):
    """write_restart / read_restart keep the coefficients, the damping models,
    the per-type cutoffs and the mixing rule: a run read from the restart file
    continues the written run bit for bit, and its pair/local sees the same
    pairs (pair/local filters by the cutoffs, and the 1-2 cutoff is mixed)."""
    tmp, _ = bed
    setup = "\n".join([
        "read_data data.bed",
        "pair_style granular/disk",
        "pair_modify mix arithmetic",
        f"pair_coeff 1 1 hooke {KN} {TSUJI} damping tsuji cutoff 1.3",
        f"pair_coeff 2 2 hooke {KN_SWIMMER} {TSUJI} damping tsuji cutoff 0.5"])
    results = {}
    for name, script in (
            ("written", RESTART.format(setup=setup, before="run 100\nwrite_restart bed.restart")),
            ("read", None)):
        work = tmp_path / name
        work.mkdir()
        (work / "data.bed").write_text((tmp / "data.bed").read_text())
        if script is None:
            (work / "bed.restart").write_bytes((tmp_path / "written" / "bed.restart").read_bytes())
            script = RESTART.format(setup="read_restart bed.restart", before="")
        run_lammps(script, work)
        results[name] = (read_atoms(work / "final.txt"), np.loadtxt(work / "listed.txt"))
    assert np.array_equal(results["read"][0], results["written"][0])
    assert results["read"][1] == results["written"][1]
    # the mixing rule matters: the geometric 1-2 cutoff (sqrt(1.3 * 0.5) = 0.806) lists
    # fewer pairs than the arithmetic one (0.9)
    work = tmp_path / "geometric"
    work.mkdir()
    (work / "data.bed").write_text((tmp / "data.bed").read_text())
    run_lammps(RESTART.format(setup=setup.replace("arithmetic", "geometric"), before="run 100"),
               work)
    assert np.loadtxt(work / "listed.txt") < results["written"][1]


def tsuji_polynomial(c):
    """pair granular's map of the value typed after damping tsuji to eta."""
    return (1.2728 - 4.2783 * c + 11.087 * c ** 2 - 22.348 * c ** 3 + 27.467 * c ** 4
            - 18.022 * c ** 5 + 4.8218 * c ** 6)


def tsuji_input(eta):
    """The typed value that pair granular maps to eta (bisection; decreasing)."""
    lo, hi = 0.01, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if tsuji_polynomial(mid) > eta else (lo, mid)
    return 0.5 * (lo + hi)


def test_mixed_coefficients(tmp_path, bed):
    """A type pair not given explicitly mixes kn and the (mapped) damp
    geometrically, as pair granular does, and keeps the two types' damping
    model.  (Pair granular of 29 Sep 2021 leaves the mixed pair's damping
    model unset, memory that happens to read 0 = velocity here, so its mixed
    tsuji pairs are damped as velocity pairs: compared with an explicit
    pair_coeff instead, to round-off: the typed value is the polynomial's
    inverse.)"""
    tmp, _ = bed
    kn12 = np.sqrt(KN * KN_SWIMMER)
    eta12 = np.sqrt(tsuji_polynomial(TSUJI) * tsuji_polynomial(0.5))
    explicit = (f"pair_coeff 1 2 hooke {kn12!r} {tsuji_input(eta12)!r} damping tsuji "
                "tangential linear_nohistory 0 0\n")
    forces = {}
    for style, one_two in (("granular", explicit), ("granular/disk", "")):
        work = tmp_path / style.replace("/", "_")
        work.mkdir()
        (work / "data.bed").write_text((tmp / "data.bed").read_text())
        script = deck(style).replace(f"pair_coeff * 2 {SWIMMER_LINE}",
                                     one_two + f"pair_coeff 2 2 hooke {KN_SWIMMER} 0.5 damping "
                                     "tsuji tangential linear_nohistory 0 0")
        script = script.replace("pair_coeff * *", "pair_coeff 1 1")
        run_lammps(script, work)
        forces[style] = read_atoms(work / "atoms.txt")
    scale = np.abs(forces["granular"][:, 1:]).max()
    np.testing.assert_allclose(forces["granular/disk"], forces["granular"], rtol=0,
                               atol=1e-12 * scale)


def test_extract_kn_and_damp_for_fix_adapt(tmp_path):
    """extract("kn") and extract("damp") are the per-type-pair arrays the force
    uses (fix adapt finds them by name and re-inits the style): on a bed at
    rest, where only the spring acts, doubling kn doubles every force."""
    write_bed(tmp_path / "data.bed", type2=0.0, speed=0.0)
    forces = {}
    for name, extra in (
            ("base", ""),
            ("adapted", f"variable twice equal {2 * KN!r}\nvariable damp equal 0.1\n"
                        "fix a all adapt 1 pair granular/disk kn 1 1 v_twice "
                        "pair granular/disk damp 1 1 v_damp reset no")):
        work = tmp_path / name
        work.mkdir()
        (work / "data.bed").write_text((tmp_path / "data.bed").read_text())
        run_lammps(deck("granular/disk", extra=extra), work)
        forces[name] = read_atoms(work / "atoms.txt")[:, 1:3]
    assert np.abs(forces["base"]).max() > 1.0
    np.testing.assert_allclose(forces["adapted"], 2.0 * forces["base"], rtol=1e-12, atol=1e-9)


def test_pair_modify(tmp_path, bed, reference):
    """pair_modify's general options work: shift (no energy offset to remove:
    the force and energy vanish at contact) changes no force; compute no leaves
    forces, virial and energy zero."""
    tmp, _ = bed
    (tmp_path / "data.bed").write_text((tmp / "data.bed").read_text())
    atoms, _ = run_style(tmp_path, "granular/disk", "shift", extra="pair_modify shift yes")
    assert np.array_equal(atoms, reference[0])
    atoms, virial = run_style(tmp_path, "granular/disk", "off",
                              extra="pair_modify compute no")
    assert (atoms[:, 1:] == 0.0).all() and (virial == 0.0).all()


def test_registered_on_the_python_and_stock_lmp_paths(tmp_path, bed, reference, monkeypatch):
    """The style is registered with the fixes and computes: it is in
    sandswim.styles(), and a sandswim.lammps() instance and the stock lmp
    (through sandswim.preamble()) compute the launcher's forces.  (plugin
    load: lammpsplugin_init registers it as a pair plugin, v1 creator;
    test_loading.py's plugin host, when built, loads the same library.)"""
    assert "pair granular/disk" in sandswim.styles()
    tmp, _ = bed
    script = deck("granular/disk")
    work = tmp_path / "python"
    work.mkdir()
    (work / "data.bed").write_text((tmp / "data.bed").read_text())
    monkeypatch.chdir(work)
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
    lmp.commands_string(script)
    lmp.close()
    assert np.array_equal(read_atoms(work / "atoms.txt"), reference[0])
    stock = shutil.which("lmp")
    if stock is None:
        pytest.skip("stock lmp not installed")
    work = tmp_path / "stock"
    work.mkdir()
    (work / "data.bed").write_text((tmp / "data.bed").read_text())
    (work / "in.test").write_text(sandswim.preamble() + script)
    subprocess.run([stock, "-in", "in.test", "-log", "none"], cwd=work, check=True,
                   capture_output=True, env=env_with_python(), timeout=120)
    assert np.array_equal(read_atoms(work / "atoms.txt"), reference[0])
