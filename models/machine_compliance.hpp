// Machine compliance of the test rig: the pin / load-cell stack as a series spring (quasi-static mode).
//
// The load frame, load cell and pin deflect under the test force: their compliance C_m = 1 / k_m [m/N] acts in
// series with the specimen, so the crosshead displacement d that the machine commands (and records) is shared as
//   d = s + F C_m,    s: compression of the specimen, F: force,
// i.e. the measured curve is the rig-free curve with its displacement shifted, F_rig(d) = F_free(d - F C_m). This
// is the frame-compliance correction of instrumented testing (Oliver & Pharr, J. Mater. Res. 7 (1992) 1564, who
// write the measured compliance as the sum C = C_f + C_s of the load-frame and the specimen compliance).
//
// State: the axial displacement z_r [m] of the pin face from its nominal position top_z_m (z_r < 0: the pin
// yields downwards under load). The pin is overdamped like the particles of the quasi-static mode, with the drag
// c_r = t_relax / C_m chosen so that the rig's own spring relaxes in the same t_relax (relaxation_time_s):
//   c_r dz_r/dt = -z_r / C_m - F_pin,     i.e.   dz_r/dt = -(z_r + C_m F_pin) / t_relax,
// F_pin = sum over the pin contacts of the z force of the pin on the particles (> 0 under load; the particles
// push the pin down with -F_pin). Stored spring energy E = z_r^2 / (2 C_m), drag power P = c_r (dz_r/dt)^2.
// At equilibrium the spring force -z_r / C_m is the pin force: the rig deflection -z_r = C_m F_pin.
#pragma once

namespace ibond {

struct RigLaw {
  double compliance_m_per_N = 0;  ///< C_m > 0 (C_m = 0: rigid rig, no state)
  double relaxation_time_s = 0;   ///< t_relax of the quasi-static mode
};

/// dz_r/dt [m/s] from the rig displacement z_r [m] and the pin contact force F_pin [N].
inline double rigRate(const RigLaw& l, double z, double F_pin) {
  return -(z + l.compliance_m_per_N * F_pin) / l.relaxation_time_s;
}
/// d(dz_r/dt)/dz_r at fixed F_pin, and d(dz_r/dt)/dF_pin [1/s, m/(N s)].
inline double rigRateDz(const RigLaw& l) { return -1.0 / l.relaxation_time_s; }
inline double rigRateDF(const RigLaw& l) { return -l.compliance_m_per_N / l.relaxation_time_s; }
/// Spring energy z_r^2 / (2 C_m) [J].
inline double rigEnergy(const RigLaw& l, double z) { return 0.5 * z * z / l.compliance_m_per_N; }
/// Drag power c_r (dz_r/dt)^2 with c_r = t_relax / C_m [W].
inline double rigDragPower(const RigLaw& l, double zdot) {
  return l.relaxation_time_s / l.compliance_m_per_N * zdot * zdot;
}

}  // namespace ibond
