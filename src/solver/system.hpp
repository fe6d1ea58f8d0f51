// The agglomerate as one ODE system y' = f(t, y) for CVODES / IDAS (integrator.hpp), with its analytic sparse Jacobian and root functions.
//
// State (SI units), particle p first, then the Maxwell internal variables of every bond b:
//   quasi-static mode (D = 6):  [x_p (m), g_p (1)]                        overdamped, no inertia:
//        dx/dt = F / c,  dg/dt = 1/2 W(g) T / c_r,   c = m / t_d,  c_r = I / t_d,
//        t_d = (m_min / K_max) / t_relax: the stiffest bond mode relaxes in t_relax (relaxation_time_s);
//        drag_frame = affine (default) adds the background flow of the compression to dx/dt,
//          dx/dt = v_bg(x, t) + F / c,   v_bg = -v_plate (z - z_pin) / (z_plate(t) - z_pin) e_z
//        (z_pin the nominal pin face, v_plate = dd/dt), so the drag c (dx/dt - v_bg) = F resists only the departure
//        from the affine compression: a body that deforms with the plate lags its equilibrium far less than
//        against rest (measured in README, "Quasi-static drag"); the equilibrium F = 0 is the same
//   inertial mode (D = 12):     [x_p, g_p, v_p (m/s), omega_p (rad/s)]  Newton–Euler, masses as given:
//        dx/dt = v,  dg/dt = 1/2 W(g) omega,  dv/dt = F / m,  domega/dt = T / I  (spheres: I = 2/5 m r^2)
//   with the hertz_mindlin contact model, the tangential slip displacements (2 per contact: m) follow the particles:
//        every sphere–sphere candidate k, then per particle its pin and plate contact   (hertz_mindlin_contact.hpp);
//        with rolling resistance (rolling_friction_coefficient > 0) each contact's block holds 4: the 2 slip
//        states, then the 2 plastic rolling states w_r (m, = R* x plastic rolling angle; rolling_resistance.hpp)
//   machine compliance (rig_compliance_m_per_N > 0, quasi-static mode only): one state z_r (m), the axial
//        displacement of the pin face, dz_r/dt = -(z_r + C_m F_pin) / t_relax  (models/machine_compliance.hpp);
//        it is a fast component (slaved, relaxed at events) after the slip states; the pin face is at top_z + z_r
//   bonds: w_b, law.nw per bond (offsets computed at construction): 6 (m, m, m, rad, rad, rad) for maxwell, zener
//          (dw/dt = (u - w) / tau), elastic_plastic (the plastic flow) and kelvin_voigt (the Kelvin–Voigt
//          displacement); 12 for burgers (w1 Maxwell dashpot, then w2 Kelvin–Voigt, each 6 as above); none for the
//          elastic bond  (models/bond_law.hpp)
// g is the Gibbs vector of rotation.hpp; F, T are the sums of bond loads (maxwell_bond.hpp) and contact forces
// (the normal law of [contact] model, normal_contact.hpp: sphere–pin, sphere–plate and sphere–sphere after breakage,
// with the contact states of jkr, thornton_ning and liquid bridges, system_contacts.cpp). No gravity (~1e-12 N).
// The plate face is at z_p(t) = z_p0 - d(t), d(t) piecewise linear (PlateMotion), d > 0 compresses.
//
// Hot loops (rhs, jacobian, roots) run over flat arrays; the Jacobian is assembled from per-law blocks (AD for
// geometric terms) into CSC slots precomputed at construction. Broken bonds keep their pattern entries as
// explicit zeros (the KLU symbolic analysis stays valid) and their frozen w states (dw/dt = 0).
#pragma once
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "io/case.hpp"
#include "models/hertz_contact.hpp"
#include "models/bond_law.hpp"
#include "models/hertz_mindlin_contact.hpp"
#include "models/machine_compliance.hpp"
#include "solver/normal_contact.hpp"
#include "solver/sparse_pattern.hpp"

