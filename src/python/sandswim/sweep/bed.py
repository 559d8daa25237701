"""The beds of a sweep: the bed tool's DEM-settled beds, or hard-disk beds made
by EDMD (a profile's ``bed_engine``), each with the case's swimmer.
"""

import pathlib
import sys
import time

from .profile import BED_ENGINES, SweepError, _case_scene


def make_point_bed(profile, case, dplus, seed, out, preset=None):
    """The bed with a swimmer of the case at D+ (bed tool, ``docs/beds.md``),
    settled with ``preset`` (default: the profile's ``bed_preset``).

    A profile with ``"bed_engine": "edmd"`` settles its default beds (not a
    DEM setting's own-preset bed) as hard disks instead: :func:`make_edmd_bed`.
    """
    from .. import beds
    c = profile["cases"][case]
    if preset is None and profile.get("bed_engine", BED_ENGINES[0]) == "edmd":
        return make_edmd_bed(profile, case, dplus, seed, out)
    lid = _case_scene(profile, case).lid
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plain = out.with_name(out.stem + "_plain.data")
    depth = c["depth_per_dplus"] * dplus
    spec = beds.BedSpec(width=c["width_per_dplus"] * dplus, depth=depth, lid=lid,
                        preset=preset or profile.get("bed_preset", "medium"), seed=int(seed))
    if not plain.exists() or not pathlib.Path(beds.info_path(plain)).exists():
        beds.make_bed(spec, plain)
    return beds.insert_swimmer(plain, out, dplus=dplus, depth_fraction=c["swimmer_depth"])


def make_edmd_bed(profile, case, dplus, seed, out, progress=None):
    """A hard-disk bed with a swimmer of the case at D+, made by EDMD.

    The cross-check's recipe (``sandswim.crosscheck.settled.make_hard_disk_bed``): a
    seeded lattice of the bed tool's grain count for the case's width and
    depth (packing guess ``beds.PACKING_GUESS``), dropped under the paper's
    lid with TC t_c = 1e-3 and settled until the lid's chunk-mean height
    changes by < 1e-4; then the swimmer is cut in at the case's
    ``swimmer_depth`` below the lid by removing the grains that overlap it
    (``sandswim.crosscheck.swimmer.insert_swimmer``).  No overlap anywhere,
    so neither engine starts from stored elastic energy.  The case must
    have a lid.
    """
    from .. import beds
    from ..crosscheck import settled, swimmer
    c = profile["cases"][case]
    if not _case_scene(profile, case).lid:
        raise SweepError(f"profile '{profile['name']}': bed_engine 'edmd' makes beds under "
                         f"the lid; case {case!r} has a free surface")
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plain = out.with_name(out.stem + "_plain.data")
    width, depth = c["width_per_dplus"] * dplus, c["depth_per_dplus"] * dplus
    n = beds.grain_count(width, depth)
    columns = int(width // settled.DEFAULT.spacing)
    spec = settled.Spec(columns=columns, layers=max(1, int(round(n / columns))), seed=int(seed),
                        spacing=width / columns,
                        settle_max_time=max(settled.DEFAULT.settle_max_time, 4.0 * depth))
    if progress is None:
        progress = lambda line: print(f"{out.name}: {line}", file=sys.stderr, flush=True)
    if not plain.exists():
        cpu = time.process_time()
        settled.make_hard_disk_bed(spec, plain, progress=progress)
        progress(f"settled {spec.columns * spec.layers} grains in "
                 f"{time.process_time() - cpu:.1f} CPU s")
    cpu = time.process_time()
    info = swimmer.insert_swimmer(plain, out, dplus, depth_fraction=c["swimmer_depth"])
    # (beds.insert_swimmer: the bed tool's one insertion, which cuts into a hard-disk bed)
    progress(f"swimmer cut in ({info['removed']} grains removed) in "
             f"{time.process_time() - cpu:.1f} CPU s")
    return info
