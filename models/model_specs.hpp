// Declarations of the per-model registry entries (one definition per model file in models/).
#pragma once
#include <vector>

#include "models/registry.hpp"

namespace ibond {
ModelSpec maxwellBondSpec();
ModelSpec elasticBondSpec();
ModelSpec zenerBondSpec();
ModelSpec elasticPlasticBondSpec();
ModelSpec kelvinVoigtBondSpec();
ModelSpec burgersBondSpec();
ModelSpec yadeBondSpec();
ModelSpec hertzContactSpec();
ModelSpec hertzMindlinContactSpec();

ModelSpec linearSpringDashpotContactSpec();
ModelSpec thorntonNingContactSpec();
ModelSpec jkrContactSpec();
ModelSpec dmtContactSpec();
/// Liquid-bridge parameters appended to every contact model by the registry (liquid_bridge_spec.cpp).
std::vector<ParamSpec> liquidBridgeParams();

/// damping_ratio and its alternative restitution_coefficient (hertz, hertz_mindlin): hertz_spec.cpp.
std::vector<ParamSpec> hertzDampingParams();
/// The damping ratio zeta of a Hertz dashpot from either parameter (restitution through hertz_restitution.hpp).
double hertzDampingRatio(const ModelParams& p);

/// Parameters shared by every bond model (stiffness, strengths, dashpot, strength scatter): maxwell_bond_spec.cpp.
std::vector<ParamSpec> commonBondParams();
/// eta and the per-mode relaxation-time overrides (maxwell, zener, kelvin_voigt, burgers): maxwell_bond_spec.cpp.
std::vector<ParamSpec> maxwellTimeParams();
}  // namespace ibond