namespace ibond {

/// Everything the system needs, independent of the case-file format (tests build it directly).
struct SystemConfig {
  SolverMode mode = SolverMode::QuasiStatic;
  double relaxation_time_s = 1e-7;  ///< quasi-static: relaxation time of the stiffest mode [s]
  DragFrame drag_frame = DragFrame::Affine;  ///< quasi-static: the drag acts against the background flow or rest
  MaterialInput material;
  ModelParams bond;     ///< a bond model of the registry (maxwell, elastic, zener, elastic_plastic, kelvin_voigt, burgers)
  ModelParams contact;  ///< "hertz"
  PinInput pin;         ///< top_z_m resolved (set)
  PlateInput plate;
  double plate_z0_m = 0;               ///< plate face at t = 0
  /// Sphere–sphere contact candidates besides the bonded pairs: the neighbour list of every pair whose surface gap
  /// is below the skin = neighbour_skin_ratio x mean particle radius, rebuilt at the NeighbourRebuild root
  /// (system_neighbours.cpp). > 0 and finite (the constructor throws std::invalid_argument otherwise).
  double neighbour_skin_ratio = 0.5;
  bool walls = true;                   ///< pin and plate present
  /// Threads of the Jacobian's bond loop (System::jacobian; solver.assembly_threads): bonds split in equal ranges,
  /// each thread's blocks summed into the result in a fixed order (the same run with the same count). >= 1.
  int assembly_threads = 1;
  /// Machine compliance C_m [m/N] of the pin / load-cell stack ([rig] compliance_m_per_N); 0: rigid (no rig state).
  /// Quasi-static mode, hertz contacts only (the constructor throws std::invalid_argument otherwise).
  double rig_compliance_m_per_N = 0;
  /// Optional per-particle prescribed motion (verification tests, clamped ends): such a particle moves with
  /// constant velocity [m/s] and angular velocity [rad/s] and its state rows are not integrated from forces.
  std::vector<char> prescribed;
  std::vector<Vec3> prescribed_velocity, prescribed_angular_velocity;
  /// Optional constant external force [N] and torque [N m] per particle (e.g. a tip load).
  std::vector<Vec3> external_force, external_torque;
};

/// Plate displacement d(t) = d0 + v (t - t0) within the current protocol segment (v > 0 compresses).
struct PlateMotion {
  double t0 = 0, d0 = 0, v = 0;
  double displacement(double t) const { return d0 + v * (t - t0); }
};

/// What a root function stands for.
/// Roots in this order: tensile and shear of every bond, pin and plate contact of every particle, pair candidates,
/// rebase of every particle, the neighbour-list rebuild (one root), per elastic_plastic bond its 4 yield roots and its plastic-failure root, then (contact
/// model hertz_mindlin) the stick/slip of every pair candidate, pin and plate contact (with rolling resistance then
/// the hold/roll of every pair candidate, pin and plate contact), then (jkr, thornton_ning, dmt
/// with a cut tail) the normal-law switch and (liquid bridges) the bridge root of every pair candidate, pin and plate
/// contact.
enum class RootKind {
  BondTensile, BondShear, PinContact, PlateContact, PairContact, Rebase, BondYield, BondPlasticFailure,
  PairFriction, PinFriction, PlateFriction,  ///< stick <-> slip of a Hertz–Mindlin contact (hysteresis, see roots())
  PairRolling, PinRolling, PlateRolling,     ///< hold <-> roll of its rolling spring (rolling resistance on)
  PairSwitch, PinSwitch, PlateSwitch,        ///< normal-law state: jkr attach/detach, thornton_ning load/unload,
                                             ///< dmt tail cut (system_contacts.cpp)
  PairBridge, PinBridge, PlateBridge,        ///< liquid bridge formation / rupture
  NeighbourRebuild  ///< the two largest particle displacements since the last list build add up to the skin (index 0)
};
struct RootId {
  RootKind kind;
  int index;  ///< bond, particle or pair-candidate index; BondYield: 4 bond + mode group (elastic_plastic_bond.hpp)
};

/// Observables at one instant.
struct Measures {
  double plate_force_N = 0, pin_force_N = 0;
  double bond_energy_J = 0, contact_energy_J = 0, kinetic_energy_J = 0;
  double rig_energy_J = 0;      ///< spring energy of the machine compliance
  double rig_deflection_m = 0;  ///< -z_r: how far the pin face has yielded downwards (0 for a rigid rig)
  int intact_bonds = 0, contacts = 0;
};

/// Rates of the energy quadratures [W]: plate power, drag (particles and rig), Maxwell dashpots, parallel dashpots.
/// kFrictionLoss: slip power of the Hertz–Mindlin contacts.
enum Quadrature { kPlateWork = 0, kDragLoss, kMaxwellLoss, kDampingLoss, kFrictionLoss, kNumQuadratures };

class System {
 public:
  System(const Agglomerate& agglomerate, const SystemConfig& config);

