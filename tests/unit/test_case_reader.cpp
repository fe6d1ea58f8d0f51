// Case reader, model registry and agglomerate CSV I/O.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/errors.hpp"
#include "io/agglomerate_input.hpp"
#include "io/atomic_file.hpp"
#include "io/case.hpp"
#include "io/csv.hpp"
#include "models/registry.hpp"

namespace fs = std::filesystem;
using namespace ibond;

namespace {

const fs::path kInput = fs::path(IBOND_SOURCE_DIR) / "tests" / "input";

/// A fresh scratch directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("ibond_test_") + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() { fs::remove_all(dir_); }
  const fs::path& path() const { return dir_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

 private:
  fs::path dir_;
};

/// The InputError message of f(), or "" when it does not throw.
template <class F>
std::string inputError(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kMinimalCase = R"(
[agglomerate]
particles_csv = "p.csv"

[bond]
model = "elastic"

[[protocol]]
speed_m_per_s = 1e-3
to_height_fraction = 0.3
)";

}  // namespace

TEST(CaseReader, ValidSmallReferenceCase) {
  const Case c = readCase(kInput / "valid_small.toml");
  EXPECT_EQ(c.title, "valid small: 4-particle chain");
  ASSERT_TRUE(c.agglomerate.particles_csv);
  EXPECT_EQ(*c.agglomerate.particles_csv, (fs::absolute(kInput) / "small_particles.csv").lexically_normal());
  EXPECT_DOUBLE_EQ(c.material.density_kg_m3, 2500);
  EXPECT_EQ(c.bond.model, "maxwell");
  EXPECT_DOUBLE_EQ(c.bond["youngs_modulus_Pa"], 2e9);
  EXPECT_DOUBLE_EQ(c.bond["viscosity_Pa_s"], 1e7);
  EXPECT_DOUBLE_EQ(c.bond["poisson_ratio"], 0.25);  // default
  EXPECT_EQ(c.contact.model, "hertz");
  ASSERT_EQ(c.protocol.size(), 3u);
  EXPECT_EQ(c.protocol[1].name, "hold");
  EXPECT_DOUBLE_EQ(*c.protocol[1].hold_s, 1e-3);
  EXPECT_FALSE(c.protocol[2].hold_s);
  EXPECT_DOUBLE_EQ(*c.protocol[2].to_displacement_m, 0);
  EXPECT_GT(c.protocol[0].line, 0);
  EXPECT_LT(c.protocol[0].line, c.protocol[1].line);
  EXPECT_EQ(c.output.samples_per_segment, 50);

  AgglomerateReport report;
  const Agglomerate a = loadAgglomerate(c, &report);
  EXPECT_EQ(a.particles.size(), 4u);
  ASSERT_EQ(a.bonds.size(), 3u);
  EXPECT_EQ(a.bonds[2].i, 2);
  EXPECT_EQ(a.bonds[2].j, 3);
  EXPECT_FALSE(report.gap_rule_bonds);
  EXPECT_DOUBLE_EQ(agglomerateHeight(a), 5e-6);
}

