/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   compute packing/grid (see compute_packing_grid.h, docs/compute_packing_grid.rst)

   Work is done only when an output asks for the compute (thermo, fix
   ave/time, a variable, extract_compute), at most once per timestep:
   compute_scalar, compute_vector and compute_array share one evaluation.
   An evaluation:
     1. each rank deposits its owned atoms of the group (never ghosts: no
        area is counted twice) onto the whole grid;
     2. one MPI_Allreduce sums the grid (nx ny doubles, 1 MB for 512 x 256);
     3. every rank smooths the summed field (the same input and the same
        FFTW_ESTIMATE plans: every rank holds the same field, so the global
        array, the vector and extract_compute agree on every rank), and
        measures the void around the swimmer;
     4. rank 0 appends the field to the file, if one was asked for.
------------------------------------------------------------------------- */

#include "compute_packing_grid.h"

#include "fix_swimmer.h"
#include "packing_field.h"
#include "style_args.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "group.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using sandswim::field::PackingField;

static const char *const SYNTAX =
    "compute ID group packing/grid nx ny sigma S swimmer FIX|GROUP threshold T radius R "
    "[shells N] [profile M] [ybounds lo hi] [memory MB] [file NAME]";

/* ---------------------------------------------------------------------- */

ComputePackingGrid::ComputePackingGrid(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), sigma(NAN), threshold(NAN), radius(NAN),
    max_bytes(PackingField::DEFAULT_MAX_BYTES), nshell(1), nprofile(64), ybounds_set(0),
    ybound_lo(0.0), ybound_hi(0.0), swimmer_fix(-1), swimmer_groupbit(0), fp(nullptr),
    field(nullptr), evaluated_step(-1)
{
  swimmer_tags[0] = swimmer_tags[1] = 0;
  if (domain->dimension != 2)
    error->all(FLERR,
               "Compute packing/grid is 2d only (dimension {}): the field is phi(x, y) of "
               "disks; a 3d run has no 2d packing field",
               domain->dimension);
  if (!atom->radius_flag)
    error->all(FLERR, "Compute packing/grid needs atom radii (atom_style sphere)");
  if (narg < 5) error->all(FLERR, "Illegal compute packing/grid command: {}", SYNTAX);
  nx = utils::inumeric(FLERR, arg[3], false, lmp);
  ny = utils::inumeric(FLERR, arg[4], false, lmp);
  if (nx < 1) error->all(FLERR, "Compute packing/grid: nx {} must be >= 1", arg[3]);
  if (ny < 1) error->all(FLERR, "Compute packing/grid: ny {} must be >= 1", arg[4]);

  auto value = [&](int i) {
    if (i + 1 >= narg)
      error->all(FLERR, "Compute packing/grid: keyword {} needs a value: {}", arg[i], SYNTAX);
    return arg[i + 1];
  };
  sandswim::StyleArgs args(lmp, "Compute packing/grid");
  int iarg = 5;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    args.once(kw, iarg + 1 < narg ? arg[iarg + 1] : "");
    if (kw == "sigma") {
      sigma = args.finite(kw, value(iarg));
      iarg += 2;
    } else if (kw == "swimmer") {
      swimmer_id = value(iarg);
      iarg += 2;
    } else if (kw == "threshold") {
      threshold = args.finite(kw, value(iarg));
      iarg += 2;
    } else if (kw == "radius") {
      radius = args.finite(kw, value(iarg));
      iarg += 2;
    } else if (kw == "shells") {
      nshell = utils::inumeric(FLERR, value(iarg), false, lmp);
      iarg += 2;
    } else if (kw == "profile") {
      nprofile = utils::inumeric(FLERR, value(iarg), false, lmp);
      iarg += 2;
    } else if (kw == "memory") {
      const double mb = args.finite(kw, value(iarg));
      if (!(mb > 0.0))
        error->all(FLERR, "Compute packing/grid: memory {} must be > 0 (MB)", arg[iarg + 1]);
      max_bytes = mb * 1.0e6;
      iarg += 2;
    } else if (kw == "ybounds") {
      if (iarg + 2 >= narg)
        error->all(FLERR, "Compute packing/grid: keyword ybounds needs two values: {}", SYNTAX);
      ybound_lo = args.finite(kw, arg[iarg + 1]);
      ybound_hi = args.finite(kw, arg[iarg + 2]);
      if (!(ybound_hi > ybound_lo))
        error->all(FLERR, "Compute packing/grid: ybounds {} {} is empty (need lo < hi)",
                   arg[iarg + 1], arg[iarg + 2]);
      ybounds_set = 1;
      iarg += 3;
    } else if (kw == "file") {
      filename = value(iarg);
      iarg += 2;
    } else {
      error->all(FLERR, "Compute packing/grid: unknown keyword {}: {}", kw, SYNTAX);
    }
  }
  if (std::isnan(sigma))
    error->all(FLERR, "Compute packing/grid: missing keyword sigma (the Gaussian's width): {}",
               SYNTAX);
  if (swimmer_id.empty())
    error->all(FLERR,
               "Compute packing/grid: missing keyword swimmer (fix swimmer ID or group "
               "ID of the swimmer's two disks): {}",
               SYNTAX);
  if (std::isnan(threshold))
    error->all(FLERR, "Compute packing/grid: missing keyword threshold (phi below it is void): {}",
               SYNTAX);
  if (std::isnan(radius))
    error->all(FLERR,
               "Compute packing/grid: missing keyword radius (distance from the swimmer's "
               "surface): {}",
               SYNTAX);
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    error->all(FLERR,
               "Compute packing/grid: sigma {} must be > 0 and finite (the Gaussian's width)",
               sigma);
  const std::string why_measure = PackingField::check_measure(threshold, radius, nshell, nprofile);
  if (!why_measure.empty()) error->all(FLERR, "Compute packing/grid: {}", why_measure);
  if (!domain->xperiodic)
    error->all(FLERR, "Compute packing/grid needs a box periodic in x (boundary p ...)");
  if (domain->triclinic) error->all(FLERR, "Compute packing/grid needs an orthogonal box");
  if (ybounds_set && domain->yperiodic)
    error->all(FLERR, "Compute packing/grid: ybounds needs a box with walls in y, not periodic");

  const bool yper = domain->yperiodic;
  const std::string why = PackingField::check(nx, ny, sigma, max_bytes, yper);
  if (!why.empty())
    error->all(FLERR, "Compute packing/grid: {} (memory keyword, MB: the limit per MPI rank)", why);
  try {
    field = new PackingField(nx, ny, sigma, max_bytes, yper);
  } catch (std::exception &e) {
    error->all(FLERR, "Compute packing/grid: {}", e.what());
  }

  scalar_flag = vector_flag = array_flag = 1;
  size_vector = NFIXED + 2 * nshell + nprofile;
  size_array_rows = ny;
  size_array_cols = nx;
  extscalar = extvector = extarray = 0;    // areas and fractions: not divided by atoms
  vector = new double[size_vector];
  for (int k = 0; k < size_vector; k++) vector[k] = 0.0;
  // the global array's rows point into the smoothed field (row j = y cells j)
  array = new double *[ny];
  for (int j = 0; j < ny; j++) array[j] = field->smoothed_data() + static_cast<size_t>(j) * nx;

  if (!filename.empty() && comm->me == 0) {
    fp = fopen(filename.c_str(), "w");
    if (!fp)
      error->one(FLERR, "Compute packing/grid: cannot open file {}: {}", filename,
                 utils::getsyserror());
    fmt::print(fp,
               "# compute {} packing/grid: phi(x, y) of group {}, Gaussian sigma {}; per frame "
               "a '# step ...' line, then ny rows (y from ylo up) of nx values (x from xlo)\n",
               id, group->names[igroup], sigma);
    fflush(fp);
  }
}

