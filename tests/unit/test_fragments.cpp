// Fragments at the end of a run (io/fragments.hpp), against a hand count: a chain 0-1-2-3 (ids 10..13) plus a
// lone particle 4, bond 1 (particles 1-2) broken at t = 2, gives the fragments {0, 1}, {2, 3}, {4}: 3 fragments,
// the largest of 2 particles, 1 single. A contact_on counts when its particles were in different fragments at its
// time: 1-2 at t = 3 (after the breakage) and 3-4 at t = 1 (never bonded) count; 1-2 at t = 1 (still bonded through
// bond 1) and 0-1 (same fragment) do not, nor contact_off or wall contacts. A contact logged at the breakage's own
// time comes after it (the cascade's contacts).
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
  auto event = [](double t, const char* kind, long i, long j, const char* target) {
    EventRecord e;
    e.t = t, e.kind = kind, e.id_a = i, e.id_b = j, e.target = target;
    return e;
  };
  const std::vector<EventRecord> events = {event(1, "contact_on", 11, 12, "particle"),  // bonded then: no
                                           event(1, "contact_on", 13, 14, "particle"),  // never bonded: yes
                                           event(2, "bond_tensile", 1, -1, "bond"),
                                           event(2, "contact_on", 11, 12, "particle"),  // with the breakage: yes
                                           event(3, "contact_on", 10, 11, "particle"),  // same fragment: no
                                           event(3, "contact_off", 11, 12, "particle"),
                                           event(3, "contact_on", 11, 12, "particle"),  // after it: yes
                                           event(3, "contact_on", 12, -1, "pin")};
  const FragmentSummary f = fragmentSummary(sys, events);
  EXPECT_EQ(f.count, 3);
  EXPECT_EQ(f.largest_particles, 2);
  EXPECT_EQ(f.single_particles, 1);
  EXPECT_EQ(f.contacts_between_fragments, 3);
  const std::vector<EventRecord> none_broken = {events[0], events[1]};
  const FragmentSummary whole = fragmentSummary(System(a, c), none_broken);  // all bonds intact
  EXPECT_EQ(whole.count, 2);
  EXPECT_EQ(whole.largest_particles, 4);
  EXPECT_EQ(whole.contacts_between_fragments, 1);  // 13-14 only
}

}  // namespace
}  // namespace ibond
