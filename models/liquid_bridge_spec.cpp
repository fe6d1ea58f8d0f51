// Liquid-bridge parameters, shared by every contact model (registry.cpp appends them): the capillary force of
// liquid_bridge.hpp acts in addition to the normal law between particle pairs and particle–wall while a bridge
// exists (formed at contact, ruptured at S_c). Volume 0 (the default) = dry contacts.
#include "models/model_specs.hpp"

namespace ibond {

std::vector<ParamSpec> liquidBridgeParams() {
  return {{"liquid_bridge_volume_m3", "m^3", 0, 0, kInf, false,
           "V of every pendular liquid bridge (0 = dry). Capillary force of Willett et al. 2000 (Langmuir 16:9396, "
           "equal-sphere closed form with R = 2 R*) added to the normal law, bridge formed at contact, ruptured at "
           "S_c = (1 + theta/2) V^(1/3) (Lian et al. 1993); the fit covers V / (2 R*)^3 <= 0.1"},
          {"liquid_surface_tension_N_per_m", "N/m", 0.072, 0, 1, true, "gamma of the bridge liquid (water: 0.072)"},
          {"liquid_contact_angle_rad", "rad", 0, 0, 0.8727, false,
           "theta of the bridge liquid on the solids (the fit covers 0 to 50 deg = 0.8727 rad)"}};
}

}  // namespace ibond
