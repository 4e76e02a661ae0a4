// cliffs_tan.hpp — tan() of the latitudes as the original Cliffs program evaluates it.
//
// Cliffs computes zeta(j) = (0.125/R)·tan((π/180)·y(j)) in a loop that gfortran -O3 vectorises: glibc's
// Fortran header declares tan a SIMD function, so the pairs of rows (1,2), (3,4), ... go through libmvec's
// two-lane tan (_ZGVbN2v_tan) and the last row of an odd count through the scalar tan. The two differ in the
// last bit for about a quarter of the latitudes, enough to change the curvature term and, after thousands of
// steps, the water level (BP9's Monai grid MB06m: first at step 3309). docs/scheme.md, "Quirks", has the
// evidence. Where libmvec is not available (not x86-64 glibc) the scalar tan is used for every row and the
// results can differ from Cliffs' in the last bits on geographic grids (`scarp info` says which is built in).
#pragma once

#include <vector>

namespace scarp {

// tan(x[k]) for every k, lane for lane as the vectorised Fortran loop computes it.
std::vector<double> cliffs_loop_tan(const std::vector<double>& x);

// true if the vector tan of the original is built in (else the scalar fallback above).
bool cliffs_vector_tan_available();

}  // namespace scarp
