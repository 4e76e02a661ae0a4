// fault_source.hpp — an earthquake source given by its faults: the sea-floor deformation of rectangular subfaults
// (Okada 1985, okada.hpp) summed on the nodes of a grid, with optional Tanioka & Satake's (1996) horizontal-
// displacement term and Kajiura's (1963) filter, and the kinematic part of a rupture (subfaults that move over
// their rise time during the run). docs/case-file.md, [source], states the conventions.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "grid.hpp"

namespace scarp {

// Metres per degree of latitude in the fault's local frame: GeoClaw's LAT2METER = Rearth * DEG2RAD with Rearth =
// 6367.5 km (clawpack/geoclaw data.py), the same double (111133.84012073893).
constexpr double kFaultMetresPerDegree = 6367.5e3 * (3.14159265358979323846 / 180.0);

// Where (x, y, depth) of a subfault is given: GeoClaw's coordinate_specification "centroid", "top center",
// "bottom center" (the centre of the fault plane, of its top edge, of its bottom edge).
enum class FaultReference { centroid, top_center, bottom_center };

// One rectangular subfault, as read from the case (units of the case keys converted to m and s).
struct Subfault {
  std::string where;            // for messages: "case.toml:12: 'source.fault[2]'" or "faults.csv:7"
  double strike_deg = 0;        // clockwise from north (y), the fault dipping to the right of it
  double dip_deg = 0;           // (0, 90]
  double rake_deg = 0;          // direction of the hanging wall's slip, anticlockwise from strike (90: thrust)
  double slip_m = 0;
  double length_m = 0, width_m = 0;  // along strike, along dip (> 0)
  double depth_m = 0;           // depth of the reference point (>= 0; the top edge must not be above the surface)
  FaultReference reference = FaultReference::centroid;
  double x = 0, y = 0;          // the reference point: degrees east and north on spherical grids, else m
  double rupture_time_s = 0;    // when it starts to slip, s of model time
  double rise_time_s = 0;       // how long it slips (0: at once); the slip grows linearly over it
  bool kinematic() const { return rupture_time_s > 0 || rise_time_s > 0; }
};

// What is wrong with a subfault's values (a phrase naming the key), "" if nothing.
std::string subfault_problem(const Subfault& f);

// The options of [source].
struct SourceOptions {
  double poisson_ratio = 0.25;           // of the half-space (0.25: lambda = mu)
  bool horizontal_displacement = false;  // add ux dd/dx + uy dd/dy (Tanioka & Satake 1996) to the uplift
  bool kajiura_filter = false;           // the sea surface is Kajiura's filter of the uplift
};

// The surface projection of a subfault's plane, in grid coordinates: the ends of its bottom edge, then of its top
// edge (for the "outside every grid" check; a vertical fault's four points lie on one segment).
std::array<std::array<double, 2>, 4> subfault_outline(const Subfault& f, bool spherical);

// Whether the convex outline (four points, possibly on one segment) meets the grid's rectangle of nodes.
bool outline_meets_grid(const std::array<std::array<double, 2>, 4>& outline, const Grid& grid);

// The deformation of a set of subfaults on the nodes of a rectangle of a grid (`rect`: the whole grid, or the part an
// MPI rank's block needs), each array rect.size() values, x fastest, m.
struct GridDeformation {
  NodeRect rect;                        // whole-grid indices of the nodes below
  std::vector<double> uz;               // Okada's vertical displacement, up
  std::vector<double> ux, uy;           // horizontal displacement, along x (east) and y (north)
  std::vector<double> horizontal_term;  // ux dd/dx + uy dd/dy with d the depth (0 unless asked for)
  std::vector<double> bottom_uplift;    // uz + horizontal_term: what moves the sea floor
  std::vector<double> surface_uplift;   // the sea surface's initial displacement (Kajiura-filtered if asked for)
};

// Tanioka and Satake's (1996) uplift of a sloping sea floor moved sideways by (ux, uy) (east/north, m, of the nodes
// of `rect`), at the nodes of rect: ux dH/dx + uy dH/dy with H the grid's depth (positive down), by centred
// differences (one-sided at the grid's edges), so the grid must hold rect and its neighbours. The floor at a fixed
// point is then the floor that was at (x - ux, y - uy): moved down a slope that deepens seaward, it is replaced by
// shallower floor, an uplift.
std::vector<double> slope_uplift(const Grid& g, const NodeRect& rect, const std::vector<double>& ux,
                                 const std::vector<double>& uy);

// The nodes of the grid whose depth the deformation of the nodes of `rect` reads (source_depth_box), an empty
// rectangle if none: with Kajiura's filter, every node within its reach of a wet node of rect (kKajiuraReach depths
// of that node, so the grid must hold rect's depths), and with the horizontal term, one node more on each side (the
// slope's neighbours). Okada's displacement itself needs only the coordinates.
NodeRect source_depth_box(const Grid& grid, const NodeRect& rect, const SourceOptions& options);

// Sums the subfaults at the nodes of `rect` of the grid (its depth before walls: the slope of the horizontal term
// and Kajiura's filter, which must be held over source_depth_box(grid, rect)) and forms the uplifts. The values are
// those of the whole grid's computation at the same nodes, whatever rect is: each node's sum and filter run over the
// same nodes in the same order. The uplifts are rounded to float32, as every deformation scarp reads from a file is
// (docs/scheme.md §1.1), so that a deformation written by `scarp deform` and given back as a bottom_deformation file
// computes the same numbers.
GridDeformation deform_grid(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options,
                            const NodeRect& rect);
// The same over the grid's held nodes (the whole grid when it is held whole).
GridDeformation deform_grid(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options);

// The kinematic part of a source on one grid: per distinct (rupture time, rise time) the final bottom uplift of
// its subfaults. The bottom rises by fraction(t) of it, the water column moving with it (the surface rises as
// much), as the run goes.
class BottomMotion {
 public:
  void add(double rupture_time_s, double rise_time_s, std::vector<double> uplift_m);
  bool empty() const { return groups_.empty(); }
  // Moves the bottom of `s` (dep, m, of the nodes the motion was made for) from its position at time t0 to that at
  // t1 (s); false if nothing moved.
  bool move(double t0_s, double t1_s, State& s) const;

 private:
  struct Group {
    double rupture_time_s = 0, rise_time_s = 0;
    std::vector<double> uplift_m;
  };
  static double fraction(const Group& g, double t_s);  // of the final slip reached at time t, 0..1
  std::vector<Group> groups_;
};

// The kinematic subfaults of `faults` at the nodes of `rect` of a grid (an MPI rank's held nodes), grouped by their
// timing (horizontal term included if asked: the grid holds rect's neighbours' depths).
BottomMotion bottom_motion(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options,
                           const NodeRect& rect);

}  // namespace scarp
