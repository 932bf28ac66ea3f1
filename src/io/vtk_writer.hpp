// VTK XML snapshots for ParaView: the balls, the ball-ball contact network and the walls of one
// Simulation as three PolyData files (.vtp, binary appended raw data, UInt64 headers), and the
// .pvd collection that lists them over time. docs/REPORT.md shows how to open them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dem/simulation.hpp"
#include "io/snapshot_slab.hpp"

namespace io {

// Scalars written as FieldData (one tuple each) into every part of a snapshot, e.g. the shear
// strain {"gamma_pct", 4.0}. TIME (s) and step are always written.
using SnapshotFields = std::vector<std::pair<std::string, double>>;

// Writes `<vtk_dir>/<stem>_balls.vtp`, `<stem>_contacts.vtp` and `<stem>_walls.vtp`; `vtk_dir`
// must exist. Balls come in tag (creation) order, so a ball keeps its point index in every
// snapshot of a run; with a slab (io/snapshot_slab.hpp) only the balls in it, in tag order, and
// the contacts between two of them (a ball's point index then changes as balls cross the slab's
// faces: `id` names it). Contacts are read with dem::for_each_ball_contact, so they reflect the
// last force pass (call after at least one step). Throws std::runtime_error when a file cannot
// be written.
//
// balls:    points = centres (m); point data id (Int64), radius_m, velocity_m_s (3), force_N (3),
//           coordination (Int32, ball-ball contacts, counted over every ball, also outside a
//           slab), wall_contacts (Int32); one vertex per ball.
// contacts: points = the ball centres (same order as balls), point data id; one line per touching
//           pair from the owner ball to its partner; cell data normal_force_N (scalar, >= 0,
//           compression), shear_force_N (3, the elastic shear force on the line's first ball),
//           normal (3, unit, first ball -> second), overlap_m.
// walls:    planes as quads and the cylinder as a triangulated band, sized to the balls' bounding
//           box (planes: the box's footprint plus one ball diameter each side; cylinder: the box's
//           extent along the axis); cell data wall_index (Int32, order of sim.walls()),
//           wall_force_N (3, force the balls exert on the wall), wall_contacts (Int32).
void write_vtk_snapshot(const dem::Simulation& sim, const std::string& vtk_dir,
                        const std::string& stem, const SnapshotFields& fields = {},
                        const SnapshotSlab& slab = {});

// A ParaView .pvd collection: one DataSet entry per (time, part, file). write() rewrites the whole
// file, so calling it after every add() keeps a valid series on disk even if the run stops.
class PvdSeries {
 public:
  explicit PvdSeries(std::string pvd_path);

  // `relative_file` is relative to the .pvd's folder; `part` numbers the blocks of one time.
  void add(double time_s, const std::string& relative_file, int part);
  // The three parts write_vtk_snapshot made for `stem` (balls 0, contacts 1, walls 2), taking
  // the .vtp files to sit beside the .pvd.
  void add_snapshot(double time_s, const std::string& stem);
  void write() const;
  // Reads back the entries of the .pvd at path() that an earlier write() left, so that a resumed
  // run extends its series instead of starting it again; returns how many (0: no file).
  std::size_t load_existing();
  // Drops the entries after the first n (a resumed run writes those snapshots again).
  void keep_first(std::size_t n) {
    if (entries_.size() > n) entries_.resize(n);
  }

  const std::string& path() const { return path_; }
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    double time_s;
    int part;
    std::string file;
  };
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace io
