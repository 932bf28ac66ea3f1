// MpiSession: this process as one rank of an MPI job (OpenMPI's mpirun, or Slurm's srun with
// PMIx/PMI2), or nothing when dssdem was started without a launcher. MPI is initialised only by
// the study verbs (sweep, calibrate) and only under a launcher, so a plain `dssdem` never needs
// one; the `dssdem run` children of a rank never initialise it.
#pragma once

#include <memory>
#include <optional>
#include <string>

namespace study {

// A message between ranks: a tag and a text (JSON).
struct MpiMessage {
  int source = 0;
  int tag = 0;
  std::string text;
};

class MpiSession {
 public:
  // A session when this process was started by an MPI launcher, nullptr otherwise. Throws
  // io::InputError when a launcher started it but it cannot take part (built without MPI, or
  // `srun` without an MPI plugin), since each copy would then run the whole study alone.
  static std::unique_ptr<MpiSession> start_if_launched();

  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  int ranks_on_this_node() const { return local_size_; }
  std::string node_name() const { return node_; }

  void send(int dest, int tag, const std::string& text);
  std::optional<MpiMessage> poll();  // a waiting message from any rank, without blocking
  MpiMessage receive();              // the next message from any rank, blocking

 private:
  MpiSession() = default;
  int rank_ = 0, size_ = 1, local_size_ = 1;
  std::string node_;
};

// True when the environment says an MPI launcher started this process (OpenMPI, PMIx, PMI).
bool launched_by_mpi();

// Whether this build of dssdem can take part in an MPI job.
bool built_with_mpi();

}  // namespace study