  // --- layout
  SolverMode mode() const { return mode_; }
  int dofs() const { return D_; }
  Index size() const { return n_; }
  int numParticles() const { return static_cast<int>(r_.size()); }
  int numBonds() const { return static_cast<int>(bi_.size()); }
  Index internalOffset(int b) const { return woff_[b]; }  ///< first internal variable of bond b; -1 if none
  int internalCount(int b) const { return law_[b].nw; }  ///< its number of internal variables (0, 6 or 12)
  const SparsePattern& pattern() const { return pattern_; }
  void initialState(double* y) const;
  /// Number of leading "fast" components: the particle coordinates, the contact slip states and the rig state
  /// (machine compliance). They are slaved
  /// to the slow Maxwell variables and the plate in the quasi-static mode and relaxed at events (relaxation.hpp).
  Index fastComponents() const { return fast_; }
  /// Per component: 0 for the fast components, 1 for the Maxwell variables — the local error test of the
  /// quasi-static mode under IDAS (the coordinates are slaved, see simulation.hpp).
  std::vector<char> slavedCoordinatesMask() const {
    std::vector<char> m(n_, 1);
    std::fill(m.begin(), m.begin() + fast_, 0);
    return m;
  }
  bool friction() const { return friction_; }
  /// Rolling resistance on (hertz_mindlin with rolling_friction_coefficient > 0): 4 states per friction contact.
  bool rolling() const { return rolling_; }
  /// States per friction contact: 2 (slip) or 4 (slip, then plastic rolling).
  int frictionStride() const { return fs_; }
  /// The machine-compliance state z_r (system.hpp header), or -1 for a rigid rig.
  Index rigOffset() const { return rig_; }
  /// Pin face height at state y: top_z_m + z_r.
  double pinTopZ(const double* y) const { return *pin_.top_z_m + (rig_ >= 0 ? y[rig_] : 0.0); }
  const PinInput& pin() const { return pin_; }  ///< the pin's geometry (top_z_m resolved) and material
  /// The spheres present at state y, appended to the three lists: per sphere its body (particle index), centre
  /// (x y z) [m] and radius [m]. A particle is one sphere (removed loose particles left out); a multi-sphere clump is
  /// its members, at x_p + R(g_p) c_k (system_clump.cpp).
  void spheres(const double* y, std::vector<int>& body, std::vector<double>& centres, std::vector<double>& radii) const;
  /// Per fast component, the time within which its rate can act: +inf for particle coordinates, the slip time
  /// tau_s for a slip state (which relaxes to its cone within tau_s).
  std::vector<double> fastTimeScales() const;
  /// Absolute tolerance per component (m, rad, m/s, rad/s) into atol.
  void absoluteTolerances(const SolverInput& s, double* atol) const;

  // --- evaluation (hot paths)
  void rhs(double t, const double* y, double* ydot);
  /// CSC values of df/dy into `values` (pattern().nnz()). freeze_internal: rows of w are zero (relaxation).
  void jacobian(double t, const double* y, double* values, bool freeze_internal = false);
  int numRoots() const { return static_cast<int>(roots_.size()); }
  /// Root values that a load pass computes along (rhsWithQuadratures): the bond breakage roots (2 nb: tensile, then
  /// shear) and the friction stick/slip and hold/roll roots (frictionRoots' order), from the pass's own spring
  /// forces and tangential springs. They depend on positions, orientations and internal and slip states, not on
  /// velocities, so they are the roots of every state with the same non-velocity components and flags.
  struct PassRoots {
    std::vector<double> bonds, friction;
  };
  /// The root functions at (t, y) (RootId order). pass: if given, the roots a load pass computed at the same state
  /// (rhsWithQuadratures), copied instead of evaluated again.
  void roots(double t, const double* y, double* g, const PassRoots* pass = nullptr) const;
  const RootId& rootId(int k) const { return roots_[k]; }
  std::vector<int> rootDirections() const;
  void quadratureRates(double t, const double* y, double* qdot);
  /// rhs and quadratureRates from one load pass (the explicit integrator's one force evaluation per step). With
  /// pass, also the roots a load pass computes along (PassRoots, sized here): the breakage and stick/slip checks
  /// inside the force loop, as explicit codes make them.
  void rhsWithQuadratures(double t, const double* y, double* ydot, double* qdot, PassRoots* pass = nullptr);
  /// rhs and, from the same load pass, the potential energy [J] of the loads at (t, y) with the internal
  /// variables, contact states and plate position held: bond + contact + rig energy - sum_p F_ext,p . x_p.
  /// Where hasPotential(), the particle loads are its negative gradient (F = -dU/dx, T = -dU/dtheta).
  double rhsWithPotential(double t, const double* y, double* ydot);
  /// True when the loads with the non-particle states held derive from rhsWithPotential's U: no friction (its
  /// slip states relax along with the particles, not down a potential) and no external torque (a constant torque
  /// has no potential in the rotation coordinates).
  bool hasPotential() const;
  /// True when the quasi-static Newton matrices become symmetric under the block row scaling below
  /// (symmetric_preconditioner.hpp): hasPotential(), the quasi-static mode, the fast components the particle
  /// coordinates alone (no slip states, no rig state) and plain spheres (no clumps).
  bool symmetrisable() const;
  /// Per particle p, the 6 x 6 block L_p (36 values, row-major) of the block-diagonal row scaling that makes
  /// L (J - c I) symmetric at equilibrium: the rates are dy/dt = -P grad U with P = diag(I / c, W W^T / (4 c_r))
  /// (dx/dt = F / c; dg/dt = W T / (2 c_r) with T = -W^T dU/dg / 2, since dtheta = 2 W^-1 dg), so
  /// P^-1 J = -Hess U - P^-1 (dP/dy) grad U, symmetric where grad U = 0: L_p = P_p^-1 = diag(c I, 4 c_r W^-T W^-1).
  /// The Maxwell rows scale alike (dw/dt = -grad_w U / (K tau)), so the Schur complement S of the particle block
  /// satisfies L S = (L S)^T at equilibrium; away from it (loads out of balance) the difference is O(grad U).
  void symmetricRowScaling(const double* y, double* out) const;
  /// The quasi-static background flow v_bg(x, t) [m/s] (header; zero without it: drag_frame = rest, the inertial
  /// mode, no walls) and its only derivative dv_bg,z/dz [1/s].
  Vec3 backgroundVelocity(double t, const Vec3& x) const;
  double backgroundStrainRate(double t) const;
  /// Adds sign x v_bg to the position rates of the force-balanced particles (rhs: +1; the event relaxation, which
  /// seeks F = 0, removes it: -1), and sign x dv_bg,z/dz to their (z, z) Jacobian entries.
  void addBackgroundFlow(double t, const double* y, double* ydot, double sign) const;
  void addBackgroundFlowJacobian(double t, double* values, double sign) const;