TEST(CaseReader, MinimalCaseGetsDefaults) {
  TempDir dir;
  const fs::path file = dir.write("case.toml", kMinimalCase);
  const Case c = readCase(file);
  EXPECT_EQ(c.title, "");
  EXPECT_EQ(*c.agglomerate.particles_csv, (dir.path() / "p.csv").lexically_normal());
  EXPECT_FALSE(c.agglomerate.bonds_csv);
  EXPECT_FALSE(c.agglomerate.generate);
  EXPECT_DOUBLE_EQ(c.agglomerate.overlap_tolerance, 0.02);
  EXPECT_DOUBLE_EQ(c.material.poisson_ratio, 0.25);
  EXPECT_EQ(c.bond.model, "elastic");
  EXPECT_DOUBLE_EQ(c.bond["tensile_strength_Pa"], 5e7);
  EXPECT_EQ(c.contact.model, "hertz");
  EXPECT_DOUBLE_EQ(c.contact["damping_ratio"], 0.3);
  EXPECT_FALSE(c.pin.top_z_m);
  EXPECT_DOUBLE_EQ(c.pin.radius_m, 40e-6);
  EXPECT_EQ(c.solver.mode, SolverMode::QuasiStatic);
  EXPECT_EQ(c.solver.klu_ordering, "auto");
  EXPECT_EQ(c.solver.max_order, 0);  // automatic (bdfMaxOrder)
  EXPECT_EQ(c.solver.max_steps, 2000000);
  ASSERT_EQ(c.protocol.size(), 1u);
  EXPECT_EQ(c.protocol[0].name, "segment 1");
  EXPECT_DOUBLE_EQ(c.protocol[0].speed_m_per_s, 1e-3);
  EXPECT_DOUBLE_EQ(*c.protocol[0].to_height_fraction, 0.3);
  EXPECT_EQ(c.protocol[0].line, 8);
}

