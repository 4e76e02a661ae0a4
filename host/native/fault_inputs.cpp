// fault_inputs.cpp — the [source] faults of a case on its grids (fault_inputs.hpp).
#include "fault_inputs.hpp"

#include <fmt/format.h>

#include "../core/output_files.hpp"
#include "../core/start_up.hpp"
#include "cf_inputs.hpp"
#include "cf_outputs.hpp"

namespace scarp::native {

void check_fault_positions(const Case& c, const std::vector<const Grid*>& grids) {
  const bool spherical = grids.front()->spherical;  // every grid has the root's coordinates (nesting checks)
  for (size_t k = 0; k < c.faults.size(); ++k) {
    const Subfault& f = c.faults[k];
    if (c.fault_in_degrees[k] != spherical)
      throw CaseError(fmt::format("{}: the position is given as {}, but the grids are {}: give {}", f.where,
                                  spherical ? "x_m, y_m" : "longitude_deg, latitude_deg",
                                  spherical ? "spherical" : "Cartesian",
                                  spherical ? "longitude_deg, latitude_deg" : "x_m, y_m"));
    // A fault partly over a grid is allowed: the grid gets its part of the deformation.
    const auto outline = subfault_outline(f, spherical);
    bool meets = false;
    for (const Grid* g : grids) meets = meets || outline_meets_grid(outline, *g);
    if (!meets)
      throw CaseError(fmt::format("{}: the fault's surface projection ({:.6g}, {:.6g}) .. ({:.6g}, {:.6g}) is outside "
                                  "every grid (the root spans {:.6g} .. {:.6g}, {:.6g} .. {:.6g})",
                                  f.where, outline[0][0], outline[0][1], outline[3][0], outline[3][1],
                                  grids.front()->x.front(), grids.front()->x.back(), grids.front()->y.front(),
                                  grids.front()->y.back()));
  }
}

GridSource source_on_grid(const Case& c, const Grid& grid, const DepthReader& read_depth) {
  GridSource s;
  s.lattice.xs = grid.x;
  s.lattice.ys = grid.y;
  // The deformation is applied as an initial field on the grid's own lattice (interpolated exactly): its held nodes
  // read these nodes of it (theirs and, at a cut, one more to the west and south: the interpolation's brackets).
  const NodeRect out = source_box(s.lattice, grid);
  // The depths the source reads: the grid's own in one process (held whole); else the rank reads the box it needs.
  Grid box;
  const Grid* depth = &grid;
  auto hold = [&](const NodeRect& need) {
    if (!grid.block) return;  // every rank of an MPI run reads (the same number of collective reads on each)
    box = read_depth(need);
    depth = &box;
  };
  if (c.source.kajiura_filter) hold(out);  // the filter's reach of each node of out follows from its depth
  if (const NodeRect need = source_depth_box(*depth, out, c.source); need.size() > 0) hold(need);
  s.deformation = deform_grid(*depth, c.faults, c.source, out);
  if (c.source.kajiura_filter) {
    const GridDeformation& d = s.deformation;
    s.surface_extra.resize(out.size());
    for (size_t k = 0; k < out.size(); ++k) s.surface_extra[k] = d.surface_uplift[k] - d.bottom_uplift[k];
  }
  BottomMotion motion = bottom_motion(*depth, c.faults, c.source, grid.held());
  if (!motion.empty()) s.motion = std::make_shared<BottomMotion>(std::move(motion));
  return s;
}

InitialFields source_initial_fields(const InitialFields& base, const GridSource& source) {
  InitialFields f = base;
  f.eta = {&source.lattice, &source.deformation.bottom_uplift, &source.deformation.rect};
  f.bottom_deformation = true;
  if (!source.surface_extra.empty())
    f.surface_after_bottom = {&source.lattice, &source.surface_extra, &source.deformation.rect};
  return f;
}

std::vector<std::string> deform_case(const std::string& case_path, const std::string& out_dir) {
  Case c = read_case(case_path);
  if (c.faults.empty()) throw CaseError(c.path + ": the case has no [source] faults: there is nothing to deform");
  std::vector<Grid> grids;
  for (const GridSpec& spec : c.grids) {
    GridReport report;
    grids.push_back(read_grid_file(spec, c, report));
  }
  std::vector<const Grid*> pointers;
  for (const Grid& g : grids) pointers.push_back(&g);
  check_fault_positions(c, pointers);
  for (Subfault& f : c.faults) f.rupture_time_s = f.rise_time_s = 0;  // the final deformation
  const CfContext cf = cf_context(c, "deform");
  OutputFiles files(out_dir);  // under temporary names until all are written: a failure leaves nothing
  for (size_t n = 0; n < grids.size(); ++n) {
    const GridDeformation d = deform_grid(grids[n], c.faults, c.source);
    write_deformation_file(files.add(c.grids[n].name + "_deformation.nc"), grids[n], d, cf);
  }
  files.commit();
  return files.final_paths();
}

}  // namespace scarp::native
