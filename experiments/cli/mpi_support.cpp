#include "mpi_support.hpp"

#include <cstdlib>
#include <string>

#include "pickopt/core/errors.hpp"

#ifdef PICKOPT_HAVE_MPI
// Calls go through the PMPI_ names: Ipopt's MUMPS (libmumps_common_seq) carries the sequential MPI stubs of
// libmpiseq, whose MPI_Init / MPI_Comm_rank / MPI_Finalize would otherwise win the symbol lookup and give every
// rank the number 0 (measured: both ranks of mpirun -np 2 reported rank 0 of 2). Only OpenMPI defines PMPI_*.
#include <mpi.h>
#endif

namespace pickopt::cli {
namespace {
// Ranks announced by the launcher (OpenMPI, or PMI-based launchers such as srun), 1 when not under one.
int launcher_size() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) {
      try {
        return static_cast<int>(parse_unsigned(v, {"environment", 0, var}, 1, 1'000'000));
      } catch (const InputError&) {
        return 1;
      }
    }
  return 1;
}
}  // namespace

Mpi::Mpi() {
  const int announced = launcher_size();
  if (announced <= 1) return;
#ifdef PICKOPT_HAVE_MPI
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // worker threads never call MPI
  initialised_ = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  throw InfeasibleError("started by an MPI launcher with " + std::to_string(announced) +
                        " ranks, but this pickopt was built without MPI (install libopenmpi-dev and rebuild): every rank would "
                        "run the whole plan");
#endif
}

Mpi::~Mpi() {
#ifdef PICKOPT_HAVE_MPI
  if (initialised_) PMPI_Finalize();
#endif
}

const Mpi& Mpi::instance() {
  static const Mpi mpi;
  return mpi;
}

void Mpi::barrier() const {
#ifdef PICKOPT_HAVE_MPI
  if (initialised_) PMPI_Barrier(MPI_COMM_WORLD);
#endif
}

void Mpi::abort(int code) const {
#ifdef PICKOPT_HAVE_MPI
  if (initialised_) PMPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace pickopt::cli