  // --- observables and topology
  Measures measure(double t, const double* y);
  PlateMotion& plate() { return plate_; }
  const PlateMotion& plate() const { return plate_; }
  double plateZ(double t) const { return plate_z0_ - plate_.displacement(t); }
  bool bondAlive(int b) const { return alive_[b] != 0; }
  /// Not broken: alive, or retired with a loose fragment that left the run (retireBondsWithin).
  bool bondIntact(int b) const { return alive_[b] != 0 || (!retired_.empty() && retired_[b]); }
  /// True when particle p moves with a prescribed velocity (its rows are not force balances).
  bool isPrescribed(int p) const { return !prescribed_.empty() && prescribed_[p]; }
  /// Loose-fragment removal (solver.loose_fragment_max_particles > 1): the intact bonds between the particles
  /// `ps` leave the mechanics with them (no load, Jacobian block, root or Maxwell rate; their stored energy is the
  /// caller's to book), counted as intact, not broken (Measures::intact_bonds, bondIntact). Returns their number.
  int retireBondsWithin(const std::vector<int>& ps);
  /// Loose-particle removal (solver.remove_loose_particles, simulation.cpp): particle p leaves the simulation. It
  /// stays where it is, as a prescribed particle at rest (its rows dx/dt = 0, dg/dt = 0), and takes part in no
  /// contact any more: its pin, plate and sphere–sphere contacts end (flags apart, contact states cleared) and the
  /// neighbour list takes no new pair with it. Returns the contact roots that were touching (for the event log).
  /// With friction its contacts carry no tangential load either (their slip states follow u, as out of contact).
  /// p must have no intact bond and not be prescribed; bonded representation only (std::logic_error otherwise: a
  /// clump is one body without bonds).
  std::vector<RootId> removeParticle(int p);
  bool isRemoved(int p) const { return !removed_.empty() && removed_[p]; }
  /// Intact bonds of particle p.
  int intactBonds(int p) const;
  /// The particles that solver.remove_loose_particles takes out at state y (system_loose.cpp): the members of
  /// every loose fragment — a single particle without an intact bond, or a set of 2 to max_fragment particles
  /// (solver.loose_fragment_max_particles) joined by intact bonds, bonded to no other particle and smaller than the
  /// largest such set (the specimen stays), none of them prescribed (nor removed already) — that is unloaded: at
  /// most one of its contacts with the rest (pin, plate, sphere–sphere to a particle outside it) overlaps by more
  /// than kLoadedOverlap of its length scale (radius, or sum of radii, as the contact roots), since a single
  /// contact force, frictional or not, holds no body in equilibrium.
  std::vector<int> looseUnloadedParticles(double t, const double* y, int max_fragment = 1) const;
  static constexpr double kLoadedOverlap = 1e-6;
  const BondLaw& bondLaw(int b) const { return law_[b]; }
  std::pair<int, int> bondEnds(int b) const { return {bi_[b], bj_[b]}; }
  /// Spring forces f^el of bond b (6) at state y.
  Vec6 bondSpringForces(int b, const double* y) const;
  /// Bond b's tensile and shear breakage roots, 1 - sigma / sigma_max and 1 - tau / tau_max, into g[b] and
  /// g[nb + b], from its spring forces f = K (u - w) (bondSpringForces).
  void bondBreakageRoots(int b, const Vec6& spring_forces, double* g) const;
  /// Internal variables of bond b at state y (the first internalCount(b) entries; zero beyond).
  VecW internalState(int b, const double* y) const;
  /// Removes bond b from the force balance (its pattern entries stay as explicit zeros).
  void breakBond(int b);
  /// Rebase every orientation: R_ref <- R(g) R_ref, g <- 0 (state and bond references updated); the tangential
  /// references of the friction contacts are re-anchored normal to the current contact normals, offsets chosen so
  /// that the measures u (and hence the states) do not change.
  void rebase(double* y);
  /// Friction contacts whose stick/slip flag disagrees with the state y (e.g. after an event relaxation) are set
  /// to it; returns their root ids with the new flag (true = stick).
  std::vector<std::pair<RootId, bool>> syncFrictionModes(double t, const double* y);
  /// Toggles the stick/slip flag of a friction root that fired (or hold/roll of a rolling root); returns the new
  /// flag (true = stick / hold).
  bool toggleFriction(const RootId& r);
  /// Toggles the touching flag of a contact root that fired (see roots()); returns the new flag (true = touching).
  bool toggleContact(const RootId& r);
  /// Contacts whose touching flag the state y has left (root function negative, e.g. after an event relaxation or a
  /// broken bond whose pair overlaps) are switched; returns their root ids with the new flag.
  std::vector<std::pair<RootId, bool>> syncContacts(double t, const double* y);
  /// The normal law of every contact ([contact] model) and the liquid bridges.
  const NormalContactModel& normalModel() const { return ncm_; }
  /// True when the normal force jumps at a contact onset/release root (dmt without tail; linear_spring_dashpot in
  /// the inertial mode, whose dashpot force c_n rate is nonzero at delta = 0): the run re-initialises there.
  bool contactOnsetDiscontinuous() const;
  /// Applies a normal-law switch or bridge root that fired (system_contacts.cpp); returns the event name
  /// (attach, detach, unload, reload, tail_on, tail_off, bridge_on, bridge_off). The force may jump: the run
  /// books the energy jump and re-initialises.
  std::string toggleContactState(const RootId& r, double t, const double* y);
  /// Flags (jkr attached, bridge exists) set for contacts in overlap at y (after a breakage, at the start), and the
  /// switches the integrator cannot locate applied (at a re-initialisation: thornton_ning unloads when the plate
  /// reverses at a segment boundary); returns those switches with their event names.
  /// reversals = false (construction): only the overlap flags, no rate-based switch (the start rate is arbitrary).
  std::vector<std::pair<RootId, std::string>> syncContactStates(double t, const double* y, bool reversals = true);
  /// Contact state of pair candidate k, or of particle p's pin / plate contact (tests, outputs).
  const ContactState& pairState(int k) const { return pair_cs_[k]; }
  const ContactState& pinState(int p) const { return pin_cs_[p]; }
  const ContactState& plateState(int p) const { return plate_cs_[p]; }
  /// Conventional explicit critical step sqrt(m_min / K_max) [s].
  double explicitCriticalStep() const;
  /// Largest normal stiffness dF/d(delta) [N/m] of the contacts that carry a force at state y (pin, plate and
  /// unbonded pairs; central difference of the normal law at zero rate, so every law of normal_contact.hpp):
  /// the overlap-dependent part of the explicit critical step (explicit_integrator.hpp). 0 without contacts.
  double maxContactStiffness(double t, const double* y) const;
  /// Largest damping ratio zeta of the bond and contact dashpots (0 in the quasi-static mode).
  double maxDampingRatio() const;
  /// Smallest particle mass [kg].
  double minMass() const { return *std::min_element(m_.begin(), m_.end()); }
  const std::vector<long>& particleIds() const { return ids_; }
  std::pair<int, int> pairEnds(int k) const { return {ci_[k], cj_[k]}; }
  int numPairCandidates() const { return static_cast<int>(ci_.size()); }
  double radius(int p) const { return r_[p]; }
  /// Wall (pin, plate) contacts: one per particle, or one per member sphere of a clump (system_clump.cpp).
  int numWallContacts() const { return static_cast<int>(pin_law_.size()); }
  /// The particle (body) of wall contact k.
  int wallBody(int k) const { return clump_ ? mbody_[k] : k; }
  bool hasClumps() const { return clump_; }
  /// World-frame inertia tensor of body p at state y [kg m^2] (a sphere: I_p times the identity).
  Mat3 inertiaTensor(int p, const double* y) const;
  double mass(int p) const { return m_[p]; }

