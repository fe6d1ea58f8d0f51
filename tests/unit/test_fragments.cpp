// Fragments at the end of a run (io/fragments.hpp), against a hand count: a chain 0-1-2-3 (ids 10..13) plus a
// lone particle 4, bond 1-2 broken, gives the fragments {0, 1}, {2, 3}, {4}: 3 fragments, the largest of 2
// particles, 1 single. Of the contact_on events, only those between different fragments count (1-2 and 3-4 here;
// 0-1 lies within a fragment, contact_off and wall contacts are not sphere-sphere contacts made).
#include <gtest/gtest.h>

#include "io/fragments.hpp"
#include "models/registry.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

TEST(Fragments, ComponentsOverIntactBondsAndContactsBetweenThem) {
  const double r = 1e-6;
  Agglomerate a;
  for (int k = 0; k < 5; ++k) a.particles.push_back({10 + k, Vec3(2 * r * k + (k == 4 ? 5 * r : 0), 0, 0), r});
  for (int k = 0; k < 3; ++k) a.bonds.push_back({k, k + 1, 0.5 * r});
  SystemConfig c;
  c.material.density_kg_m3 = 3000;
  c.material.youngs_modulus_Pa = 2e9;
  c.material.poisson_ratio = 0.25;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  c.walls = false;
  System sys(a, c);
  sys.breakBond(1);
  auto contact = [](const char* kind, long i, long j, const char* target) {
    EventRecord e;
    e.kind = kind, e.id_a = i, e.id_b = j, e.target = target;
    return e;
  };
  const std::vector<EventRecord> events = {contact("contact_on", 11, 12, "particle"),
                                           contact("contact_on", 10, 11, "particle"),
                                           contact("contact_off", 11, 12, "particle"),
                                           contact("contact_on", 13, 14, "particle"),
                                           contact("contact_on", 12, -1, "pin")};
  const FragmentSummary f = fragmentSummary(sys, events);
  EXPECT_EQ(f.count, 3);
  EXPECT_EQ(f.largest_particles, 2);
  EXPECT_EQ(f.single_particles, 1);
  EXPECT_EQ(f.contacts_between_fragments, 2);
  const FragmentSummary none = fragmentSummary(System(a, c), events);  // all bonds intact
  EXPECT_EQ(none.count, 2);
  EXPECT_EQ(none.largest_particles, 4);
  EXPECT_EQ(none.contacts_between_fragments, 1);  // 13-14 only
}

}  // namespace
}  // namespace ibond
