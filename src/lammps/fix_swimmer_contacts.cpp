/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: its contacts with the bed (docs/fix_swimmer.rst).  The fix
   owns the swimmer's pairs (they are excluded from the pair style's
   neighbor lists), finds the grains that can touch each disk (candidate
   lists) and computes the disk-grain contacts, the disk-disk contacts with
   other swimmers and the bond, with their forces, energies and virial
------------------------------------------------------------------------- */

#include "fix_swimmer.h"

#include "contact.h"
#include "swimmer_geometry.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using sandswim::dot3;
using sandswim::MinimumImage;

/* ----------------------------------------------------------------------
   exclude the swimmer's pairs from every pair neighbor list: the fix owns them
------------------------------------------------------------------------- */

void FixSwimmer::add_exclusion()
{
  for (int m = 0; m < neighbor->nex_group; m++)
    if (neighbor->ex1_group[m] == igroup && neighbor->ex2_group[m] == 0) return;
  neighbor->modify_params(fmt::format("exclude group {} all", group->names[igroup]));
  exclusion_added = 1;
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::remove_exclusion()
{
  if (!exclusion_added || !neighbor) return;
  for (int m = 0; m < neighbor->nex_group; m++)
    if (neighbor->ex1_group[m] == igroup && neighbor->ex2_group[m] == 0) {
      neighbor->exclusion_group_group_delete(igroup, 0);
      break;
    }
  exclusion_added = 0;
}

/* ----------------------------------------------------------------------
   1 if LAMMPS bounds every atom's displacement between reneighborings by
   skin/2: it checks every local atom's distance from xhold on every step and
   reneighbors past skin/2.  Not so with every > 1 or delay > 0 (unchecked
   steps), check no, once yes (no check at all) or include (only the include
   group is checked, see Neighbor::check_distance)
------------------------------------------------------------------------- */

int FixSwimmer::displacement_bounded() const
{
  return neighbor->every == 1 && neighbor->delay == 0 && neighbor->dist_check &&
      !neighbor->build_once && neighbor->includegroup == 0;
}

/* ----------------------------------------------------------------------
   candidate grains of each disk: every local finite-size atom of no swimmer
   within R + GROW + APPROACH + r_j.  Until the next reneighboring no atom is
   more than skin/2 from where it was at the last one, xhold (LAMMPS' own
   displacement check, see displacement_bounded()).  A list built at a
   reneighboring (positions = xhold) must allow grain and disk to close in
   by APPROACH = skin; one built in between (a disk has grown; the setup of
   run ... pre no, which does not reneighbor) sees each up to skin/2 from
   xhold already and able to move skin/2 past it on the other side:
   APPROACH = 2 skin.  A grain outside that range cannot reach a disk that
   has not grown by more than GROW = skin; the list is rebuilt on every
   reneighboring (atoms migrate, local indices change) and whenever a disk has
   grown by GROW.  Other neighbor settings give no such bound: then every
   local grain is a candidate on every step.
------------------------------------------------------------------------- */

void FixSwimmer::build_candidates()
{
  const int safe = displacement_bounded();
  const double skin = safe ? neighbor->skin : 0.0;
  const double grow = skin;
  int rebuild = !safe || neighbor->ago == 0 || candidates_step < 0 ||
      atom->nlocal != candidates_nlocal;
  for (int d = 0; d < NDISK; d++)
    if (disk[d].radius > candidate_radius[d] + grow) rebuild = 1;
  if (!rebuild) return;

  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int skip = skipbits;
  const MinimumImage image(domain);
  const double approach = neighbor->ago == 0 ? skin : 2.0 * skin;
  for (int d = 0; d < NDISK; d++) {
    ncandidate[d] = 0;
    candidate_radius[d] = disk[d].radius;
    const double reach = disk[d].radius + grow + approach;
    const double *xd = disk[d].x;
    for (int j = 0; j < nlocal; j++) {
      if (mask[j] & skip) continue;
      const double rj = radius[j];
      if (rj <= 0.0) continue;
      const double cut = reach + rj;
      const double dx = image(0, x[j][0] - xd[0]);
      if (dx >= cut || dx <= -cut) continue;
      const double dy = image(1, x[j][1] - xd[1]);
      if (dy >= cut || dy <= -cut) continue;
      const double dz = image(2, x[j][2] - xd[2]);
      if (dz >= cut || dz <= -cut) continue;
      if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
      if (ncandidate[d] == maxcandidate[d]) {
        maxcandidate[d] += 256;
        memory->grow(candidates[d], maxcandidate[d], "swimmer:candidates");
      }
      candidates[d][ncandidate[d]++] = j;
    }
  }
  candidates_step = update->ntimestep;
  candidates_nlocal = nlocal;
  ncandidate_builds++;
}

/* ----------------------------------------------------------------------
   disk-grain contacts, disk-disk contacts with other swimmers, the bond.
   The virial goes through Fix::v_tally (global and per atom): half of a
   disk-grain contact's to the grain (its rank, now), half to the disk (its
   owner, after the reduction); half of a disk-disk contact's to each disk,
   by its own fix; half of the bond's to each disk's owner.
------------------------------------------------------------------------- */

void FixSwimmer::compute_forces(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int vtally = evflag;    // v_init(): a virial is wanted on this step
  const MinimumImage image(domain);

  // local sums: per disk force on the bed (3), sum fn, energy, count; mass
  // term; with vtally, per disk the disk's half of its contacts' virial (6)
  constexpr int NR = 6, NV = 6;
  constexpr int NBUF = NDISK * NR + 1 + NDISK * NV;
  double buf[NBUF] = {0.0}, all[NBUF];
  double *vdisk_local = buf + NDISK * NR + 1;

  const sandswim::HookeContact law{kn, eta};
  build_candidates();
  for (int d = 0; d < NDISK; d++) {
    const double xd0 = disk[d].x[0], xd1 = disk[d].x[1], xd2 = disk[d].x[2];
    const double rd = disk[d].radius, rdot = disk[d].radius_rate, md = disk[d].mass;
    const double *vd = disk[d].v;
    double fx = 0.0, fy = 0.0, fz = 0.0, fsum = 0.0, esum = 0.0, nsum = 0.0;
    double *vdisk = vdisk_local + NV * d;

    // every local grain that can touch the disk before the next rebuild of the
    // candidates (all local finite-size atoms of no swimmer); bounding box first
    const int ncand = ncandidate[d];
    const int *cand = candidates[d];
    for (int jj = 0; jj < ncand; jj++) {
      const int j = cand[jj];
      const double rj = radius[j];
      const double cut = rd + rj;
      const double dx = image(0, x[j][0] - xd0);
      if (dx >= cut || dx <= -cut) continue;
      const double dy = image(1, x[j][1] - xd1);
      if (dy >= cut || dy <= -cut) continue;
      const double dz = image(2, x[j][2] - xd2);
      if (dz >= cut || dz <= -cut) continue;
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cut * cut) continue;
      if (rsq == 0.0)
        error->one(FLERR, "Fix swimmer: atom {} sits at the centre of disk {}", atom->tag[j],
                   tags[d]);

      // normal from the disk to the grain; the disk surface moves at dR/dt
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double nx = dx * rinv, ny = dy * rinv, nz = dz * rinv;
      const double delta = cut - r;
      const double vn =
          rdot + (vd[0] - v[j][0]) * nx + (vd[1] - v[j][1]) * ny + (vd[2] - v[j][2]) * nz;
      const double fn = law.force(delta, vn, sandswim::effective_mass(md, rmass[j]));
      f[j][0] += fn * nx;
      f[j][1] += fn * ny;
      f[j][2] += fn * nz;
      fx += fn * nx;
      fy += fn * ny;
      fz += fn * nz;
      fsum += fn;
      esum += law.energy(delta);
      nsum += 1.0;
      if (vtally) {
        const double fr = 0.5 * fn * r;
        double vhalf[NV] = {fr * nx * nx, fr * ny * ny, fr * nz * nz,
                            fr * nx * ny, fr * nx * nz, fr * ny * nz};
        v_tally(j, vhalf);
        for (int m = 0; m < NV; m++) vdisk[m] += vhalf[m];
      }
    }
    buf[NR * d + 0] = fx;
    buf[NR * d + 1] = fy;
    buf[NR * d + 2] = fz;
    buf[NR * d + 3] = fsum;
    buf[NR * d + 4] = esum;
    buf[NR * d + 5] = nsum;
  }
  buf[NDISK * NR] = mass_change_step;
  MPI_Allreduce(buf, all, vtally ? NBUF : NDISK * NR + 1, MPI_DOUBLE, MPI_SUM, world);

  energy_contact = 0.0;
  double count = 0.0;
  for (int d = 0; d < NDISK; d++) {
    for (int k = 0; k < 3; k++) fdisk[d][k] = all[NR * d + k];
    fnsum[d] = all[NR * d + 3];
    energy_contact += all[NR * d + 4];
    count += all[NR * d + 5];
  }
  mass_change_step = all[NDISK * NR];
  double *vdisk_all = all + NDISK * NR + 1;

  // disk-disk contacts with other swimmers: computed alike on every rank, from
  // the shared states; each fix applies the force to its own disks only
  for (int o = 0; o < nother; o++) {
    const double okn = other_law_mine[o] ? kn : other[o]->contact_kn();
    const double oeta = other_law_mine[o] ? eta : other[o]->contact_eta();
    const sandswim::HookeContact olaw{okn, oeta};
    for (int d = 0; d < NDISK; d++)
      for (int e = 0; e < NDISK; e++) {
        const DiskState &de = other[o]->disk_state(e);
        double del[3] = {de.x[0] - disk[d].x[0], de.x[1] - disk[d].x[1], de.x[2] - disk[d].x[2]};
        image.apply(del);
        const double cut = disk[d].radius + de.radius;
        const double rsq = dot3(del, del);
        if (rsq >= cut * cut || rsq == 0.0) continue;
        const double r = sqrt(rsq);
        double n[3] = {del[0] / r, del[1] / r, del[2] / r};
        const double delta = cut - r;
        const double vn = disk[d].radius_rate + de.radius_rate + (disk[d].v[0] - de.v[0]) * n[0] +
            (disk[d].v[1] - de.v[1]) * n[1] + (disk[d].v[2] - de.v[2]) * n[2];
        const double fn = olaw.force(delta, vn, sandswim::effective_mass(disk[d].mass, de.mass));
        for (int k = 0; k < 3; k++) fdisk[d][k] += fn * n[k];
        fnsum[d] += fn;
        energy_contact += 0.5 * olaw.energy(delta);
        count += 1.0;
        if (vtally) {
          const double fr = 0.5 * fn * r;
          double *vd = vdisk_all + NV * d;
          vd[0] += fr * n[0] * n[0];
          vd[1] += fr * n[1] * n[1];
          vd[2] += fr * n[2] * n[2];
          vd[3] += fr * n[0] * n[1];
          vd[4] += fr * n[0] * n[2];
          vd[5] += fr * n[1] * n[2];
        }
      }
  }
  ncontact = static_cast<int>(count);

  // the bond: central linear spring of natural length L0(t), along the
  // unwrapped disk positions (each disk's step is small: minimum image)
  for (int d = 0; d < NDISK; d++) {
    for (int k = 0; k < 3; k++) dxstep[d][k] = disk[d].x[k] - xprev[d][k];
    image.apply(dxstep[d]);
  }
  double del[3];
  for (int k = 0; k < 3; k++)
    del[k] = (xunwrap[0][k] + dxstep[0][k]) - (xunwrap[1][k] + dxstep[1][k]);
  length = sqrt(dot3(del, del));
  if (!(length > 0.0))
    error->all(FLERR, "Fix swimmer: disks {} and {} are at the same position", tags[0], tags[1]);
  tension = bond_k * (length - l0_now);
  energy_bond = 0.5 * bond_k * (length - l0_now) * (length - l0_now);
  double fbond[3];
  for (int k = 0; k < 3; k++) fbond[k] = -tension * del[k] / length;    // on the anterior
  double vbond[NV] = {del[0] * fbond[0], del[1] * fbond[1], del[2] * fbond[2],
                      del[0] * fbond[1], del[0] * fbond[2], del[1] * fbond[2]};

  // the owners apply reactions and the bond, and tally their disk's virial
  for (int d = 0; d < NDISK; d++) {
    int i = ilocal[d];
    if (i < 0) continue;
    const double sign = d == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; k++) f[i][k] += -fdisk[d][k] + sign * fbond[k];
    if (vtally) {
      v_tally(i, vdisk_all + NV * d);
      v_tally(1, &i, 2.0, vbond);
    }
  }
}