/* ---------------------------------------------------------------------- */

ComputePackingGrid::~ComputePackingGrid()
{
  delete[] vector;
  delete[] array;
  delete field;
  if (fp) fclose(fp);
}

/* ---------------------------------------------------------------------- */

void ComputePackingGrid::init()
{
  evaluated_step = -1;
  swimmer_fix = -1;
  const int ifix = modify->find_fix(swimmer_id);
  if (ifix >= 0) {
    if (strcmp(modify->fix[ifix]->style, "swimmer") != 0)
      error->all(FLERR, "Compute packing/grid: swimmer {} is fix {} of style {}, not swimmer",
                 swimmer_id, swimmer_id, modify->fix[ifix]->style);
    swimmer_fix = ifix;
    return;
  }
  const int igrp = group->find(swimmer_id);
  if (igrp < 0)
    error->all(FLERR,
               "Compute packing/grid: swimmer {} is neither a fix swimmer ID nor a group "
               "ID",
               swimmer_id);
  const bigint count = group->count(igrp);
  if (count != 2)
    error->all(FLERR,
               "Compute packing/grid: swimmer group {} holds {} atoms, needs exactly 2 "
               "(the swimmer's disks)",
               swimmer_id, count);
  swimmer_groupbit = group->bitmask[igrp];
  tagint lo = MAXTAGINT, hi = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & swimmer_groupbit) {
      lo = MIN(lo, atom->tag[i]);
      hi = MAX(hi, atom->tag[i]);
    }
  MPI_Allreduce(&lo, &swimmer_tags[0], 1, MPI_LMP_TAGINT, MPI_MIN, world);
  MPI_Allreduce(&hi, &swimmer_tags[1], 1, MPI_LMP_TAGINT, MPI_MAX, world);
}

/* ----------------------------------------------------------------------
   x, y, r of disk 0 (anterior) and disk 1 (posterior) on every rank
------------------------------------------------------------------------- */