  // --- neighbour list of the sphere–sphere candidates (system_neighbours.cpp)
  /// Skin s [m]: unbonded pairs with surface gap < s are candidates at a build.
  double neighbourSkin() const { return skin_; }
  /// m1 + m2: the sum of the two largest displacements of distinct particles since the last build [m] (the most
  /// any pair's gap can have shrunk).
  double twoLargestDisplacementsSinceBuild(const double* y) const;
  /// Root value of the rebuild, 1 - ((m1 + m2) / (s - range))^2 (range: distance at which a new pair starts to
  /// interact, newContactRange()); <= 0: the list may miss a contact, rebuild.
  double neighbourRoot(const double* y) const;
  /// What a rebuild changed (system_neighbours.cpp, "Pattern kept").
  enum class NeighbourChange {
    Same,        ///< the same candidates: only the reference positions of the root moved
    Candidates,  ///< new candidates, roots and slots; the state layout and the Jacobian pattern are kept
    Pattern,     ///< new candidates; the Jacobian pattern (and, with hertz_mindlin, the state layout) rebuilt
    PatternCompleted  ///< the same candidates; the pattern rebuilt because one without blocks touches
  };
  /// Rebuilds the candidates at state y (bonded pairs + pairs with gap < s + pairs whose contact state must be
  /// kept) and moves the reference positions of the root to y. Candidates present before keep their flags and
  /// states; y_new receives y in the (new) layout unless Same (its size changes with hertz_mindlin).
  NeighbourChange rebuildNeighbours(const double* y, std::vector<double>& y_new);
  /// Candidate k has its blocks in the Jacobian pattern (false: it joined at a rebuild that kept the pattern).
  bool pairPatterned(int k) const;
  /// Some candidate without pattern blocks is touching (its flag) or within its contact range at y: its
  /// Jacobian blocks are missing, the next rebuild must rebuild the pattern.
  bool hasUnpatternedContact(const double* y) const;

