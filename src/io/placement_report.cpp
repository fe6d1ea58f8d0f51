// placement.json: the settled start state's contacts with the pin and the plate (placement_report.hpp).
#include "io/placement_report.hpp"

#include <cmath>

#include "io/atomic_file.hpp"
#include "models/hertz_contact.hpp"
#include "solver/normal_contact.hpp"

namespace ibond {
namespace {

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

nlohmann::json placementReport(const Case& c, const System& sys, const std::vector<double>& state, double plate_z_m,
                               const std::optional<PlacementRecord>& placement) {
  nlohmann::json j;
  if (placement) {
    nlohmann::json r = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) r.push_back(vec(placement->rotation.row(i).transpose()));
    j["transform"] = {{"rotation_matrix", r},
                      {"translation_m", vec(placement->translation_m)},
                      {"rest_on_pin", c.agglomerate.placement->rest_on_pin},
                      {"height_before_m", placement->height_before_m},
                      {"height_after_m", placement->height_after_m},
                      {"support_particles", placement->support_particles}};
  }
  const MaterialInput& m = c.material;
  const double Epin = effectiveModulus(m.youngs_modulus_Pa, m.poisson_ratio, c.pin.youngs_modulus_Pa, c.pin.poisson_ratio);
  const double Eplate =
      effectiveModulus(m.youngs_modulus_Pa, m.poisson_ratio, c.plate.youngs_modulus_Pa, c.plate.poisson_ratio);
  const double zt = sys.pinTopZ(state.data()), zp = plate_z_m;
  const PinInput& pin = c.pin;
  j["pin"] = {{"center_x_m", pin.center_x_m}, {"center_y_m", pin.center_y_m}, {"radius_m", pin.radius_m}, {"top_z_m", zt}};
  j["plate_z_m"] = zp;
  nlohmann::json contacts = nlohmann::json::array();
  Vec3 net(0, 0, 0);
  double plate_force = 0, pin_force = 0;
  int n_face = 0, n_rim = 0, n_side = 0, n_plate = 0;
  double overhang = 0;  // largest horizontal distance of a particle surface beyond the pin rim
  const int D = sys.dofs();
  for (int p = 0; p < sys.numParticles(); ++p) {
    const Vec3 x(state[Index(p) * D], state[Index(p) * D + 1], state[Index(p) * D + 2]);
    const double r = sys.radius(p);
    const double rho = std::hypot(x.x() - pin.center_x_m, x.y() - pin.center_y_m);
    overhang = std::max(overhang, rho + r - pin.radius_m);
    auto add = [&](const ContactGeometry<double>& g, const char* body, double Estar, double* sum) {
      if (!(g.delta > 0)) return;
      const HertzLaw law{Estar, r, 0, 0};
      const double F = normalForce<double>(sys.normalModel(), law, ContactState{}, g.delta, 0.0);
      net += F * g.normal;
      *sum += std::abs(F * g.normal.z());
      const Vec3 point = x - (r - g.delta) * g.normal;  // on the body's surface under the sphere
      contacts.push_back({{"particle", sys.particleIds()[p]}, {"body", body}, {"point_m", vec(point)},
                          {"normal", vec(g.normal)}, {"overlap_m", g.delta}, {"force_N", F}});
    };
    const ContactGeometry<double> gp = pinContact<double>(x, r, pin.center_x_m, pin.center_y_m, pin.radius_m, zt);
    const bool face = rho <= pin.radius_m, side = !face && x.z() < zt;
    const char* body = face ? "pin_face" : side ? "pin_side" : "pin_rim";
    const std::size_t before = contacts.size();
    add(gp, body, Epin, &pin_force);
    if (contacts.size() > before) (face ? n_face : side ? n_side : n_rim) += 1;
    const std::size_t before_plate = contacts.size();
    add(plateContact<double>(x, r, zp), "plate", Eplate, &plate_force);
    n_plate += contacts.size() > before_plate;
  }
  j["contacts"] = contacts;
  j["contact_counts"] = {{"pin_face", n_face}, {"pin_rim", n_rim}, {"pin_side", n_side}, {"plate", n_plate}};
  j["plate_force_N"] = plate_force;
  j["pin_force_N"] = pin_force;
  j["net_force_N"] = vec(net);
  j["net_force_relative_to_preload"] = plate_force > 0 ? net.norm() / plate_force : 0.0;
  j["overhang_beyond_pin_rim_m"] = std::max(overhang, 0.0);
  j["force_law"] = "normal force of contact.model at the settled state (fresh contact states; friction excluded)";
  return j;
}

void writePlacementReport(const std::filesystem::path& dir, const nlohmann::json& report) {
  std::filesystem::create_directories(dir);
  writeFileAtomic(dir / "placement.json", report.dump(2) + "\n");
}

}  // namespace ibond
