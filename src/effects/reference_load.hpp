// The reference load of a case, on which the effects that need a force or a stiffness scale are defined
// (effects.hpp: compliance, sensor):
//   d_ref  = the target displacement of the first moving protocol segment [m] (plate displacement, from the
//            plate's start position; includes the preload),
//   s_ref  = d_ref - plate.initial_gap_m: the specimen displacement at d_ref with a rigid rig [m] (the pin face at
//            the lowest particle, the default, so contact starts when the initial gap is closed),
//   F_ref  = the rig-free plate force at d_ref in the instantaneous elastic response: the quasi-static system of
//            the case (its bond and contact models, no machine compliance) relaxed to static equilibrium with the
//            internal variables frozen at 0 (relaxation.hpp), the plate stepped from 0 to d_ref in 20 equal
//            increments, each relaxed from the previous equilibrium; no bond breaks in this computation [N],
//   k_ref  = F_ref / s_ref, the secant stiffness of the specimen at the reference load [N/m],
//   T      = the duration of the whole protocol [s].
#pragma once
#include "io/case.hpp"

namespace ibond {

struct ReferenceLoad {
  double displacement_m = 0;           ///< d_ref
  double specimen_displacement_m = 0;  ///< s_ref
  double force_N = 0;                  ///< F_ref
  double duration_s = 0;               ///< T
  double stiffness() const { return force_N / specimen_displacement_m; }
};

/// Computes the reference load of case c (loads its agglomerate). Throws InputError if the first moving segment
/// does not compress the specimen (s_ref <= 0 or F_ref <= 0) and SolverError if a relaxation does not converge.
ReferenceLoad computeReferenceLoad(const Case& c);
/// The duration T of the protocol of case c [s] (loads its agglomerate for height fractions).
double protocolDuration(const Case& c);
/// The mean primary-particle radius r_mean of case c's agglomerate [m] (loads it): the size reference of the
/// liquid-bridge effect.
double meanParticleRadius(const Case& c);

}  // namespace ibond