 private:
  struct Slots;  // CSC slots of one two-particle interaction
  struct FrictionTally {
    double energy = 0, slip_power = 0, damping_power = 0;
    double pin_fz = 0, plate_fz = 0;  // z force of the pin on the particles, of the particles on the plate [N]
  };
  /// The Jacobian pattern of the current layout and candidates, then buildSlots().
  void buildPattern();
  /// CSC slots of every interaction in the current pattern (a candidate without blocks there: slots -1).
  void buildSlots();
  /// Whether a change of candidates can keep the pattern: no slip states (the layout would change) and no reach
  /// of a fresh pair beyond contact (dmt), so that a candidate without blocks exerts no force until it touches.
  bool canKeepPattern() const { return !friction_ && newContactRange() == 0; }
  /// State offsets from the current candidates: pair slip states, wall slip states, rig, bond w; sets n_, fast_.
  void buildLayout();
  /// The root table from the current candidates (order in the RootKind comment).
  void buildRoots();
  /// Normal law of a candidate pair (i, j).
  HertzLaw pairLaw(int i, int j) const;
  /// Distance beyond contact at which a new pair starts to interact (the dmt tail range; 0 for the other laws).
  double newContactRange() const;
  /// True when a dropped candidate would lose state: touching, jkr attached, bridged, thornton_ning history.
  bool candidateHasState(int k) const;
  /// Tangential reference of a new friction candidate (i, j) at state y: t normal to the current centre line,
  /// body-fixed vectors rotated back by each particle's g, offset a so that u = 0.
  TangentialReference freshPairReference(int i, int j, const double* y) const;
  void buildFriction(const SystemConfig& cfg);
  /// Friction law of a candidate with normal law h (mindlin_proto_ plus the Hertz data).
  MindlinLaw pairMindlin(const HertzLaw& h) const;
  /// Rolling law of candidate (i, j) with tangential law m (rolling_resistance.hpp).
  MindlinLaw pairRollLaw(int i, int j, const MindlinLaw& m) const;
  /// m with the linear variant's k_n, k_t and zeta when the normal law is linear_spring_dashpot (else m).
  MindlinLaw linearFriction(MindlinLaw m, const HertzLaw& h) const;
  void buildFrictionSlots();
  /// Friction loads into F_, T_, slip rates into ydot (if given); tallies (if given); the friction roots of
  /// frictionRoots into roots (if given). system_friction.cpp
  void frictionLoads(double t, const double* y, double* ydot, FrictionTally* tally, double* roots = nullptr);
  /// Number of friction root functions: per set (stick/slip; hold/roll with rolling resistance) one per pair
  /// candidate and, with walls, two per particle.
  Index numFrictionRoots() const;
  void frictionJacobian(double t, const double* y, double* vals);
  template <int NP, int NW>  // AD sizes: pair 12 + fs_, wall 6 + fs_
  void frictionJacobianT(double t, const double* y, double* vals);
  /// The stick/slip (or hold/roll) flag of friction root r.
  char& frictionFlag(const RootId& r);
  void frictionRoots(double t, const double* y, double* g) const;
  void reanchorFriction(const double* y);
  /// Normal-law model from [contact] and the per-contact states (system_contacts.cpp).
  void buildNormalModel(const SystemConfig& cfg);
  void contactRoots(double t, const double* y, double* g) const;
  /// Overlap [m] and approach rate d(delta)/dt [m/s] of contact root r at y (rate: from v in the inertial mode,
  /// from the overdamped rates F / c in the quasi-static mode, computed by one rhs pass into rate_scratch_).
  std::pair<double, double> contactDeltaRate(const RootId& r, double t, const double* y, const double* ydot) const;
  /// Stick/slip root function of friction contact root r (hysteresis by the current flag).
  double frictionRoot(const RootId& r, double t, const double* y) const;
  /// Row scaling of particle p's (F, T) rows into its state rows (QS: 1/c, 1/2 W(g)/c_r; inertial 1/m, 1/I).
  Eigen::Matrix<double, 6, 6> rowScale(int p, const double* y) const;
  /// The Jacobian blocks of the intact bonds in [b0, b1) added into vals, their loads into F, T (per particle):
  /// jacobian()'s bond loop, one thread's share of it (reads the system only).
  void bondJacobian(int b0, int b1, const double* y, double* vals, Vec3* F, Vec3* T, bool freeze_internal) const;
  void resetLoads();
  template <class Tally>
  void accumulateLoads(double t, const double* y, double* ydot, Tally& tally);
  template <class Tally>
  void rhsPass(double t, const double* y, double* ydot, Tally& tally);
  template <class Tally>
  void quadraturesFromTally(double t, const Tally& tally, const double* y, double* q) const;