void ComputePackingGrid::swimmer_disks(double *d)
{
  if (swimmer_fix >= 0) {
    auto *fs = dynamic_cast<FixSwimmer *>(modify->fix[swimmer_fix]);
    for (int k = 0; k < 2; k++) {
      const auto &ds = fs->disk_state(k);
      d[3 * k] = ds.x[0];
      d[3 * k + 1] = ds.x[1];
      d[3 * k + 2] = ds.radius;
    }
    return;
  }
  double mine[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & swimmer_groupbit)) continue;
    const int k = atom->tag[i] == swimmer_tags[0] ? 0 : 1;
    mine[3 * k] = atom->x[i][0];
    mine[3 * k + 1] = atom->x[i][1];
    mine[3 * k + 2] = atom->radius[i];
  }
  MPI_Allreduce(mine, d, 6, MPI_DOUBLE, MPI_SUM, world);
}

/* ---------------------------------------------------------------------- */

void ComputePackingGrid::evaluate()
{
  if (evaluated_step == update->ntimestep) return;
  evaluated_step = update->ntimestep;

  double ylo = domain->boxlo[1], yhi = domain->boxhi[1];
  if (ybounds_set) {
    if (ybound_lo < domain->boxlo[1] || ybound_hi > domain->boxhi[1])
      error->all(FLERR, "Compute packing/grid: ybounds {} {} do not fit the box's y range {} {}",
                 ybound_lo, ybound_hi, domain->boxlo[1], domain->boxhi[1]);
    ylo = ybound_lo;
    yhi = ybound_hi;
  }
  const std::string why = field->set_box(domain->boxlo[0], domain->boxhi[0], ylo, yhi);
  if (!why.empty())
    error->all(FLERR, "Compute packing/grid: the grid does not fit the box: {}", why);

  // 1. own atoms only
  field->clear();
  double **x = atom->x;
  const double *rad = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) field->deposit(x[i][0], x[i][1], rad[i]);
  // 2. one sum over the ranks
  const int ncell = nx * ny;
  MPI_Allreduce(MPI_IN_PLACE, field->raw(), ncell, MPI_DOUBLE, MPI_SUM, world);
  double outside = field->outside(), outside_all = 0.0;
  MPI_Allreduce(&outside, &outside_all, 1, MPI_DOUBLE, MPI_SUM, world);
  field->add_outside(outside_all - outside);
  // 3. smooth and measure on every rank
  field->smooth();
  double d[6];
  swimmer_disks(d);
  const sandswim::field::Disk disks[2] = {{d[0], d[1], d[2]}, {d[3], d[4], d[5]}};
  const auto m = field->measure(disks, threshold, radius, nshell, nprofile);
  vector[VOID_AREA] = m.void_area;
  vector[REGION_AREA] = m.region_area;
  vector[VOID_FRACTION] = m.region_area > 0.0 ? m.void_area / m.region_area : 0.0;
  vector[DEPOSITED] = field->deposited();
  vector[OUTSIDE] = field->outside();
  vector[PROFILE_START] = m.profile_start;
  vector[PROFILE_STEP] = m.profile_step;
  for (int k = 0; k < 2 * nshell; k++) vector[NFIXED + k] = m.shells[k];
  for (int k = 0; k < nprofile; k++) vector[NFIXED + 2 * nshell + k] = m.profile[k];
  scalar = m.void_area;
  // 4. the file
  if (fp) write_frame();
}

/* ---------------------------------------------------------------------- */

void ComputePackingGrid::write_frame()
{
  std::string text = fmt::format(
      "# step {} time {:.17g} nx {} ny {} xlo {:.17g} xhi {:.17g} ylo {:.17g} yhi {:.17g} sigma "
      "{:.17g} void_area {:.17g}\n",
      update->ntimestep, update->atime + (update->ntimestep - update->atimestep) * update->dt, nx,
      ny, field->xlo(), field->xlo() + nx * field->hx(), field->ylo(),
      field->ylo() + ny * field->hy(), sigma, scalar);
  const double *phi = field->smoothed();
  for (int j = 0; j < ny; j++) {
    for (int i = 0; i < nx; i++) {
      text += fmt::format("{:.9g}", phi[static_cast<size_t>(j) * nx + i]);
      text.push_back(i + 1 < nx ? ' ' : '\n');
    }
  }
  // one write per frame: a torn file ends in a frame with fewer than ny rows
  fwrite(text.data(), 1, text.size(), fp);
  fflush(fp);
}

/* ---------------------------------------------------------------------- */

double ComputePackingGrid::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  evaluate();
  return scalar;
}

void ComputePackingGrid::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
}

void ComputePackingGrid::compute_array()
{
  invoked_array = update->ntimestep;
  evaluate();
}

double ComputePackingGrid::memory_usage()
{
  return field->bytes() + sizeof(double) * size_vector + sizeof(double *) * ny;
}
