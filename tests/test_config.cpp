// Scene files: defaults, units, overrides, and errors that name file, line and key.
#include <gtest/gtest.h>

#include <cmath>

#include <unistd.h>
#include <cstdio>
#include <fstream>

#include "config/scene.h"
#include "config/scene_mesh.h"
#include "geometry/totals.h"
#include "mesh/mesh_io.h"
#include "util/error.h"

using namespace rbc;

namespace {

std::string write_scene(const std::string& name, const std::string& text) {
  // Per process: ctest runs each case in its own process, in parallel.
  const std::string p = ::testing::TempDir() + "rbc_" + name + "_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(p) << text;
  return p;
}

std::string refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const std::string p = write_scene("refused", text);
  try {
    config::load_scene(p, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreTheTableIIIBoldValues) {
  const auto s = config::default_scene();
  EXPECT_EQ(s.model.ks, 600);
  EXPECT_EQ(s.model.kb, 48);
  EXPECT_EQ(s.model.ka, 2.4e4);
  EXPECT_EQ(s.model.kad, 180);
  EXPECT_EQ(s.model.kad_prime, 180);
  EXPECT_EQ(s.model.alpha_L, 0.2);
  EXPECT_EQ(s.model.beta_U, 15);
  EXPECT_EQ(s.model.n, 2);
  EXPECT_EQ(s.model.V0, 93.48);
  EXPECT_EQ(s.model.dA0_prime, 0.259);
  for (auto prop :
       {energy::Property::Spring, energy::Property::Bending, energy::Property::LocalArea, energy::Property::TotalArea,
        energy::Property::Volume, energy::Property::Ddad, energy::Property::Diad})
    EXPECT_EQ(s.model.law_of(prop), energy::LawKind::Barrier);  // the paper's seven, nonlinear
}

TEST(Config, DiscocyteSceneIsThePaperDefaultSet) {
  const auto file = config::load_scene(std::string(RBC_SOURCE_DIR) + "/configs/discocyte.toml");
  auto def = config::default_scene();
  def.name = file.name;
  // Every resolved value of the scene file equals the built-in default.
  EXPECT_EQ(config::to_toml(file, false), config::to_toml(def, false));
}

TEST(Config, SIUnitsAreConvertedAndRecorded) {
  const auto s = config::load_scene(write_scene("si",
                                                "units = \"SI\"\n[moduli]\nks = 2.5e-6\nkv = 100.0\n"
                                                "[targets]\nA0 = 140e-12\ndA0 = 0.17e-12\n"));
  EXPECT_NEAR(s.model.ks, 603.573153, 1e-5);
  EXPECT_NEAR(s.model.kv, 100.0 / 4.142e-3, 1e-6);
  EXPECT_NEAR(s.model.A0, 140, 1e-9);
  EXPECT_NEAR(s.model.dA0, 0.17, 1e-12);
  EXPECT_NE(config::to_toml(s, false).find("ks = 603.57"), std::string::npos);
}

TEST(Config, OverridesApplyOnTopAndAreNamedInErrors) {
  const std::string p = write_scene("ov", "[mesh]\nlevel = 3\n");
  const auto s = config::load_scene(p, {"mesh.level=5", "model.bending_scale=pi", "terms.diad=off"});
  EXPECT_EQ(s.mesh.shape.level, 5);
  EXPECT_EQ(s.model.bending_scale, energy::BendingScale::Pi);
  EXPECT_EQ(s.model.law_of(energy::Property::Diad), energy::LawKind::Off);
  EXPECT_NE(refusal("", {"moduli.kb=-1"}).find("--set moduli.kb: key 'moduli.kb'"), std::string::npos);
}

TEST(Config, ResolvedTomlReadsBackToTheSameScene) {
  const auto s = config::default_scene({"mesh.level=3", "model.n=3", "moduli.ks=1234.5"});
  const auto back = config::load_scene(write_scene("back", config::to_toml(s, false)));
  EXPECT_EQ(config::to_toml(back, false), config::to_toml(s, false));
}

// targets.reduced_volume sets V0 from A0; the resolved file, which carries both, reads back.
TEST(Config, ReducedVolumeTargetSetsV0AndReadsBack) {
  const auto s = config::load_scene(std::string(RBC_SOURCE_DIR) + "/configs/vesicle/oblate_v060.toml");
  const double R0 = std::sqrt(140 / (4 * M_PI));
  EXPECT_NEAR(s.model.V0, 0.6 * 4 * M_PI / 3 * R0 * R0 * R0, 1e-12);
  const auto back = config::load_scene(write_scene("rv", config::to_toml(s, false)));
  EXPECT_EQ(back.model.V0, s.model.V0);
  EXPECT_EQ(config::to_toml(back, false), config::to_toml(s, false));
}

// auto: the vertex form without in-plane elasticity, [T]'s dihedral form with it; written resolved.
TEST(Config, BendingDiscretisationFollowsTheInPlaneTerms) {
  using energy::BendingDiscretisation;
  const auto vesicle = config::load_scene(std::string(RBC_SOURCE_DIR) + "/configs/vesicle/prolate_v080.toml");
  EXPECT_EQ(vesicle.model.bending_discretisation, BendingDiscretisation::Vertex);
  EXPECT_NE(config::to_toml(vesicle, false).find("bending_discretisation = \"vertex\""), std::string::npos);
  const auto rbc = config::load_scene(std::string(RBC_SOURCE_DIR) + "/configs/discocyte.toml");
  EXPECT_EQ(rbc.model.bending_discretisation, BendingDiscretisation::Dihedral);
  const auto springs_only = config::default_scene({"terms.local_area=off"});
  EXPECT_EQ(springs_only.model.bending_discretisation, BendingDiscretisation::Dihedral);
  const auto forced = config::load_scene(std::string(RBC_SOURCE_DIR) + "/configs/vesicle/prolate_v080.toml",
                                         {"model.bending_discretisation=dihedral"});
  EXPECT_EQ(forced.model.bending_discretisation, BendingDiscretisation::Dihedral);
}

struct Refusal {
  std::string text, needle;
};

class ConfigRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(ConfigRefuses, WithFileLineAndKey) {
  const std::string msg = refusal(GetParam().text);
  EXPECT_NE(msg.find(GetParam().needle), std::string::npos) << "message: " << msg;
  EXPECT_NE(msg.find("rbc_refused_"), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    BadScenes, ConfigRefuses,
    ::testing::Values(
        Refusal{"[moduli]\nks = 600\nkss = 1\n", ":3: key 'moduli.kss': unknown key"},
        Refusal{"[modul]\nks = 600\n", ":1: key 'modul': unknown key (did you mean 'moduli'?)"},
        Refusal{"[moduli]\nkb = \"48\"\n",
                ":2: key 'moduli.kb': expected a number or a number with one of the units ε"},
        Refusal{"[load]\nforce = \"50 pounds\"\n",
                ":2: key 'load.force': expected a number or a number with one of the units ε/µm, eps/um, N, pN"},
        Refusal{"[load]\naxis = [0, 0, 0]\n", ":2: key 'load.axis': a direction needs a finite, non-zero vector"},
        Refusal{"[load]\npatch_fraction = 0.6\n",
                ":2: key 'load.patch_fraction': value 0.6 (simulation units) outside (0.0, 0.5]"},
        Refusal{"[mesh]\nlevel = 2.5\n", ":2: key 'mesh.level': expected an integer"},
        Refusal{"[mesh]\nlevel = 9\n", "key 'mesh.level': value 9 outside [1, 7]"},
        Refusal{"[limits]\nalpha_L = 1.0\n", ":2: key 'limits.alpha_L': alpha_L = 1.0"},
        Refusal{"[limits]\nalpha_U = 1.0\n", ":2: key 'limits.alpha_U'"},
        Refusal{"[limits]\nbeta_L = 1.2\n", ":2: key 'limits.beta_L'"},
        Refusal{"[limits]\nbeta_U = 0.5\n", ":2: key 'limits.beta_U'"},
        Refusal{"[targets]\nV0 = 200.0\n", ":2: key 'targets.V0': V0 = 200"},
        Refusal{"[targets]\ndA0 = 0.0\n", ":2: key 'targets.dA0': the nonlinear DDAD term needs dA0 > 0"},
        Refusal{"[moduli]\nkb = 0.0\n", ":2: key 'moduli.kb': bending modulus kb must be > 0"},
        Refusal{"[moduli]\nks = -600.0\n", ":2: key 'moduli.ks'"},
        Refusal{"[moduli]\nkv = -1.0\n", ":2: key 'moduli.kv'"},
        Refusal{"[model]\nn = 0\n", ":2: key 'model.n': value 0 outside [1, 12]"},
        Refusal{"[model]\nbending_scale = \"3pi\"\n", "'3pi' is not one of 2pi | pi"},
        Refusal{"[terms]\nspring = \"maybe\"\n", "key 'terms.spring'"}, Refusal{"units = \"cgs\"\n", ":1: key 'units'"},
        Refusal{"[moduli\nks = 1\n", ":1"},
        Refusal{"[mesh]\nsource = \"file\"\n", "mesh.source = \"file\" needs mesh.file"},
        Refusal{"[terms]\nspring = \"off\"\nbending = \"off\"\nlocal_area = \"off\"\ntotal_area = \"off\"\n"
                "volume = \"off\"\nddad = \"off\"\ndiad = \"off\"\n",
                ":1: key 'terms': every term is off: the scene has no energy to minimise"},
        Refusal{"[targets]\nV0 = 90.0\nreduced_volume = 0.6\n",
                ":2: key 'targets.V0': give targets.V0 or targets.reduced_volume, not both"},
        Refusal{"[model]\nbending_discretisation = \"vertex\"\n",
                "key 'terms.bending': the vertex bending discretisation (model.bending_discretisation = \"vertex\") "
                "has the classic (Helfrich) law only"}),
    [](const auto& param_info) { return "case" + std::to_string(param_info.index); });

TEST(Config, LoadSectionSwitchesTheLoadOnWithForcesInAnyUnit) {
  using energy::Property;
  EXPECT_FALSE(config::default_scene().model.on(Property::Load));  // off unless a scene names it
  const auto pn = config::default_scene({"load.force=\"50 pN\"", "load.axis=[0, 3, 4]"});
  EXPECT_TRUE(pn.model.on(Property::Load));
  EXPECT_NEAR(pn.model.load_force, 50e-12 / 4.142e-15, 1e-9);  // 1 pN = 1e-12 N / (4.142e-21 J / 1 µm)
  EXPECT_DOUBLE_EQ(pn.model.load_axis[1], 0.6);
  EXPECT_DOUBLE_EQ(pn.model.load_axis[2], 0.8);
  EXPECT_NEAR(config::default_scene({"units=\"SI\"", "load.force=5e-11"}).model.load_force, 50e-12 / 4.142e-15, 1e-9);
  EXPECT_NEAR(config::default_scene({"load.force=\"12071.5 eps/um\""}).model.load_force, 12071.5, 1e-9);
  EXPECT_FALSE(config::default_scene({"load.force=100.0", "terms.load=off"}).model.on(Property::Load));
  // The resolved config (config.toml of a run) reads back to the same load, on or off.
  for (const auto& s : {pn, config::default_scene()}) {
    const std::string path = "/tmp/rbc_resolved_" + std::to_string(getpid()) + ".toml";
    std::ofstream(path) << config::to_toml(s, false);
    const auto back = config::load_scene(path);
    EXPECT_EQ(back.model.on(Property::Load), s.model.on(Property::Load));
    EXPECT_DOUBLE_EQ(back.model.load_force, s.model.load_force);
    std::remove(path.c_str());
  }
}

TEST(Config, ClassicAdeTermsAcceptZeroTarget) {
  // ΔA0 = 0 is meaningful for the quadratic (classic) ADE term; only the barrier needs ΔA0 > 0.
  EXPECT_EQ(refusal("[model]\nform = \"classic\"\n[targets]\ndA0 = 0.0\n"), "");
}

// The cup start: a unit sphere folded at height h loses twice the cap above h, so its reduced
// volume is 1 − (1 − h)²(2 + h)/2 (continuum); the mesh's is within 0.02 of that, the area is the
// reference's, and the folded cap stays inside (build_meshes refuses a self-intersecting start).
TEST(SceneMeshes, CupStartHasTheFoldedSpheresReducedVolume) {
  for (double h : {0.2, 0.38, 0.6}) {
    SCOPED_TRACE("h " + std::to_string(h));
    auto s = config::default_scene({"mesh.level=4", "start.shape=cup", "start.cup_height=" + std::to_string(h)});
    const auto m = config::build_meshes(s);
    const double A = geometry::total_area(m.reference.mesh, m.start),
                 V = geometry::enclosed_volume(m.reference.mesh, m.start);
    EXPECT_NEAR(A, geometry::total_area(m.reference.mesh, m.reference.x), 1e-9 * A);
    EXPECT_NEAR(geometry::reduced_volume(A, V), 1 - (1 - h) * (1 - h) * (2 + h) / 2, 0.02);
  }
  EXPECT_NE(refusal("[start]\nshape = \"cup\"\ncup_height = 0.0\n"), "");
}

TEST(SceneMeshes, StartShapesShareTheReferenceConnectivity) {
  auto s = config::default_scene({"mesh.level=3", "start.shape=sphere", "start.perturb=0.001"});
  const auto m = config::build_meshes(s);
  EXPECT_EQ(m.start.size(), m.reference.x.size());
  EXPECT_NE(m.start, m.reference.x);
}

}  // namespace

namespace {

TEST(SceneMeshes, RefusesASelfIntersectingStart) {
  auto s = mesh::ellipsoid(2, 1, 1, 1);
  int top = 0;
  for (int i = 0; i < s.mesh.num_vertices(); ++i)
    if (s.x[3 * i + 2] > s.x[3 * top + 2]) top = i;
  s.x[3 * top + 2] = -1.5;  // through the south pole
  const std::string p = ::testing::TempDir() + std::to_string(::getpid()) + "_folded.off";
  mesh::write_mesh(p, s.mesh, s.x);
  try {
    config::build_meshes(config::default_scene(
        {"mesh.source=sphere", "mesh.radius=1.0", "mesh.level=2", "start.shape=file", "start.file=\"" + p + "\""}));
    FAIL() << "accepted a self-intersecting start";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start mesh: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pass"), std::string::npos) << e.what();
  }
}

}  // namespace
