"""The four ways to load the sandswim styles, and the launcher as a drop-in for lmp.

Each path runs the same tiny deck (a swimmer in empty space under ``mass
fixed``) and must print the same numbers: the styles are the same code
whichever way they got into LAMMPS.
"""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import BUILD, LAUNCHER, PYDIR, env_with_python, error_line

# fix swimmer's global vector: f_ID[n] is SWIMMER_OUTPUTS[n - 1] (src/model/outputs.h)
SWIMMER_OUTPUTS = ("stroke", "phase", "L", "L0")
L_INDEX, L0_INDEX = 3, 4

# a swimmer alone in a 2D box: 40 steps, prints L0 and L
DECK = """
units lj
dimension 2
atom_style sphere
boundary p p p
region box block -20 20 -20 20 -0.5 0.5
create_box 2 box
create_atoms 1 single  3.0 0.0 0.0
create_atoms 2 single -2.0 0.0 0.0
set type 1 diameter 2.0
set type 2 diameter 4.0
set type * density/disc 0.68
group swimmer type 1 2
comm_modify vel yes
pair_style zero 1.0
pair_coeff * *
fix nve swimmer nve/sphere
fix 2d all enforce2d
fix sw swimmer swimmer dplus 4 period 5 mass fixed
timestep 0.001
thermo_style custom step f_sw[L] f_sw[L0]
thermo_modify format float %.15g
run 40
variable L equal f_sw[L]
variable L0 equal f_sw[L0]
print "RESULT ${L0} ${L}"
""".replace("f_sw[L0]", f"f_sw[{L0_INDEX}]").replace("f_sw[L]", f"f_sw[{L_INDEX}]")

PREAMBLE_NOTE = "python sandswim_load"


def _result(text):
    for line in text.splitlines():
        if line.startswith("RESULT "):
            return tuple(float(v) for v in line.split()[1:])
    raise AssertionError("no RESULT line in output:\n" + text[-3000:])


def _run(cmd, cwd, deck, name="in.swim"):
    (pathlib.Path(cwd) / name).write_text(deck)
    proc = subprocess.run(cmd + ["-in", name, "-log", "none"], cwd=cwd, capture_output=True,
                          text=True, timeout=300, env=env_with_python())
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return _result(proc.stdout)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return _run([str(LAUNCHER)], tmp_path_factory.mktemp("ref"), DECK)


def test_output_indices_are_the_models():
    from sandswim import _model
    assert _model.SWIMMER_OUTPUTS[:4] == SWIMMER_OUTPUTS
    assert (_model.SWIMMER_OUTPUTS[L_INDEX - 1], _model.SWIMMER_OUTPUTS[L0_INDEX - 1]) == \
        ("L", "L0")


def test_import_stays_cheap():
    """``import sandswim`` loads neither numpy nor a compiled module (the
    submodules load on first use)."""
    code = ("import sys, sandswim; "
            "print(sorted(m for m in ('numpy', 'sandswim._model', 'sandswim._edmd') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env_with_python(), timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
    from sandswim import strokes   # and a submodule still loads on demand
    assert strokes.COLUMNS[0] == "stroke"


def test_launcher_runs_the_deck(reference):
    l0, length = reference
    # at t = 0.04 in phase A: L0 = L0- + (L0+ - L0-) t / T, L0- = 2.5 D- = 5
    assert l0 == pytest.approx(5.0 + 5.0 * 0.04 / 5.0, rel=1e-12)
    assert length == pytest.approx(l0, abs=1e-2)


def test_launcher_takes_lmp_options(tmp_path):
    """-var, -echo, -screen, -log work as with lmp (LAMMPS parses them)."""
    (tmp_path / "in.var").write_text('print "VALUE ${x}"\n')
    proc = subprocess.run([str(LAUNCHER), "-in", "in.var", "-var", "x", "42", "-echo", "screen",
                           "-log", "my.log"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0
    assert "VALUE 42" in proc.stdout
    assert "VALUE 42" in (tmp_path / "my.log").read_text()


@pytest.mark.mpi
def test_launcher_under_mpirun(tmp_path, reference):
    got = _run(["mpirun", "-np", "2", "--oversubscribe", str(LAUNCHER)], tmp_path, DECK)
    assert got == pytest.approx(reference, rel=1e-12)


def test_unknown_style_without_loading(tmp_path):
    """Control: the stock lmp without the preamble does not know fix swimmer."""
    lmp = shutil.which("lmp")
    if lmp is None:
        pytest.skip("stock lmp not installed")
    (tmp_path / "in.swim").write_text(DECK)
    proc = subprocess.run([lmp, "-in", "in.swim", "-log", "none"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120, env=env_with_python())
    assert proc.returncode != 0
    assert "Unrecognized fix style 'swimmer'" in error_line(proc)


def test_stock_lmp_with_python_preamble(tmp_path, reference):
    import sandswim
    lmp = shutil.which("lmp")
    if lmp is None:
        pytest.skip("stock lmp not installed")
    assert sandswim.preamble().startswith(PREAMBLE_NOTE)
    got = _run([lmp], tmp_path, sandswim.preamble() + DECK)
    assert got == pytest.approx(reference, rel=1e-12)


def test_python_lammps_instance(tmp_path, reference, monkeypatch):
    import sandswim
    monkeypatch.chdir(tmp_path)    # restored after the test
    lmp = sandswim.lammps(cmdargs=["-log", "none", "-screen", "none"])
    assert {"fix swimmer", "fix wall/lid"} <= set(sandswim.styles())
    lmp.commands_string(DECK.replace('print "RESULT ${L0} ${L}"', ""))
    got = (lmp.extract_variable("L0"), lmp.extract_variable("L"))
    lmp.close()
    assert got == pytest.approx(reference, rel=1e-12)


def test_python_register_into_user_instance(tmp_path, reference, monkeypatch):
    import lammps
    import sandswim
    monkeypatch.chdir(tmp_path)
    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
    assert sandswim.register(lmp) is lmp
    lmp.commands_string(DECK.replace('print "RESULT ${L0} ${L}"', ""))
    got = (lmp.extract_variable("L0"), lmp.extract_variable("L"))
    lmp.close()
    assert got == pytest.approx(reference, rel=1e-12)


def test_python_register_rejects_junk():
    import sandswim
    with pytest.raises(TypeError, match="cannot get a LAMMPS handle"):
        sandswim.register("not a lammps")


def _plugin_host():
    env = os.environ.get("SANDSWIM_PLUGIN_HOST")
    if env:
        return pathlib.Path(env)
    cache = pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache"))
    hits = sorted((cache / "sandswim").glob("plugin-host-*/bin/lmp"))
    return hits[-1] if hits else None


def test_plugin_load(tmp_path, reference):
    """`plugin load` on a LAMMPS built with PLUGIN (tools/build-plugin-host.sh)."""
    host = _plugin_host()
    if host is None or not host.exists():
        pytest.skip("no PLUGIN-enabled LAMMPS: run tools/build-plugin-host.sh (about 10 min)")
    lib = BUILD / "libsandswim.so"
    got = _run([str(host)], tmp_path, f"plugin load {lib}\n" + DECK)
    assert got == pytest.approx(reference, rel=1e-12)
