// boundary_input.hpp — the boundary input of a grid (docs/scheme.md §5): the four side files (west, east, south,
// north; components u east, v north, eta), or the records a parent grid feeds in the same run, and their time stepping.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "../../backends/error.hpp"
#include "grid.hpp"

namespace scarp {

// How a boundary file's dimensions and variables are found (docs/scheme.md §5.1).
enum class BoundaryLayout {
  by_position,  // Cliffs': dimensions 1, 2, 3 are pnt, uvq, tim; variables 1, 2 are vals(tim, uvq, pnt) and time(tim)
  by_name,      // scarp run: the variable `vals` (or the only 3-D one) and `time`, its dimensions told apart by name
};

// A problem with one side's file (`side`: 0 west, 1 east, 2 south, 3 north), so that a caller can name its key.
struct BoundarySideError : Error {
  BoundarySideError(int side_index, const std::string& message) : Error(message), side(side_index) {}
  int side;
};

// One side's boundary series: vals(tim, uvq, pnt) with components (u east, v north, eta).
struct BoundarySide {
  std::string path;
  int points = 0;
  std::vector<double> vals;  // [record][component][point]
  std::vector<double> time;  // record times, s
  double at(int rec, int comp, int pnt) const {
    return vals[(static_cast<size_t>(rec) * 3 + comp) * points + pnt];
  }
};

// The boundary input of one grid and its time stepping (§5.2, §5.3).
class BoundaryInput {
 public:
  // Reads base_<stem>_{west,east,south,north}.nc for the active sweeps and finds the start record with the
  // still-sea threshold (m). Throws Error on a missing file, a layout mismatch or a signal below threshold.
  BoundaryInput(const std::string& base, const std::string& stem, const Grid& grid, double still_sea_threshold_m);
  // The same from the files named one by one, in the order west, east, south, north: west/east are read if
  // the grid has an x-sweep, south/north if it has a y-sweep (the others are not looked at). An empty name is a
  // side without input (still water outside: an open or wall side of `scarp run`); at least one side needs a
  // file. `label` names the set in the below-threshold error. A problem with one side's file throws
  // BoundarySideError.
  BoundaryInput(const std::array<std::string, 4>& side_files, const Grid& grid, double still_sea_threshold_m,
                const std::string& label, BoundaryLayout layout = BoundaryLayout::by_position);

  // In-memory input fed record by record: a nested grid's boundary from its parent in the same run
  // (docs/scheme.md §15). The start record is found as the records arrive; records older than needed are dropped.
  BoundaryInput(const Grid& grid, double still_sea_threshold_m);
  // Appends the record of time t (after every record so far); sides as ChildFeed::sides gives them:
  // west/east [j*3 + c] for every row j, south/north [i*3 + c] for every column i; c = (u east, v north, eta).
  void append(double t, const std::vector<double>& west, const std::vector<double>& east,
              const std::vector<double>& south, const std::vector<double>& north);
  // In-memory input: the start record has been found and a later record exists, so the grid can start.
  bool started() const { return found_start_ && records_ > start_record_ + 1; }
  // The records reach past time t: a step to t can be interpolated in time (some record has T > t).
  bool covers(double t) const { return records_ > 0 && time_.back() > t; }

  double start_time() const { return start_time_; }
  int start_record() const { return start_record_; }  // 0-based
  int records() const { return records_; }
  bool active() const { return active_; }
  const std::vector<std::string>& files() const { return files_; }

  // Where the time stepping is and, for an in-memory input, the records it keeps: what a checkpoint holds of the
  // input (host/native/checkpoint.cpp), restored into an input made again from the same files or grid.
  struct Progress {
    int records = 0, start_record = 0, irec = 0;  // as records(), start_record() and the current upper record
    bool active = true;
    bool found_start = false;                     // in-memory input: a record reached the threshold
    double start_time = 0;                        // s
    std::vector<double> time;                     // in-memory input: the times of the records kept, s
    std::array<std::vector<double>, 4> vals;      // in-memory input: each side's records kept (west, east, south,
                                                  // north), [rec][c][p]; empty for a side not forced
  };
  Progress progress() const;
  // Throws Error if p is not a progress of this input (another record count, or other sides).
  void restore(const Progress& p);

  // Advances the forcing to time t (§5.3 step 1). Returns true if the input ended in this call.
  bool advance(double t);
  // Fills the forcing of the x-sweep (west, east: per row j, 3 values) and the y-sweep (south, north: per
  // column i) at time t, interpolated in time; zeros once the input is inactive.
  void fill(double t, std::vector<double>& west, std::vector<double>& east, std::vector<double>& south,
            std::vector<double>& north) const;

 private:
  std::optional<BoundarySide> west_, east_, south_, north_;
  std::vector<double> time_;
  std::vector<std::string> files_;
  int records_ = 0;
  int start_record_ = 0;
  int irec_ = 0;  // 0-based current upper record
  bool active_ = true;
  double start_time_ = 0;      // time of the start record, s
  double still_sea_threshold_m_ = 0;            // still-sea threshold of the start record, m (in-memory input)
  bool streaming_ = false;     // in-memory input
  bool found_start_ = false;   // in-memory input: a record reached the threshold
  double max_abs_eta(int rec) const;  // over all active sides
  void drop_records_before(int rec);  // in-memory input: forget records that no step needs any more
};

}  // namespace scarp