  // Multi-sphere clumps (system_clump.cpp; equations in models/rigid_body.hpp).
  void checkClumpConfig(const Agglomerate& a, const SystemConfig& cfg) const;
  void addClumpBody(const Clump& c, double rho, double Estar_pin, double Estar_plate, double zeta);
  void rebaseClumps(const double* y);
  /// Centre and velocity of wall contact k's sphere (inertial: from v, omega; quasi-static: from ydot if given).
  std::pair<Vec3, Vec3> wallSphere(int k, const double* y, const double* ydot) const;
  void clumpWallJacobian(double t, const double* y, double* vals);
  void clumpEulerRates(const double* y, double* ydot) const;
  void clumpEulerJacobian(const double* y, double* vals) const;

  SolverMode mode_;
  bool flow_ = false;  // the background flow is on (quasi-static, drag_frame = affine, walls)
  int D_;
  Index n_ = 0;
  double plate_z0_;
  PlateMotion plate_;
  PinInput pin_;
  // particles
  std::vector<long> ids_;
  std::vector<double> r_, m_, inertia_, c_, cr_;
  std::vector<Vec3> x0_;
  std::vector<HertzLaw> pin_law_, plate_law_;
  std::vector<char> prescribed_;                 // empty or per particle
  std::vector<Vec3> pv_, pw_, fext_, text_;      // prescribed (angular) velocities, external loads
  // bonds
  std::vector<int> bi_, bj_;
  std::vector<BondReference> ref_;
  std::vector<BondLaw> law_;
  std::vector<char> alive_;
  std::vector<char> retired_;  // per bond (empty: none), retireBondsWithin: intact, but out of the run
  std::vector<Index> woff_;
  std::vector<int> plastic_;  // elastic_plastic bonds (their yield / failure roots)
  // sphere–sphere contact candidates (bonded pairs are candidates once their bond is broken)
  std::vector<int> ci_, cj_, cbond_;
  std::vector<HertzLaw> pair_law_;
  std::vector<std::pair<int, int>> bonded_pairs_;  // (min, max) of every bond, sorted
  double estar_pp_ = 0, zeta_pp_ = 0;              // pair normal law constants (pairLaw)
  double skin_ = 0;                                // neighbour-list skin [m]
  std::vector<Vec3> x_built_;                      // positions at the last build
  double kt_ratio_ = 0;                             // linear_spring_dashpot friction: k_t / k_n
  MindlinLaw mindlin_proto_;                       // G*, mu, 1/tau_s of the pair friction (pairs copy Hertz data)
  // normal law of every contact and the discrete contact states (normal_contact.hpp)
  NormalContactModel ncm_;
  std::vector<ContactState> pin_cs_, plate_cs_, pair_cs_;
  mutable std::vector<double> rate_scratch_;  // rhs of the quasi-static thornton_ning switch roots
  // Hertz–Mindlin friction (empty without it): per pair candidate, per particle for pin and plate
  bool friction_ = false;
  Index fast_ = 0;                       // particle components + slip states
  Index pair_soff_ = 0, wall_soff_ = 0;  // first slip state of the pairs (fs_ each), of the walls (2 fs_ per particle)
  std::vector<MindlinLaw> pair_mindlin_, pin_mindlin_, plate_mindlin_;
  std::vector<TangentialReference> pair_tref_, pin_tref_, plate_tref_;
  std::vector<char> pair_stick_, pin_stick_, plate_stick_;
  // rolling resistance (empty without it): laws and hold (1) / roll (0) flags as the slip ones
  bool rolling_ = false;
  int fs_ = 2;                           // states per friction contact
  double mu_roll_ = 0;
  std::vector<MindlinLaw> pair_roll_, pin_roll_, plate_roll_;
  std::vector<char> pair_hold_, pin_hold_, plate_hold_;
  std::vector<char> touching_;  // per contact root (pin, plate per particle; pair candidates): flag of roots()
  double contactRoot(int slot, double delta_over_L) const;
  /// Sphere–sphere candidate k exerts a contact force: its bond (if any) is broken and neither end is removed.
  bool pairInteracts(int k) const {
    return !(cbond_[k] >= 0 && alive_[cbond_[k]]) && !isRemoved(ci_[k]) && !isRemoved(cj_[k]);
  }
  std::vector<char> removed_;  // per particle (empty: none removed), removeParticle
  int contactSlot(const RootId& r) const;
  std::vector<Index> fslots_;            // friction slots (system_friction.cpp)
  // machine compliance (rig_ < 0: rigid)
  Index rig_ = -1;
  RigLaw rig_law_;
  std::vector<Index> rig_col_slots_;     // per particle: (first row of p, column z_r)
  std::vector<Index> rig_row_slots_;     // per particle, 3: (row z_r, column x_p + k)
  Index rig_diag_slot_ = -1;
  double pin_fz_ = 0;                    // sum of the pin contact z forces of the last load pass [N]
  double bond_zeta_ = 0;                 // damping_ratio of the bond dashpots (0 quasi-static)
  double rebase_g2_ = 1.0;               // rebase when |g|^2 reaches this
  // Jacobian
  SparsePattern pattern_;
  std::vector<Index> slots_;        // per interaction, stride kSlotStride (bonds first, then pairs)
  std::vector<Index> diag_slots_;   // per particle, D entries
  std::vector<RootId> roots_;
  // clumps (clump_): per wall contact its body, sphere radius and arm c_m = R_ref s_m; per body I_ref, I_ref^-1
  bool clump_ = false;
  std::vector<int> mbody_;
  std::vector<double> mr_;
  std::vector<Vec3> marm_;
  std::vector<Mat3> Iref_, Iinv_;
  // scratch
  std::vector<Vec3> F_, T_;
  int assembly_threads_ = 1;
  std::vector<std::vector<double>> thread_vals_;      // per extra thread of the bond loop: its Jacobian values
  std::vector<std::vector<Vec3>> thread_F_, thread_T_;  // and its loads
};

/// Removes the loose, unloaded particles of sys at state y (System::looseUnloadedParticles; the rattlers of a
/// packing before the run); returns them.
std::vector<int> removeLooseParticles(System& sys, double t, const double* y, int max_fragment = 1);

}  // namespace ibond
