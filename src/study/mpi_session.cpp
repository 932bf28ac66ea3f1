#include "study/mpi_session.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "io/input_error.hpp"

#ifdef DSSDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace study {

namespace {

bool env_set(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

// Slurm's srun started several tasks, with no MPI plugin to join them into one job.
bool srun_without_mpi() {
  const char* n = std::getenv("SLURM_NTASKS");
  return n && std::atoi(n) > 1 && env_set("SLURM_PROCID") && !launched_by_mpi();
}

}  // namespace

bool launched_by_mpi() {
  // OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE; PMIx servers (OpenMPI 4/5, srun --mpi=pmix) set
  // PMIX_RANK; PMI-1/2 launchers (srun --mpi=pmi2, MPICH's hydra) set PMI_RANK.
  return env_set("OMPI_COMM_WORLD_SIZE") || env_set("PMIX_RANK") || env_set("PMI_RANK");
}

#ifdef DSSDEM_HAVE_MPI

bool built_with_mpi() {
  return true;
}

std::unique_ptr<MpiSession> MpiSession::start_if_launched() {
  if (srun_without_mpi()) {
    throw io::InputError(
        "srun started several copies of dssdem without an MPI plugin, so each would run the whole "
        "study alone; expected `srun --mpi=pmix` (or pmi2), see docs/CALIBRATION.md");
  }
  if (!launched_by_mpi()) return nullptr;
  std::unique_ptr<MpiSession> s(new MpiSession());
  MPI_Init(nullptr, nullptr);
  // Errors come back as codes (and are turned into exceptions) rather than aborting the job.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &s->rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &s->size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, s->rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &s->local_size_);
  MPI_Comm_free(&node);
  char name[MPI_MAX_PROCESSOR_NAME];
  int len = 0;
  MPI_Get_processor_name(name, &len);
  s->node_.assign(name, static_cast<std::size_t>(len));
  return s;
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

void MpiSession::send(int dest, int tag, const std::string& text) {
  const int rc =
      MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(fmt::format("MPI: sending to rank {} failed", dest));
}

namespace {
MpiMessage receive_matched(const MPI_Status& st) {
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  MpiMessage m;
  m.source = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  m.text.resize(static_cast<std::size_t>(count));
  const int rc = MPI_Recv(m.text.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                          MPI_STATUS_IGNORE);
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(fmt::format("MPI: receiving from rank {} failed", m.source));
  return m;
}
}  // namespace

std::optional<MpiMessage> MpiSession::poll() {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return std::nullopt;
  return receive_matched(st);
}

MpiMessage MpiSession::receive() {
  MPI_Status st;
  MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  return receive_matched(st);
}

#else  // built without MPI

bool built_with_mpi() {
  return false;
}

std::unique_ptr<MpiSession> MpiSession::start_if_launched() {
  if (launched_by_mpi() || srun_without_mpi()) {
    throw io::InputError(
        "an MPI launcher (mpirun or srun) started this dssdem, but it was built without MPI; "
        "expected a build with Debian's libopenmpi-dev (tools/bootstrap installs it), or run "
        "without mpirun to run locally");
  }
  return nullptr;
}

MpiSession::~MpiSession() = default;
void MpiSession::send(int, int, const std::string&) {}
std::optional<MpiMessage> MpiSession::poll() {
  return std::nullopt;
}
MpiMessage MpiSession::receive() {
  return {};
}

#endif

}  // namespace study
