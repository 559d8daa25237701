"""Hard cases stay numerically stable (issue 10): short DEM runs at the edges.

Each case runs in its own Python subprocess (an in-process LAMMPS through the
``sandswim`` module, measured through its API) so that a LAMMPS ERROR, such as
``thermo_modify lost error`` when an atom leaves the box, ends that process
only: the test then fails with the ERROR line.  The case writes its
measurements to a JSON file; the test asserts on them.  Overlaps are computed
by brute force from the atom arrays (``max_overlaps``).
"""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import conftest

HERE = pathlib.Path(__file__).resolve().parent
POTENTIALS = conftest.SOURCE / "potentials"


def run_case(name, tmp_path, timeout=300):
    """Run CASES[name] in a subprocess; its measurements (a dict)."""
    out = pathlib.Path(tmp_path) / f"{name}.json"
    code = (f"import sys, json; sys.path.insert(0, {str(HERE)!r}); import test_stability as t; "
            f"json.dump(t.CASES[{name!r}](), open({str(out)!r}, 'w'))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=timeout, env=conftest.env_with_python())
    if proc.returncode != 0 or not out.exists():
        raise AssertionError(f"case {name} failed ({proc.returncode}): "
                             f"{conftest.error_line(proc)}\n{proc.stdout[-3000:]}\n"
                             f"{proc.stderr[-3000:]}")
    return json.loads(out.read_text())


# ---------------------------------------------------------------------------
# measurements (run inside the subprocess)

def _atoms(lmp):
    from test_fix_swimmer_support import atoms
    return atoms(lmp)


def _periodic(lmp):
    return lmp.extract_box()[5]


def max_overlaps(lmp, a=None):
    """Largest overlaps: grain-grain (type 1 pairs), grain-disk and disk-disk
    (type 2 = swimmer disks), and of grains with the floor at y = 0 when the box
    is not periodic in y; periodic directions by the minimum image."""
    a = _atoms(lmp) if a is None else a
    boxlo, boxhi = lmp.extract_box()[:2]
    prd = np.array(boxhi) - np.array(boxlo)
    periodic = _periodic(lmp)
    x, r, typ = a["x"][:, :2], a["radius"], a["type"]
    worst = {"grain": 0.0, "disk_grain": 0.0, "disk_disk": 0.0, "floor": 0.0}
    for i in range(len(x) - 1):
        d = x[i + 1:] - x[i]
        for k in range(2):
            if periodic[k]:
                d[:, k] -= prd[k] * np.round(d[:, k] / prd[k])
        delta = r[i] + r[i + 1:] - np.sqrt((d * d).sum(axis=1))
        ti, tj = typ[i], typ[i + 1:]
        for key, sel in (("grain", (ti == 1) & (tj == 1)),
                         ("disk_grain", (ti == 2) ^ (tj == 2)),
                         ("disk_disk", (ti == 2) & (tj == 2))):
            if np.any(sel):
                worst[key] = max(worst[key], float(delta[sel].max(initial=0.0)))
    if not periodic[1]:
        worst["floor"] = max(0.0, float((r - (x[:, 1] - boxlo[1]))[typ == 1].max()))
    return worst


def _merge(acc, new):
    for k, v in new.items():
        acc[k] = max(acc.get(k, 0.0), v)
    return acc


def elastic_energy(lmp, a, kn, kn_wall=None):
    """0.5 kn delta^2 over every grain pair (and the floor at y = 0 with kn_wall)."""
    from test_fix_swimmer_support import grain_pair_energy
    boxlo, boxhi = lmp.extract_box()[:2]
    prd = np.array(boxhi) - np.array(boxlo)
    e = grain_pair_energy(a, prd, 2, kn)    # min image in y harmless: the box is tall
    if kn_wall is not None:
        delta = np.maximum(0.0, a["radius"] - (a["x"][:, 1] - boxlo[1]))
        e += 0.5 * kn_wall * float((delta * delta).sum())
    return e


def natoms(lmp):
    return int(lmp.get_natoms())


def gravity_bed(preset, width=16, rows=8, spacing=1.2, temperature=0.0, seed=4711,
                top=None, extra=""):
    """A 2D bed on a floor (y = 0, fix wall/gran, elastic) under gravity g = 1, periodic
    in x: ``rows`` rows of a square lattice of ``spacing`` with the presets' grains
    (d uniform on 0.85..1.15, area density 1, from a hash of the position), the
    preset's contact law and dt_preset, ``thermo_modify lost error``."""
    height = top if top is not None else rows * spacing + 20.0
    return "\n".join([
        "units lj", "dimension 2", "atom_style sphere", "atom_modify map array",
        "boundary p f p", "comm_modify vel yes",
        f"region box block 0 {width * spacing} 0 {height} -0.5 0.5 units box",
        "create_box 1 box",
        f"lattice sq {1.0 / spacing ** 2:.17g} origin 0.5 0.5 0.0",
        f"region bed block 0 {width * spacing} 0 {rows * spacing} -0.5 0.5 units box",
        "create_atoms 1 region bed",
        f"variable hash atom abs(sin(12.9898*x+78.233*y+{seed}.0)*43758.5453)",
        "variable dgrain atom 0.85+0.3*(v_hash-floor(v_hash))",
        "set type 1 diameter v_dgrain", "set type 1 density/disc 1.0",
        f"include {POTENTIALS / (preset + '.lmp')}",
        "pair_style granular",
        "pair_coeff * * hooke ${kn_grain} ${tsuji_grain} damping tsuji "
        "tangential linear_nohistory 0 0",
        "neighbor 0.3 bin", "neigh_modify every 1 delay 0 check yes",
        "fix bottom all wall/gran granular hooke ${kn_wall} 0.0 damping velocity "
        "tangential linear_nohistory 0 0 yplane 0.0 NULL",
        "fix gravity all gravity 1.0 vector 0 -1 0",
        "fix nve all nve/sphere disc", "fix twod all enforce2d",
        "timestep ${dt_preset}",
        "thermo 0", "thermo_modify lost error",
        (f"velocity all create {temperature} {seed} dist gaussian mom yes rot no"
         if temperature > 0.0 else ""),
        extra,
    ]) + "\n"


def _lmp():
    from test_fix_swimmer_support import make_lammps
    return make_lammps()


def _var(lmp, name):
    return float(lmp.extract_variable(name, None, 0))


# ---------------------------------------------------------------------------
# 1. the hard preset at dt_preset

HARD_DT = 1.1e-5          # potentials/hard.lmp dt_preset = tc_grain/153
HARD_OVERLAP = 0.00035    # potentials/README.md: hard, grain-grain under the paper's lid
HARD_CHECKS, HARD_EVERY = 100, 5000    # 500,000 steps = 5.5 time units: the bed lands and settles
HARD_WIDTH, HARD_ROWS, HARD_SPACING = 8, 4, 1.2


def case_hard_preset():
    # an 8 x 4 lattice of 32 grains, released at rest 0.025..0.175 above each other and
    # the floor: the rows land on the floor and on each other, bounce (e = 0.7 between
    # grains, elastic floor) and settle
    from test_fix_swimmer_support import kinetic_energy
    lmp = _lmp()
    lmp.commands_string(gravity_bed("hard", width=HARD_WIDTH, rows=HARD_ROWS,
                                    spacing=HARD_SPACING))
    lmp.command("run 0 post no")
    kn, kn_wall = _var(lmp, "kn_grain"), _var(lmp, "kn_wall")
    assert _var(lmp, "dt_preset") == HARD_DT

    def energy(a):
        grav = float((a["rmass"] * a["x"][:, 1]).sum())    # g = 1
        return kinetic_energy(a) + grav + elastic_energy(lmp, a, kn, kn_wall)

    a = _atoms(lmp)
    n0, e0 = natoms(lmp), energy(a)
    worst, settled, rise, kes = {}, {}, 0.0, []
    for k in range(HARD_CHECKS):
        lmp.command(f"run {HARD_EVERY} pre no post no")
        a = _atoms(lmp)
        rise = max(rise, energy(a) - e0)
        kes.append(kinetic_energy(a))
        o = max_overlaps(lmp, a)
        _merge(worst, o)
        if k >= 0.8 * HARD_CHECKS:
            _merge(settled, o)
    out = {"n0": n0, "n": natoms(lmp), "e0": e0, "dissipated": e0 - energy(a),
           "rise": rise, "ke_max": max(kes), "ke_end": kes[-1],
           "steps": HARD_CHECKS * HARD_EVERY, "worst": worst, "settled": settled,
           "mass_max": float(a["rmass"].max())}
    lmp.close()
    return out


def test_hard_preset_at_its_largest_dt_energy_and_overlap_bounded(tmp_path):
    r = run_case("hard_preset", tmp_path)
    print(r)
    assert r["n"] == r["n0"]
    # dissipative (tsuji dashpot, e = 0.7), no work done on the system (the floor is
    # elastic and fixed): the total energy (kinetic + m g y + elastic) may not rise
    # above its start; tolerance 1e-3 of the largest kinetic energy, for Verlet's
    # O(dt^2) error of contacts that open and close mid-step
    assert r["rise"] <= 1.0e-3 * r["ke_max"], r
    # it fell, bounced and settled: most of the energy it gained is gone
    assert r["dissipated"] > 0.5 * r["ke_max"], r
    assert r["ke_end"] < 0.01 * r["ke_max"], r
    # transient overlaps: an elastic impact at speed v overlaps by v sqrt(m / kn); no
    # grain falls faster than sqrt(2 g H) over the bed's whole initial gap height
    # H = rows (spacing - 0.85) + 0.175, and a pair closes at twice that at most
    v = 2.0 * np.sqrt(2.0 * (HARD_ROWS * (HARD_SPACING - 0.85) + 0.175))
    impact = v * np.sqrt(r["mass_max"] / 1.0e6)
    assert r["worst"]["grain"] < impact and r["worst"]["floor"] < impact, (r, impact)
    # settled (last fifth of the run): below the preset's bound, the README's largest
    # resting overlap under the paper's lid (a heavier load than this bed's own weight)
    assert r["settled"]["grain"] < HARD_OVERLAP, r
    assert r["settled"]["floor"] < HARD_OVERLAP, r


# 2. fast inflation into a jammed bed

INFLATE_DT = 2.0e-5     # kn = 1e5: contact time pi sqrt(m/2 / kn) = 0.0062 = 310 dt
INFLATE_KN = 1.0e5      # the stiff preset's stiffness


def swimmer_energy(lmp, fixids, kn, grains=True):
    """Bed energy of the balance (docs/fix_swimmer.rst, test_fix_swimmer_energy.py):
    kinetic + grain-grain + each fix's E_contact + E_bond - E_mass, and the summed
    W_actuator_total, in an elastic, gravity-free scene."""
    from test_fix_swimmer_support import V, fix_vector, kinetic_energy
    a = _atoms(lmp)
    e, w = kinetic_energy(a), 0.0
    if grains:
        e += elastic_energy(lmp, a, kn)
    for f in fixids:
        v = fix_vector(lmp, f)
        e += v[V["E_contact"]] + v[V["E_bond"]] - v[V["E_mass"]]
        w += v[V["W_actuator_total"]]
    return e, w, a


def swimmer_run(deck, fixids, kn, checks, every, grains=True):
    """Run ``checks`` x ``every`` steps; the balance's worst residual, the work, the
    worst overlaps and the atom counts."""
    import time
    from test_fix_swimmer_support import V, fix_vector
    lmp = _lmp()
    lmp.commands_string(deck)
    lmp.command("run 0 post no")
    n0 = natoms(lmp)
    e0, w0, a = swimmer_energy(lmp, fixids, kn, grains)
    worst, res = max_overlaps(lmp, a), 0.0
    t0 = time.time()
    for _ in range(checks):
        lmp.command(f"run {every} pre no post no")
        e, w, a = swimmer_energy(lmp, fixids, kn, grains)
        res = max(res, abs((w - w0) - (e - e0)))
        _merge(worst, max_overlaps(lmp, a))
    out = {"n0": n0, "n": natoms(lmp), "work": w - w0, "residual": res, "overlap": worst,
           "wall": time.time() - t0,
           "vectors": {f: fix_vector(lmp, f).tolist() for f in fixids},
           "V": dict(V)}
    lmp.close()
    return out


def case_fast_inflation():
    # ~530 elastic grains 0.98..1.0 on a square lattice of spacing 1.0 (gaps <= 0.02,
    # the lattice's contact density) in a periodic box, so the bed cannot give way; a
    # D+ = 4 swimmer at F = D+ / (4 T) = 10 (T = 0.1), one whole stroke (4 T = 20,000
    # steps); the bond's natural length changes at (L0+ - L0-) / T = 50 and the
    # surfaces at dD/dt / 2 = 10
    from test_fix_swimmer_support import bed_script
    deck = bed_script(box=24.0, spacing=1.0, dmin=0.98, dmax=1.0, hole=0.52, dplus=4.0,
                      period=0.1, kn=INFLATE_KN, dt=INFLATE_DT, seed=5,
                      commands="thermo_modify lost error")
    return swimmer_run(deck, ["sw"], INFLATE_KN, checks=40, every=500)


def test_fast_inflation_into_a_jammed_bed(tmp_path):
    r = run_case("fast_inflation", tmp_path)
    v, V = r["vectors"]["sw"], r["V"]
    print({k: r[k] for k in ("n0", "n", "work", "residual", "overlap", "wall")})
    assert v[V["F"]] == pytest.approx(10.0)
    assert r["n"] == r["n0"]
    # the balance W_actuator = d(bed energy) closes (test_fix_swimmer_energy.py closes it
    # to 1e-5 |W| at F = 2, kn = 1e4, dt = 5e-5): the same 1e-5 |W| here, at a step
    # that keeps (v dt) / (contact size) as small (measured 1.7e-6 |W|, W = 8.0e4)
    assert abs(r["work"]) > 100.0, r["work"]
    assert r["residual"] < 1.0e-5 * abs(r["work"]), (r["residual"], r["work"])
    # overlaps bounded: a grain bouncing elastically off a disk driven at v = 50 leaves
    # at 2 v at most, and an elastic impact at relative speed u overlaps by
    # u sqrt(meff / kn): 2 * 50 * sqrt((pi/4) / 1e5) = 0.28 bounds both kinds
    bound = 2.0 * 50.0 * np.sqrt(0.25 * np.pi / INFLATE_KN)
    assert r["overlap"]["disk_grain"] < bound, r["overlap"]
    assert r["overlap"]["grain"] < bound, r["overlap"]


# ---------------------------------------------------------------------------
# 3. a lid dropped onto a loose bed

LID_DROP = 2.0      # the lid starts this far above the top grains' centres
LID_CHECKS, LID_EVERY = 200, 1000    # 200,000 steps of the medium dt_preset = 22 time units


def case_lid_drop(damp=0.0):
    # a loose 12 x 6 bed (spacing 1.3), medium preset, the paper's lid (line density
    # 100, elastic), released at rest LID_DROP above the top row's centres
    from test_fix_swimmer_support import kinetic_energy
    rows, spacing = 6, 1.3
    h0 = (rows - 0.5) * spacing + LID_DROP
    deck = gravity_bed("medium", width=12, rows=rows, spacing=spacing, top=h0 + 10.0,
                       extra=f"fix lid all wall/lid kn ${{kn_wall}} height {h0} velocity 0.0 "
                       f"damp {damp}")
    lmp = _lmp()
    lmp.commands_string(deck)
    lmp.command("run 0 post no")

    def lid(n):
        return float(lmp.extract_fix("lid", 0, 1, n - 1))

    n0 = natoms(lmp)
    heights, speeds, above, lid_overlap, worst = [], [], 0, 0.0, {}
    for _ in range(LID_CHECKS):
        lmp.command(f"run {LID_EVERY} pre no post no")
        a = _atoms(lmp)
        h = lid(1)
        heights.append(h)
        speeds.append(abs(lid(2)))
        # a grain has passed the lid when its centre is above it
        above = max(above, int((a["x"][:, 1] > h).sum()))
        lid_overlap = max(lid_overlap, float((a["radius"] - (h - a["x"][:, 1])).max()))
        _merge(worst, max_overlaps(lmp, a))
    out = {"n0": n0, "n": natoms(lmp), "h0": h0, "heights": heights, "speeds": speeds,
           "above": above, "lid_overlap": lid_overlap, "worst": worst,
           "ke_end": kinetic_energy(a), "lid_mass": lid(11), "end": max_overlaps(lmp, a),
           "lid_overlap_end": float((a["radius"] - (h - a["x"][:, 1])).max())}
    lmp.close()
    return out


def test_lid_dropped_onto_a_loose_bed(tmp_path):
    # the paper's lid: elastic (restitution 1), no drag
    r = run_case("lid_drop", tmp_path)
    print({k: v for k, v in r.items() if k not in ("heights", "speeds")},
          "h_end", r["heights"][-1], "v_max", max(r["speeds"]), "v_end", r["speeds"][-1])
    assert r["n"] == r["n0"]
    assert r["above"] == 0
    # it fell and landed: the lid came down by more than the drop
    assert min(r["heights"]) < r["h0"] - LID_DROP
    # no energy is made: the lid, landing on a bed that only dissipates, never
    # rebounds above its release height (tolerance 1e-3 of the drop).  It does
    # rebound almost that far (measured 9.02 of 9.15): the grains' dashpots barely
    # damp the heavy lid's slow bounce, so the elastic lid does not settle in 10
    # time units (see the damped variant)
    assert max(r["heights"]) < r["h0"] + 1.0e-3 * LID_DROP, r["heights"]
    # overlaps: the lid's impact energy M g (drop + fall) goes into the contacts; the
    # README's medium overlaps under the resting lid are 0.029 / 0.027; measured
    # transient 0.16 (floor, grains, lid), bounded here by a quarter diameter
    assert r["lid_overlap"] < 0.25, r
    assert r["worst"]["grain"] < 0.25 and r["worst"]["floor"] < 0.25, r


def test_lid_dropped_with_drag_settles(tmp_path):
    # the same drop with a drag on the lid (damp 2: terminal speed g / 2, and its bounce
    # on the bed decays as exp(-t))
    r = run_case("lid_drop_damped", tmp_path)
    print({k: v for k, v in r.items() if k not in ("heights", "speeds")},
          "h_end", r["heights"][-1], "v_max", max(r["speeds"]), "v_end", r["speeds"][-1])
    assert r["n"] == r["n0"]
    assert r["above"] == 0
    # settled: its speed decayed below 1% of the largest seen, and its height changed
    # by less than 1e-3 over the last tenth of the run
    assert r["speeds"][-1] < 0.01 * max(r["speeds"]), r["speeds"]
    tail = r["heights"][-LID_CHECKS // 10:]
    assert max(tail) - min(tail) < 1.0e-3, tail
    # resting under the lid.  The lattice's columns do not rearrange, and the lid
    # rests on the few tallest (polydispersity), so the README's 0.027 / 0.029 for a
    # disordered bed do not apply (measured 0.049 at the lid, the floor and between
    # grains); the static bound: the lid's whole weight plus the bed's on one column,
    # (M + m_bed) g / kn
    static = (r["lid_mass"] + 72 * 0.8) / 1.0e4
    assert r["lid_overlap_end"] < static, (r, static)
    assert r["end"]["grain"] < static and r["end"]["floor"] < static, (r, static)


# ---------------------------------------------------------------------------
# 4. a swimmer 40 times the grains

BIG_DT = 2.0e-4    # kn = 1e4, grains 0.9..1.0: contact time 0.02 = 100 dt


def case_big_swimmer(checks=5):
    # D+ = 40, D- = 20 in ~3500 grains of d = 0.9..1.0 (square lattice of spacing 1.0,
    # box 72 x 72, periodic); the disks start 32 apart (lminus 32, lplus 40: gap 2),
    # T = 2 (F = D+ / (4 T) = 5); 5 x 500 steps = t 0.5, a quarter of phase A (the
    # validation variant: 40 x 500 = t 4, phases A and B)
    from test_fix_swimmer_support import bed_script
    deck = bed_script(box=72.0, spacing=1.0, dmin=0.9, dmax=1.0, hole=0.52, dplus=40.0,
                      period=2.0, separation=32.0, swimmer="lminus 32 lplus 40",
                      kn=1.0e4, dt=BIG_DT, seed=9, commands="thermo_modify lost error")
    return swimmer_run(deck, ["sw"], 1.0e4, checks=checks, every=500)


@pytest.mark.parametrize("case", ["big_swimmer",
                                  pytest.param("big_swimmer_ab", marks=pytest.mark.validation)])
def test_swimmer_forty_times_the_grains(tmp_path, case):
    r = run_case(case, tmp_path, timeout=900)
    v, V = r["vectors"]["sw"], r["V"]
    print({k: r[k] for k in ("n0", "n", "work", "residual", "overlap", "wall")},
          "L", v[V["L"]], "contacts", v[V["contacts"]])
    assert r["n"] == r["n0"]
    # the shape at the end: phase A (D- anterior, D+ posterior), or after phase B the
    # reverse
    shape = (20.0, 40.0) if case == "big_swimmer" else (40.0, 20.0)
    assert (v[V["D_A"]], v[V["D_P"]]) == pytest.approx(shape)
    assert v[V["contacts"]] > 10    # the disks push on the bed (measured 27)
    # the balance closes as in a small bed (1e-5 |W|, test_fix_swimmer_energy.py)
    assert r["residual"] < 1.0e-5 * abs(r["work"]), r
    # overlaps bounded.  The impact estimate (the bond opens at (L0+ - L0-) / T = 4, a
    # grain hit elastically leaves at 8, overlapping by 8 sqrt((pi/4) / 1e4) = 0.071)
    # does not hold: the disks (masses 854 and 214) are pistons, and the bed's force
    # chains carry their push quasi-statically (measured 0.142 grain-grain, 0.088
    # disk-grain).  Bound: a fifth of a diameter, where the grains still keep their
    # identity (the regime of the README's soft preset, 0.18)
    assert r["overlap"]["grain"] < 0.2 and r["overlap"]["disk_grain"] < 0.2, r


# ---------------------------------------------------------------------------
# 5. two swimmers that run into each other

def case_two_swimmers():
    # swimmer a (anterior D- = 2 towards +x) extends into swimmer b's posterior
    # (D+ = 4), 1 unit away, at F = 10 (T = 0.1: L0 grows at 50) in ~740 elastic
    # grains, kn = 1e5 (dt as in case 2); one whole stroke
    from test_fix_swimmer_support import bed_script
    swimmers = [("a", [8.0, 15.0, 0.0], 0, "mass fixed"),
                ("b", [17.0, 15.0, 0.0], 0, "mass fixed")]
    deck = bed_script(box=30.0, spacing=1.1, dmin=0.9, dmax=1.0, hole=0.52, dplus=4.0,
                      period=0.1, kn=INFLATE_KN, dt=INFLATE_DT, swimmers=swimmers, seed=3,
                      commands="thermo_modify lost error")
    return swimmer_run(deck, ["a", "b"], INFLATE_KN, checks=40, every=500)


def test_two_swimmers_run_into_each_other(tmp_path):
    r = run_case("two_swimmers", tmp_path)
    print({k: r[k] for k in ("n0", "n", "work", "residual", "overlap", "wall")})
    assert r["n"] == r["n0"]
    # they met
    assert r["overlap"]["disk_disk"] > 0.0, r
    # no blow-up: a disk driven at 50 into another, elastic (restitution_swimmer 1),
    # overlaps by at most 2 * 50 sqrt(meff / kn) with meff < the anterior's mass
    # 0.68 pi = 2.1: 0.46; grains as in case 2
    assert r["overlap"]["disk_disk"] < 2 * 50.0 * np.sqrt(0.68 * np.pi / INFLATE_KN), r
    # grains squeezed between the two closing disks can gain more than one elastic
    # bounce's 2 v (measured 0.29 grain-grain, 0.25 disk-grain, above case 2's 0.28):
    # bound 4 * 50 sqrt((pi/4) / kn) = 0.56, twice that of one bounce
    bound = 4.0 * 50.0 * np.sqrt(0.25 * np.pi / INFLATE_KN)
    assert r["overlap"]["grain"] < bound and r["overlap"]["disk_grain"] < bound, r
    # energy bounded: both fixes' work closes the balance (1e-5 |W|, as in case 2)
    assert r["residual"] < 1.0e-5 * abs(r["work"]), r


# ---------------------------------------------------------------------------
# 6. a disk shrinking to D- while grains rush into the void

def case_deflation():
    # ~520 elastic grains 0.98..1.0 on a square lattice of spacing 0.97: every lattice
    # contact overlaps by 0.01..0.03, a bed under pressure in a periodic box; a D+ = 4
    # swimmer, T = 0.5, deflate 0.1: in phase B the posterior shrinks from 4 to 2 in
    # 0.05 (its surface moves at 20), phases A and B = 10,000 steps
    from test_fix_swimmer_support import bed_script
    deck = bed_script(box=24.0, spacing=0.97, dmin=0.98, dmax=1.0, hole=0.52, dplus=4.0,
                      period=0.5, swimmer="deflate 0.1", kn=1.0e4, dt=1.0e-4, seed=6,
                      commands="thermo_modify lost error")
    out = swimmer_run(deck, ["sw"], 1.0e4, checks=20, every=500)
    return out


def test_deflation_grains_rush_into_the_void(tmp_path):
    r = run_case("deflation", tmp_path)
    v, V = r["vectors"]["sw"], r["V"]
    print({k: r[k] for k in ("n0", "n", "work", "residual", "overlap", "wall")},
          "D_P", v[V["D_P"]], "contacts", v[V["contacts"]])
    assert r["n"] == r["n0"]
    assert v[V["D_P"]] == pytest.approx(2.0)
    # the grains followed the shrinking disk: it touches grains again at D-
    assert v[V["contacts"]] > 0
    # overlaps bounded: in phase A the bond opens at (L0+ - L0-) / T = 10, a grain hit
    # elastically leaves at 20 and overlaps by 20 sqrt((pi/4) / 1e4) = 0.177 at most,
    # on top of the bed's stored overlaps (0.03): bound 0.21 (measured 0.164 grain-grain,
    # 0.147 disk-grain)
    bound = 20.0 * np.sqrt(0.25 * np.pi / 1.0e4) + 0.03
    assert r["overlap"]["grain"] < bound and r["overlap"]["disk_grain"] < bound, r
    # the balance still closes while the disk's mass and the grains' energy change
    # fast: test_fix_swimmer_energy.py reaches 1e-5 |W| at dt = 5e-5; at dt = 1e-4 the
    # O(dt^2) residual is 4 times larger: 4e-5 |W| (measured 1.6e-5 |W|, W = 6.2e3)
    assert r["residual"] < 4.0e-5 * abs(r["work"]), r


CASES = {"hard_preset": case_hard_preset, "fast_inflation": case_fast_inflation,
         "lid_drop": case_lid_drop,
         "lid_drop_damped": lambda: case_lid_drop(damp=2.0), "big_swimmer": case_big_swimmer,
         "big_swimmer_ab": lambda: case_big_swimmer(checks=40),
         "two_swimmers": case_two_swimmers, "deflation": case_deflation}
