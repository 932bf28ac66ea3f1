// Checkpoints of a DSS run (`dssdem run` writes them, `dssdem resume` continues from the newest
// valid one). A checkpoint holds the whole state: the case, the engine (balls in their current
// order with every per-ball array, materials, walls and their motion and loads, the neighbour
// list with its contact history and rebuild counters, the clock), the run's position and record
// (run_state.hpp), and what the results folder had written (history.csv's length, the VTK
// series). There is no random state to keep: the only random numbers are drawn while placing
// the balls, before the first checkpoint, or (pluviation) for each batch from the seed and the
// batch's number.
//
// File: DIR/checkpoint/step-<step>.ckpt = a header (magic, format version, byte order and sizes,
// payload length, CRC-32 of the payload) and the payload. It is written to a temporary file,
// flushed to the disk and renamed over, so that a crash leaves either the old or the new file
// whole; a damaged file fails its checksum and the next newest is taken.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "dss/case_spec.hpp"
#include "dss/run_state.hpp"

namespace results {

// Bumped whenever the payload's layout changes; a reader refuses other versions. 3: the
// samples' and the consolidation's principal stress and fabric angles; 4: a given specimen's
// balls (a run from [specimen] balls_file); 5: the law details; 6: the contact model, the
// Hertzian constants and rolling resistance of the materials, walls and case, the rolling
// histories, and the specimen's grading ([specimen] gradation_file, d50_mm,
// uniformity_coefficient); 7: the snapshot slab ([output] snapshot_slab_mm); 8: the generation's
// method, drop height, deposition rate and gravity ([generation] method = "pluviation").
inline constexpr std::uint32_t kCheckpointFormat = 8;
// Checkpoints kept in DIR/checkpoint (the newest ones): one spare if the newest is damaged.
inline constexpr int kKeptCheckpoints = 2;

// What the results folder had written when the checkpoint was taken.
struct ResultsState {
  std::uint64_t history_bytes = 0;       // history.csv's length: rows after it are cut on resume
  std::uint64_t vtk_series_entries = 0;  // entries of vtk/snapshots.pvd
  double wall_seconds = 0.0;             // run time spent up to the checkpoint, all sessions
  std::uint32_t sessions = 1;            // the run and its resumes so far
};

struct Checkpoint {
  dss::CaseSpec spec;
  dss::RunState run;
  std::unique_ptr<dem::Simulation> sim;
  ResultsState results;
};

// Payload <-> state (checkpoint_codec.cpp). decode throws io::CorruptData (binary_io.hpp).
std::vector<char> encode_checkpoint(const dss::CaseSpec& spec, const dss::RunState& run,
                                    const dem::Simulation& sim, const ResultsState& results);
Checkpoint decode_checkpoint(const std::vector<char>& payload);

// Files (checkpoint_store.cpp). write_checkpoint returns the file's path; it throws
// io::OutputError (output_dir.hpp) when the file cannot be written.
std::string checkpoint_dir(const std::string& run_dir);
// DIR holds at least one checkpoint file (of any version; reading it is another matter).
bool has_checkpoint(const std::string& run_dir);
std::string write_checkpoint(const std::string& run_dir, std::int64_t step,
                             const std::vector<char>& payload);
// The newest checkpoint of DIR that reads back whole; the files passed over (damaged,
// truncated, another format) are named in `skipped`, with the reason. Throws io::InputError when
// there is none.
Checkpoint read_newest_checkpoint(const std::string& run_dir, std::string& path,
                                  std::vector<std::string>& skipped);
// Framing alone, for tests and for read_newest_checkpoint: the payload of one file (throws
// io::CorruptData naming what is wrong).
std::vector<char> read_checkpoint_payload(const std::string& file);
void remove_checkpoints(const std::string& run_dir);

}  // namespace results
