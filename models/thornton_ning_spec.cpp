// Registry entry of the Thornton & Ning (1998) elastic-plastic contact. Force law: thornton_ning_contact.hpp.
#include "models/model_specs.hpp"

namespace ibond {

ModelSpec thorntonNingContactSpec() {
  return {"contact", "thornton_ning",
          "elastic-perfectly plastic normal contact (Thornton & Ning 1998, Powder Technol. 99:154, no adhesion): "
          "Hertz up to delta_y = (pi p_y / (2 E*))^2 R*, then F = F_y + pi p_y R* (delta - delta_y); elastic Hertz "
          "unloading with enlarged radius R_p from the largest overlap",
          {{"yield_pressure_Pa", "Pa", 1e9, 0, kInf, true,
            "p_y, the limiting contact pressure (the Hertz pressure at the centre is capped at p_y)"},
           {"damping_ratio", "1", 0, 0, 100, false,
            "zeta of an optional Tsuji dashpot 2 zeta sqrt(m* k_H(delta)) d(delta)/dt in contact (k_H = 2 E* sqrt(R* "
            "delta); inertial mode only)"}}};
}

}  // namespace ibond
