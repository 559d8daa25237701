/* ----------------------------------------------------------------------
   sandswim - build/lmp_sandswim, a drop-in for lmp with the sandswim
   styles registered.  Same command line as lmp (parsed by LAMMPS itself),
   works under mpirun.  Follows LAMMPS' own src/main.cpp.
------------------------------------------------------------------------- */

#include "input.h"
#include "lammps.h"
#include "sandswim.h"

#include <cstdlib>
#include <mpi.h>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);

  auto lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  sandswim::register_styles(lammps);
  lammps->input->file();
  delete lammps;

  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return EXIT_SUCCESS;
}
