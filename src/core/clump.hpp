// Multi-sphere clumps: a rigid body made of overlapping spheres (centres c_m, radii r_m).
//
// Mass properties of the UNION of the spheres (not the sum of the sphere volumes), per unit density:
//   V = integral dV,  centroid x_c = (1/V) integral x dV,  J = integral (|r|^2 I - r r^T) dV, r = x - x_c
//   (mass m = rho V, inertia tensor about the centroid I = rho J).
// Quadrature (unionMassProperties): a midpoint grid of n x n columns over the x-y bounding box; along each column
// the union of the chords [z_m - h_m, z_m + h_m] (h_m = sqrt(r_m^2 - rho_m^2)) is merged and integrated exactly
// (integrals of 1, z, z^2 over the merged intervals), so only the 2-D rule is approximate. Measured accuracy
// (tests/unit/test_clump.cpp) at the default n = 400: volume and inertia of one sphere within 1e-5, a two-sphere
// lens within 1e-5 of the analytic union, agreement with an independent Monte-Carlo estimate within its 3 sigma.
//
// Validation (validateClump): at least one member, finite centres, radii > 0, and the members must overlap into one
// connected body (the graph of pairs with |c_i - c_j| < r_i + r_j is connected).
//
// Envelope fill (clumpFillingShape): n spheres inscribed in the shape of [agglomerate.generate] (sphere or
// ellipsoid centred at the origin), chosen greedily on a cell-centred grid of g points along the longest axis:
// every grid point inside the shape is a candidate centre whose sphere touches the surface (radius = clearance,
// packing.hpp shapeClearance); each step takes the candidate whose sphere covers the most grid points not yet
// covered (ties: the first in grid order), so the result is deterministic. The volume error of the clump against
// the shape is reported by the caller (volume_m3 vs 4/3 pi a b c).
#pragma once
#include <string>
#include <vector>

#include "core/packing.hpp"
#include "core/types.hpp"

namespace ibond {

/// Volume, centroid and second moment J of the union of the spheres (header); n columns per axis.
Clump unionMassProperties(const std::vector<Vec3>& centres, const std::vector<double>& radii, int n = 400);

/// Throws InputError("<where>: ...") naming the member(s) at fault (1-based member numbers).
void validateClump(const std::vector<Vec3>& centres, const std::vector<double>& radii, const std::string& where);

/// n members filling the shape of p (header); grid points along the longest axis.
Clump clumpFillingShape(const PackingParams& p, int n, int grid = 32);

/// The clump as an agglomerate: one body (id 0) at its centroid with the bounding radius, no bonds.
Agglomerate clumpAgglomerate(const Clump& c);

}  // namespace ibond
