// A case file (TOML, read with toml++): what one ibond run computes. SI units throughout; every key
// carries its unit in its name. The full key list with defaults and ranges is in README.md ("Case file").
//
//   [agglomerate]  particles_csv / bonds_csv (paths relative to the case file), or [agglomerate.generate]
//   [material]     particle density and elastic constants (Hertz contacts, masses)
//   [bond]         model = "<name>" + that model's parameters (see `ibond models`)
//   [contact]      model = "<name>" + parameters, for sphere–pin, sphere–plate and sphere–sphere contacts
//   [pin] [plate]  geometry and elastic constants of the rig
//   [rig]          machine compliance and load-cell offset / drift
//   [[protocol]]   plate displacement segments (load / hold / unload)
//   [solver]       mode, tolerances, step limits, linear solver
//   [output]       sampling of the force–displacement curve
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/packing.hpp"
#include "core/placement.hpp"
#include "models/registry.hpp"
#include "solver/sparse_lu.hpp"

namespace ibond {

/// How the agglomerate is represented: bonded primary particles (BPM) or one rigid multi-sphere clump.
enum class Representation { Bonded, Multisphere };

struct AgglomerateInput {
  Representation representation = Representation::Bonded;
  std::optional<std::filesystem::path> clump_csv;  ///< multisphere: members x_m,y_m,z_m,radius_m
  int clump_spheres = 0;                           ///< multisphere: members filling the [agglomerate.generate] shape
  int clump_fill_grid = 32;                        ///< grid points along the longest axis of that fill
  std::optional<std::filesystem::path> particles_csv;  ///< absolute (resolved against the case file's folder)
  std::optional<std::filesystem::path> bonds_csv;      ///< absent: gap rule
  std::optional<PackingParams> generate;               ///< exactly one of particles_csv / generate
  double bond_gap_ratio = 0.05;        ///< gap rule: bond when gap < ratio (r_i + r_j)
  double bond_radius_ratio = 0.5;      ///< gap rule: R_b = ratio * min(r_i, r_j)
  double overlap_tolerance = 0.02;     ///< allowed initial overlap / min(r_i, r_j)
  std::optional<PlacementInput> placement;  ///< [agglomerate.placement] (core/placement.hpp)
};

struct MaterialInput {
  double density_kg_m3 = 3000;
  double youngs_modulus_Pa = 5e9;  ///< of the primary particles (Hertz contacts)
  double poisson_ratio = 0.25;
};

struct PinInput {
  double radius_m = 40e-6;
  double center_x_m = 0, center_y_m = 0;
  std::optional<double> top_z_m;  ///< absent: the lowest particle point min(z - r), i.e. first contact
  double youngs_modulus_Pa = 200e9;
  double poisson_ratio = 0.3;
};

struct PlateInput {
  double initial_gap_m = 0;  ///< plate face starts at max(z + r) + gap
  /// Before t = 0 the plate is lowered by this much and the agglomerate settles to static
  /// equilibrium (resting stably on the pin); the protocol starts from there (d(0) = preload - gap).
  double preload_displacement_m = 0;
  double youngs_modulus_Pa = 200e9;
  double poisson_ratio = 0.3;
};

/// [rig]: the test machine beyond its geometry (README "Test machine").
///   compliance_m_per_N  C_m of the pin / load-cell stack in series with the specimen (0 = rigid; quasi-static
///                       mode with hertz contacts only): the pin face yields by C_m F (models/machine_compliance.hpp)
///   force_offset_N, force_drift_N_per_s  the load cell: the recorded ("measured") force columns are the true
///                       force + offset + drift t; the true force has its own columns (io/outputs.hpp)
struct RigInput {
  double compliance_m_per_N = 0;
  double force_offset_N = 0;
  double force_drift_N_per_s = 0;
};

/// One protocol segment. Plate displacement d (positive downwards, i.e. compression) moves at
/// speed_m_per_s towards the target, or holds for hold_s.
struct SegmentInput {
  std::string name;
  double speed_m_per_s = 0;                 ///< > 0 for a moving segment
  std::optional<double> to_displacement_m;  ///< target plate displacement [m]
  std::optional<double> to_height_fraction; ///< target as a fraction of the agglomerate height
  std::optional<double> hold_s;             ///< a hold segment of this duration [s]
  int line = 0;                             ///< line in the case file (for later errors)
};

enum class SolverMode { QuasiStatic, Inertial };
/// Quasi-static mode: the frame the particle drag acts against (system.hpp). affine: the compression flow of the
/// plate over the pin, v_bg(z) = -v_plate (z - z_pin) / (z_plate - z_pin) e_z, so a body deforming with the plate
/// drags (and lags its equilibrium) only by its departure from that flow; rest: the laboratory frame.
enum class DragFrame { Affine, Rest };
/// Which SUNDIALS integrator: auto = IDAS in the quasi-static mode (slaved particle coordinates out of the error
/// test), CVODES in the inertial mode.
/// explicit = velocity-Verlet DEM stepping of the inertial mode (solver/explicit_integrator.hpp).
enum class IntegratorChoice { Auto, Cvode, Ida, Explicit };
/// What the event relaxation's pseudo-transient iteration accepts a step on and grows its pseudo-time step by
/// (relaxation.hpp): energy = the potential energy of the loads where they have one (System::hasPotential; else
/// as residual), residual = the WRMS residual alone.
enum class RelaxationMerit { Energy, Residual };

struct SolverInput {
  SolverMode mode = SolverMode::QuasiStatic;
  double rtol = 1e-6;
  double atol_position_m = 1e-12;
  double atol_angle_rad = 1e-7;
  double atol_velocity_m_per_s = 1e-9;     ///< inertial mode only
  double atol_angular_velocity_rad_per_s = 1e-3;
  double max_step_s = 1e-2;
  double relaxation_time_s = 1e-7;         ///< quasi-static mode: relaxation time of the stiffest bond mode
  DragFrame drag_frame = DragFrame::Affine;  ///< quasi-static mode: what the drag is relative to
  /// Largest BDF order of the implicit integrators; 0: automatic (bdfMaxOrder, simulation.hpp: 2 in the inertial
  /// mode at rtol >= 1e-3, where orders 3-5 created energy, else 5).
  int max_order = 0;
  IntegratorChoice integrator = IntegratorChoice::Auto;
  int max_newton_iterations = 0;           ///< per step attempt; 0: the SUNDIALS default (CVODES 3, IDAS 4), 20 on the quasi-static IDAS GMRES path
  bool relax_at_events = true;             ///< quasi-static mode: Newton relaxation after breakage
  bool relaxation_chord_steps = true;      ///< the relaxation keeps its factorisation while it converges fast
  RelaxationMerit relaxation_merit = RelaxationMerit::Energy;  ///< the relaxation's step acceptance (above)
  /// > 0: each event relaxation starts with a local phase on the components within this many steps of the matrix
  /// graph of those out of equilibrium, and converges on its step size (relaxation.hpp); 0: off
  int relaxation_local_layers = 0;
  /// Iterations an event relaxation may take before the state is handed, as far as it relaxed, to the integrator
  /// (simulation.cpp, topologyChange; README "Two formulations")
  int relaxation_max_iterations = 50;
  /// A particle without an intact bond (a rattler at the start, or freed by a breakage) leaves the simulation
  /// (system_loose.cpp); bonded representation, frictionless contact models only
  bool remove_loose_particles = false;
  /// With remove_loose_particles: the largest fragment (particles joined by intact bonds, bonded to no others) that
  /// leaves once it is unloaded, as a single loose particle does (system_loose.cpp); 1: single particles only
  int loose_fragment_max_particles = 1;
  /// amd | colamd | natural | metis (nested dissection, sundials_handles.cpp) | auto (metis for a factorised
  /// matrix of kMetisAutoEquations equations or more, amd below: solver/sparse_lu.hpp)
  std::string klu_ordering = "auto";
  /// klu | umfpack | auto (umfpack for a factorised matrix of kUmfpackAutoEquations equations or more): the sparse
  /// LU of every factorisation (solver/sparse_lu.hpp); umfpack takes klu_ordering amd | metis | auto
  std::string sparse_lu = "auto";
  /// The integrators' Newton systems with the Maxwell variables eliminated (Schur complement, solver/schur_lu.hpp)
  /// before that sparse LU, where their block is diagonal; false: the whole matrix is factorised
  bool schur_reduction = true;
  /// Threads of the Jacobian assembly's bond loop (System::jacobian), 1-8
  int assembly_threads = 2;
  SparseLu sparseLu(long equations) const { return chooseSparseLu(sparse_lu, klu_ordering, equations); }
  /// klu (direct) | gmres (KLU-preconditioned GMRES with the factorisation kept; IDAS and CVODES) | auto (gmres from
  /// kGmresAutoEquations equations on under IDAS, klu otherwise)
  std::string linear_solver = "auto";
  /// The GMRES path's preconditioner under IDAS: lu (the sparse LU of the kept Newton matrix) | symmetric (CHOLMOD
  /// on its symmetrised, row-scaled Schur complement: symmetric_preconditioner.hpp; where System::symmetrisable()
  /// and the Schur reduction is on, else lu) | auto (symmetric where it applies)
  std::string preconditioner = "auto";
  /// sphere–sphere contact candidates besides bonded pairs: the neighbour list of pairs with surface gap below the
  /// skin = ratio x mean particle radius, rebuilt when the two largest particle displacements add up to the skin
  /// (system_neighbours.cpp)
  double neighbour_skin_ratio = 0.5;
  long max_steps = 2000000;
  /// integrator = "explicit": S of the step h = S sqrt(m_min / K_max), K_max over bonds and current contacts
  double explicit_safety_factor = 0.1;
};

struct OutputInput {
  int samples_per_segment = 200;
  /// Particle snapshots for visualisation at this many evenly spaced times of each segment, plus the start (0: none;
  /// io/snapshots.hpp).
  int snapshots_per_segment = 0;
};

/// One value that replaces (or adds) a key of the case file before it is checked: `key` is "section.key"
/// ("rig.compliance_m_per_N", "bond.viscosity_Pa_s"). "bond.model" / "contact.model" switch the model; the keys of
/// that section that the new model does not have are then dropped (the others keep their values).
struct CaseOverride {
  std::string key;
  std::variant<double, std::string> value;
  std::string origin;  ///< who asked for it, for messages (e.g. "--effect viscosity=0.5")
};

struct Case {
  std::filesystem::path file;
  std::string title;
  AgglomerateInput agglomerate;
  MaterialInput material;
  ModelParams bond;     ///< resolved against the registry (kind "bond")
  ModelParams contact;  ///< resolved against the registry (kind "contact")
  PinInput pin;
  PlateInput plate;
  RigInput rig;
  std::vector<SegmentInput> protocol;
  SolverInput solver;
  OutputInput output;
  std::vector<CaseOverride> overrides;  ///< applied before the checks (readCase), e.g. by --effect
};

/// Reads and validates a case file. Throws InputError("<file>:<line>: <key>: <problem> (allowed ...)")
/// for a missing file, TOML syntax error, unknown key, missing required key, wrong type or a value out of range.
/// The overrides are applied to the file's TOML first and are checked like the file's own keys; a message about
/// an overridden key names the override's origin.
Case readCase(const std::filesystem::path& file, const std::vector<CaseOverride>& overrides = {});

}  // namespace ibond