TEST(CaseReader, GenerateSectionAndIntegersForReals) {
  TempDir dir;
  const Case c = readCase(dir.write("case.toml", R"(
[agglomerate.generate]
shape = "ellipsoid"
semi_axes_m = [30e-6, 20e-6, 2e-5]
count = 50
seed = 7

[bond]
model = "maxwell"
tau_twist_s = inf
youngs_modulus_Pa = 3000000000

[solver]
mode = "inertial"
klu_ordering = "colamd"
relax_at_events = false

[[protocol]]
hold_s = 1
)"));
  ASSERT_TRUE(c.agglomerate.generate);
  EXPECT_EQ(c.agglomerate.generate->shape, PackingShape::Ellipsoid);
  EXPECT_DOUBLE_EQ(c.agglomerate.generate->semi_axes.y(), 20e-6);
  EXPECT_EQ(c.agglomerate.generate->count, 50);
  EXPECT_EQ(c.agglomerate.generate->seed, 7u);
  EXPECT_TRUE(std::isinf(c.bond["tau_twist_s"]));
  EXPECT_DOUBLE_EQ(c.bond["youngs_modulus_Pa"], 3e9);
  EXPECT_EQ(c.solver.mode, SolverMode::Inertial);
  EXPECT_EQ(c.solver.klu_ordering, "colamd");
  EXPECT_FALSE(c.solver.relax_at_events);
  EXPECT_DOUBLE_EQ(*c.protocol[0].hold_s, 1.0);
}

TEST(CaseReader, KelvinVoigtAndBurgersBondSections) {
  TempDir dir;
  auto read = [&](const std::string& bond) {
    return readCase(dir.write("c.toml", "[agglomerate]\nparticles_csv = \"p.csv\"\n\n[bond]\n" + bond +
                                            "\n[[protocol]]\nhold_s = 1\n"));
  };
  const Case kv = read("model = \"kelvin_voigt\"\nviscosity_Pa_s = 2e8\ninstantaneous_stiffness_ratio = 50\n");
  EXPECT_EQ(kv.bond.model, "kelvin_voigt");
  EXPECT_DOUBLE_EQ(kv.bond["instantaneous_stiffness_ratio"], 50);
  EXPECT_DOUBLE_EQ(kv.bond["viscosity_Pa_s"], 2e8);
  EXPECT_DOUBLE_EQ(read("model = \"kelvin_voigt\"\n").bond["instantaneous_stiffness_ratio"], 100);  // default
  const Case bu = read("model = \"burgers\"\nkelvin_modulus_ratio = 0.5\nkelvin_viscosity_Pa_s = 3e7\ntau_shear_s = 2\n");
  EXPECT_EQ(bu.bond.model, "burgers");
  EXPECT_DOUBLE_EQ(bu.bond["kelvin_modulus_ratio"], 0.5);
  EXPECT_DOUBLE_EQ(bu.bond["kelvin_viscosity_Pa_s"], 3e7);
  EXPECT_DOUBLE_EQ(bu.bond["tau_shear_s"], 2);
  EXPECT_TRUE(std::isinf(read("model = \"burgers\"\nkelvin_viscosity_Pa_s = inf\n").bond["kelvin_viscosity_Pa_s"]));
  const std::string f = (dir.path() / "c.toml").string();
  EXPECT_EQ(inputError([&] { read("model = \"kelvin_voigt\"\ninstantaneous_stiffness_ratio = 0\n"); }),
            f + ":6: bond: instantaneous_stiffness_ratio: 0 is out of range for model 'kelvin_voigt' (allowed: (0, inf))");
  EXPECT_EQ(inputError([&] { read("model = \"burgers\"\nkelvin_modulus_ratio = inf\n"); }),
            f + ":6: bond: kelvin_modulus_ratio: inf is out of range for model 'burgers' (allowed: (0, inf))");
  EXPECT_EQ(inputError([&] { read("model = \"burgers\"\nkelvin_viscosity_Pa_s = 0\n"); }),
            f + ":6: bond: kelvin_viscosity_Pa_s: 0 is out of range for model 'burgers' (allowed: (0, inf] Pa s)");
  EXPECT_EQ(inputError([&] { read("model = \"kelvin_voigt\"\nkelvin_modulus_ratio = 1\n"); }).find(
                f + ":6: bond: unknown key 'kelvin_modulus_ratio' for model 'kelvin_voigt'"),
            0u);
}

TEST(CaseReader, ErrorsNameFileLineKeyAndRange) {
  TempDir dir;
  auto err = [&](const std::string& extra) {
    const fs::path f = dir.write("c.toml", kMinimalCase + extra);
    return inputError([&] { readCase(f); });
  };
  const std::string f = (dir.path() / "c.toml").string();
  EXPECT_EQ(err("[material]\npoisson_ratio = 0.7\n"),
            f + ":12: material.poisson_ratio: 0.7 is out of range (allowed: (-1, 0.5))");
  EXPECT_EQ(err("[solver]\nrtol = \"small\"\n"),
            f + ":12: solver.rtol: expected a number, got a string (allowed: (0, 1))");
  EXPECT_EQ(err("[solver]\nmax_order = 2.0\n"),
            f + ":12: solver.max_order: expected an integer, got a floating-point number (allowed: [0, 5])");
  EXPECT_EQ(err("[pin]\nradius_m = nan\n"), f + ":12: pin.radius_m: nan is not a number (allowed: (0, inf) m)");
  EXPECT_EQ(err("[pin]\nradius_m = inf\n"), f + ":12: pin.radius_m: inf is not finite (allowed: (0, inf) m)");
  EXPECT_EQ(err("[solver]\n\nfoo = 1\n"), f + ":13: solver.foo: unknown key (allowed: mode, rtol, atol_position_m, "
                                               "atol_angle_rad, atol_velocity_m_per_s, atol_angular_velocity_rad_per_s, "
                                               "max_step_s, relaxation_time_s, drag_frame, max_order, integrator, "
                                               "max_newton_iterations, relax_at_events, relaxation_chord_steps, relaxation_merit, relaxation_local_layers, "
                                               "relaxation_max_iterations, "
                                               "remove_loose_particles, loose_fragment_max_particles, "
                                               "klu_ordering, linear_solver, sparse_lu, preconditioner, schur_reduction, assembly_threads, neighbour_skin_ratio, "
            "max_steps, explicit_safety_factor)");
  EXPECT_EQ(err("[contact]\nmodel = \"hertz\"\nstiffness = 1\n"),
            f + ":13: contact: unknown key 'stiffness' for model 'hertz' (allowed: damping_ratio, restitution_coefficient, "
                "liquid_bridge_volume_m3, liquid_surface_tension_N_per_m, liquid_contact_angle_rad)");
  EXPECT_EQ(err("[contact]\nmodel = \"dry\"\n"),
            f + ":12: contact.model: unknown contact model 'dry' (allowed: hertz, hertz_mindlin, linear_spring_dashpot, "
                "dmt, jkr, thornton_ning)");
  EXPECT_EQ(err("[contact]\ndamping_ratio = -1\n"),
            f + ":12: contact: damping_ratio: -1 is out of range for model 'hertz' (allowed: [0, 100])");
  EXPECT_EQ(err("[[protocol]]\nspeed_m_per_s = 1\nto_displacement_m = 1e-6\nhold_s = 2\n"),
            f + ":11: protocol[2]: more than one target; give exactly one of to_displacement_m, "
                "to_height_fraction, hold_s");
  EXPECT_EQ(err("[[protocol]]\nto_displacement_m = 1e-6\n"),
            f + ":11: protocol[2].speed_m_per_s: missing, required for a moving segment (allowed: (0, inf) m/s)");
  EXPECT_EQ(inputError([&] { readCase(dir.write("c.toml", "colour = \"red\"\n" + kMinimalCase)); }),
            f + ":1: colour: unknown key (allowed: title, agglomerate, material, bond, contact, pin, plate, "
                "rig, protocol, solver, output)");
  EXPECT_EQ(inputError([&] { readCase(dir.write("c.toml", "[bond]\nmodel = 'elastic'\n[[protocol]]\nhold_s = 1\n")); }),
            f + ":1: agglomerate: missing section [agglomerate]");
  const std::string syntax = inputError([&] { readCase(dir.write("c.toml", "[bond]\nmodel = \n")); });
  EXPECT_EQ(syntax.rfind(f + ":2:", 0), 0u) << syntax;  // file:line:column
  EXPECT_NE(syntax.find(": TOML syntax error: "), std::string::npos) << syntax;
  EXPECT_EQ(inputError([&] { readCase(dir.path() / "nope.toml"); }),
            (dir.path() / "nope.toml").string() + ": cannot open case file (No such file or directory)");
}

TEST(ModelRegistry, ResolveFillsDefaultsAndChecks) {
  const ModelSpec* maxwell = findModel("bond", "maxwell");
  ASSERT_NE(maxwell, nullptr);
  EXPECT_EQ(findModel("contact", "maxwell"), nullptr);
  EXPECT_EQ(modelNames("bond"), "maxwell, elastic, zener, elastic_plastic, kelvin_voigt, burgers, yade_cohfrict");
  EXPECT_EQ(modelNames("contact"), "hertz, hertz_mindlin, linear_spring_dashpot, dmt, jkr, thornton_ning");

  const ModelParams p = resolveModelParams(*maxwell, {{"viscosity_Pa_s", 2e8}}, "here");
  EXPECT_EQ(p.model, "maxwell");
  EXPECT_DOUBLE_EQ(p["viscosity_Pa_s"], 2e8);
  EXPECT_DOUBLE_EQ(p["youngs_modulus_Pa"], 5e9);
  EXPECT_DOUBLE_EQ(p["tau_bending_s"], 0);
  EXPECT_EQ(p.values.size(), maxwell->params.size());
  EXPECT_THROW(p["nonsense"], std::out_of_range);

  EXPECT_EQ(inputError([&] { resolveModelParams(*maxwell, {{"visc", 1}}, "f.toml:3: bond"); }),
            "f.toml:3: bond: unknown key 'visc' for model 'maxwell' (allowed: youngs_modulus_Pa, poisson_ratio, "
            "tensile_strength_Pa, shear_strength_Pa, damping_ratio, strength_weibull_modulus, strength_seed, "
            "viscosity_Pa_s, tau_normal_s, tau_shear_s, tau_twist_s, tau_bending_s)");
  EXPECT_EQ(inputError([&] { resolveModelParams(*maxwell, {{"youngs_modulus_Pa", 0}}, "w"); }),
            "w: youngs_modulus_Pa: 0 is out of range for model 'maxwell' (allowed: (0, 1e+13] Pa)");
  EXPECT_EQ(inputError([&] { resolveModelParams(*maxwell, {{"poisson_ratio", NAN}}, "w"); }),
            "w: poisson_ratio: nan is not a number (allowed: (-1, 0.5])");
  EXPECT_EQ(inputError([&] { resolveModelParams(*maxwell, {{"tau_shear_s", INFINITY}}, "w"); }), "");

  ModelSpec with_required{"bond", "test", "a test model", {{"k_N_per_m", "N/m", kRequired, 0, 10, false, "stiffness"}}};
  EXPECT_EQ(inputError([&] { resolveModelParams(with_required, {}, "w"); }),
            "w: k_N_per_m: missing, required by model 'test' (stiffness) (allowed: [0, 10] N/m)");

  const std::string table = formatModelTable();
  for (const char* s : {"bond model \"maxwell\"", "bond model \"elastic\"", "contact model \"hertz\"", "tau_twist_s",
                        "(0, inf]", "bond model \"zener\"", "bond model \"elastic_plastic\"", "relaxed_modulus_ratio",
                        "yield_stress_Pa", "shear_yield_stress_Pa", "plastic_regularisation_time_s",
                        "failure_plastic_strain", "strength_weibull_modulus", "strength_seed",
                        "bond model \"kelvin_voigt\"", "instantaneous_stiffness_ratio", "bond model \"burgers\"",
                        "kelvin_modulus_ratio", "kelvin_viscosity_Pa_s"})
    EXPECT_NE(table.find(s), std::string::npos) << s;
  // (0, inf): an open upper end rejects inf
  const ModelSpec* zener = findModel("bond", "zener");
  ASSERT_NE(zener, nullptr);
  EXPECT_EQ(inputError([&] { resolveModelParams(*zener, {{"relaxed_modulus_ratio", INFINITY}}, "w"); }),
            "w: relaxed_modulus_ratio: inf is out of range for model 'zener' (allowed: (0, inf))");
  EXPECT_EQ(inputError([&] { resolveModelParams(*zener, {{"relaxed_modulus_ratio", 1e300}}, "w"); }), "");
}

TEST(AgglomerateCsv, RoundTripThroughAtomicWriter) {
  TempDir dir;
  Agglomerate a;
  for (int k = 0; k < 5; ++k)
    a.particles.push_back({10L + k, Vec3(k * 3.1e-6 + 1.0 / 3.0 * 1e-7, -k * 1e-7, std::sqrt(2.0) * 1e-6),
                           1e-6 * (1 + 0.1 * k) + 1e-22});
  a.bonds = {{0, 1, 0.4e-6}, {1, 2, 1.0 / 3.0 * 1e-6}, {4, 3, 0.5e-6}};
  writeFileAtomic(dir.path() / "p.csv", particlesCsvText(a.particles));
  writeFileAtomic(dir.path() / "b.csv", bondsCsvText(a));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();

  const auto particles = readParticlesCsv(dir.path() / "p.csv");
  ASSERT_EQ(particles.size(), a.particles.size());
  for (std::size_t k = 0; k < particles.size(); ++k) {
    EXPECT_EQ(particles[k].id, a.particles[k].id);
    EXPECT_EQ(particles[k].x, a.particles[k].x);  // exact: {:.17g}
    EXPECT_EQ(particles[k].radius, a.particles[k].radius);
  }
  const auto bonds = readBondsCsv(dir.path() / "b.csv", particles);
  ASSERT_EQ(bonds.size(), a.bonds.size());
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    EXPECT_EQ(bonds[k].i, a.bonds[k].i);
    EXPECT_EQ(bonds[k].j, a.bonds[k].j);
    EXPECT_EQ(bonds[k].radius, a.bonds[k].radius);
  }
  EXPECT_NO_THROW(validateAgglomerate({particles, bonds, {}}, 0.0, "x"));

  writeCsvAtomic(dir.path() / "t.csv", "a,b", {{1.0 / 3.0, 2}, {-0.0, 1e300}});
  std::ifstream in(dir.path() / "t.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "a,b\n0.33333333333333331,2\n-0,1.0000000000000001e+300\n");

  EXPECT_THROW(writeFileAtomic(dir.path() / "missing_dir" / "x.csv", "x"), std::runtime_error);
}

TEST(AgglomerateCsv, ErrorsNameFileLineAndColumn) {
  TempDir dir;
  auto particles = [&](const std::string& text) {
    const fs::path f = dir.write("p.csv", text);
    return inputError([&] { readParticlesCsv(f); });
  };
  const std::string p = (dir.path() / "p.csv").string();
  EXPECT_EQ(particles("radius_m , z_m,y_m,x_m,id,colour\n1,0,0,0,1,red\n"), "");  // any order, extra columns
  EXPECT_EQ(particles("id,x_m,y_m,z_m\n"),
            p + ":1: missing column 'radius_m' (the header must contain id,x_m,y_m,z_m,radius_m in any order)");
  EXPECT_EQ(particles(""), p + ": empty file (expected a header line id,x_m,y_m,z_m,radius_m)");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n"), p + ": no particles (only a header)");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n\n1,0,0,1\n"), p + ":3: expected 5 fields as in the header, got 4");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n1,0,abc,0,1\n"), p + ":2: y_m: 'abc' is not a number");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n1,0,0,nan,1\n"), p + ":2: z_m: 'nan' is not finite");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n1.5,0,0,0,1\n"), p + ":2: id: '1.5' is not an integer id");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n1,0,0,0,0\n"), p + ":2: radius_m: 0 must be > 0 (allowed: (0, inf) m)");
  EXPECT_EQ(particles("id,x_m,y_m,z_m,radius_m\n1,0,0,0,1\n# comment\n1,3,0,0,1\n"),
            p + ":4: id: duplicate particle id 1 (first on line 2)");
  EXPECT_EQ(inputError([&] { readParticlesCsv(dir.path() / "none.csv"); }),
            (dir.path() / "none.csv").string() + ": cannot open particles file (no such file)");

  const std::vector<Particle> ps{{1, Vec3(0, 0, 0), 1.0}, {2, Vec3(2, 0, 0), 0.5}, {3, Vec3(0, 2, 0), 1.0}};
  auto bonds = [&](const std::string& text) {
    const fs::path f = dir.write("b.csv", text);
    return inputError([&] { readBondsCsv(f, ps); });
  };
  const std::string b = (dir.path() / "b.csv").string();
  EXPECT_EQ(bonds("i,j,radius_m\n"), "");
  EXPECT_EQ(bonds("i,j,radius_m\n1,4,0.1\n"), b + ":2: j: no particle with id 4");
  EXPECT_EQ(bonds("i,j,radius_m\n2,2,0.1\n"), b + ":2: i, j: self-bond of particle 2");
  EXPECT_EQ(bonds("i,j,radius_m\n1,2,0.1\n2,1,0.2\n"), b + ":3: duplicate bond between particles 2 and 1 (first on line 2)");
  EXPECT_EQ(bonds("i,j,radius_m\n1,2,0.6\n"),
            b + ":2: radius_m: 0.6 is larger than min(r_i, r_j) for the bond of particles 1 and 2 "
                "(allowed: (0, 0.5] m, i.e. up to min(r_i, r_j))");

  Agglomerate overlap{{{7, Vec3(0, 0, 0), 1.0}, {8, Vec3(1.9, 0, 0), 1.0}, {9, Vec3(4, 0, 0), 1.0}}, {}, {}};
  EXPECT_EQ(inputError([&] { validateAgglomerate(overlap, 0.2, "w"); }), "");
  EXPECT_EQ(inputError([&] { validateAgglomerate(overlap, 0.05, "w"); }),
            "w: particles 7 and 8 overlap by 0.1 m = 0.1 min(r_i, r_j) (allowed: agglomerate.overlap_tolerance = "
            "0.05); 1 pair(s) overlap more than allowed");
  EXPECT_EQ(inputError([&] { validateAgglomerate({}, 0.05, "w"); }), "w: empty agglomerate (no particles)");
}
