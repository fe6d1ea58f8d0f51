// Volume fit of a multi-sphere clump by insertion and refit: spheres are added in stages of doubling count
// (first, 2 first, 4 first, ..., count), each new sphere at the centre of the largest ball that fits in the part of
// the shape not yet covered (Euclidean distance transform of "outside the shape or covered"), and after each
// stage all centres and radii are moved to minimise the symmetric-difference volume between union and shape.
// The indicator of the union is smoothed so that this volume is differentiable (soft union of logistic balls):
//   z_k(p) = (r_k - |p - c_k|) / eps,  S(p) = sum_k softplus(z_k),  u(p) = 1 - exp(-S)
//   (u = 1 - prod_k (1 - sigma(z_k)): the probability that p lies in some ball),
//   L = sum_p (u(p) - I(p))^2,   I = 1 inside the shape,
// minimised by L-BFGS (NLopt, NLOPT_LD_LBFGS, analytic gradient) with eps = h', then h'/2, on the subgrid of
// spacing h' = stride h of the shape's inside mask. Spheres may leave the shape where that reduces the error.
// Balls are cut off where z < -8. The soft union is fatter than the hard one where balls overlap, so after each
// fit one common radius offset is chosen on the hard symmetric difference of the full grid; a stage keeps the
// previous stage's spheres plus the inserted gap balls when these are better than the refit, so the hard error
// never grows from one stage to the next.
#pragma once
#include <cstdint>
#include <vector>

#include "geometry/clump_builder.hpp"
#include "geometry/shape.hpp"

namespace ibond {

/// The sphere sets of every stage (the last has `count` spheres); radii >= one fine cell.
std::vector<std::vector<ClumpSphere>> fitClumpVolume(const GridSpec& g, const std::vector<std::uint8_t>& inside,
                                                     int count, int stride, int first = 5,
                                                     int* evaluations = nullptr);

}  // namespace ibond
