// Hostile input (issue 39): every input outside docs/scenario.md's limits is
// refused with file, line, column and key before anything is allocated for
// it, and nothing crashes, hangs or is silently read as something else.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/engine/engine.h"
#include "core/generate/particle_counts.h"
#include "core/io/particle_files.h"
#include "core/io/scenario_loader.h"
#include "core/io/state_file.h"
#include "core/io/units.h"
#include "core/io/yaml_reader.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

namespace fs = std::filesystem;

// Two particles on a collector; each test changes one thing.
const char* kBase = R"(caldem: 1
name: hostile
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
box: {x: 100 um, y: 100 um}
particles:
  list:
    - {x: 20 um, y: 20 um, z: 20 um, radius: 5 um, material: grain}
    - {x: 40 um, y: 20 um, z: 20 um, radius: 5 um, material: grain}
walls:
  - {name: collector, z: 0 um, facing: up, material: grain}
contacts:
  - between: [grain, grain]
    model: hertz_mindlin
time_step: {rayleigh_fraction: 0.2}
run: {steps: 10}
)";

class Hostile : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("caldem_hostile_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  std::string file(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  static std::string with(std::string text, const std::string& from, const std::string& to) {
    test::replace_once(text, from, to);
    return text;
  }
  // The error of loading `text` from a file; the test fails unless it is a
  // ScenarioError whose message starts with a location of line >= 1.
  ScenarioError error_of(const std::string& text) {
    const std::string path = file("case.yaml", text);
    try {
      load_scenario_file(path);
    } catch (const ScenarioError& e) {
      EXPECT_GE(e.line, 1) << e.what();
      EXPECT_GE(e.column, 1) << e.what();
      return e;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ScenarioError: " << e.what();
      return ScenarioError("", 0, 0, "", e.what());
    }
    ADD_FAILURE() << "loaded without an error";
    return ScenarioError("", 0, 0, "", "");
  }
  static bool says(const ScenarioError& e, const std::string& part) {
    return std::string(e.what()).find(part) != std::string::npos;
  }
};

// Item 1: a collector at z = 1e23 um crashed the neighbour list once run.
TEST_F(Hostile, WallFarOutsideTheGeometryIsRefusedAtItsLine) {
  const ScenarioError e = error_of(with(kBase, "z: 0 um, facing", "z: 1e23 um, facing"));
  EXPECT_EQ(e.key, "walls[0].z");
  EXPECT_EQ(e.line, 11);
}

TEST_F(Hostile, ParticleDiameterOf1e300InACsvIsRefusedAtItsRow) {
  file("bed.csv", "x,y,z,diameter\n20,20,20,10\n40,20,20,1e300\n");
  const ScenarioError e = error_of(with(kBase, R"(  list:
    - {x: 20 um, y: 20 um, z: 20 um, radius: 5 um, material: grain}
    - {x: 40 um, y: 20 um, z: 20 um, radius: 5 um, material: grain})",
                                        "  csv: bed.csv\n  length_unit: 1 um\n  material: grain"));
  EXPECT_EQ(e.file, (dir / "bed.csv").string());
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.key, "diameter");
}

// A particle flung far out during a run: the run stops with a message, never a SIGSEGV.
TEST_F(Hostile, ParticleFarOutsideTheDomainStopsTheEngineWithAMessage) {
  for (const Vec3 far : {Vec3{20e-6, 20e-6, 1e17}, Vec3{1e300, 20e-6, 20e-6}, Vec3{20e-6, -1e300, 20e-6}}) {
    Scenario s = test::bare(0.5, 0.3, 100e-6);
    s.particles = {test::sphere({20e-6, 20e-6, 20e-6}, 5e-6), test::sphere(far, 5e-6)};
    EXPECT_THROW(Engine{s}, SimulationError) << far.x << " " << far.z;
  }
}

// A bed 5 m tall of 2 um particles in a 1 mm box is legal; its cell grid
// must not grow with the height (once 10^10 cells: bad_alloc).
TEST_F(Hostile, TallSparseBedFindsItsPairsWithABoundedGrid) {
  Scenario s = test::bare(0.5, 0.3, 1e-3);
  s.particles = {test::sphere({100e-6, 100e-6, 10e-6}, 1e-6), test::sphere({101.5e-6, 100e-6, 10e-6}, 1e-6),
                 test::sphere({500e-6, 500e-6, 5.0}, 1e-6), test::sphere({500e-6, 501.9e-6, 5.0}, 1e-6)};
  const Engine e(s);
  EXPECT_EQ(e.state().pairs.size(), 2u);  // the two touching pairs, at the bottom and at the top
}

// Item 2: 60 000 nested parentheses overflowed the stack of the unit parser.
TEST(HostileUnits, DeeplyNestedParenthesesAreRefusedNotRecursedInto) {
  const std::string deep = "1 " + std::string(60000, '(') + "um" + std::string(60000, ')');
  EXPECT_THROW(parse_quantity(deep), UnitError);
  const std::string twenty = "1 " + std::string(20, '(') + "um" + std::string(20, ')');
  EXPECT_THROW(parse_quantity(twenty), UnitError);
  EXPECT_DOUBLE_EQ(parse_quantity("1 ((um))").value, 1e-6);  // a few levels are fine
}

// Item 6: exponents that overflowed int (m^-2147483648) are refused.
TEST(HostileUnits, ExponentsBeyondTheLimitAreRefused) {
  EXPECT_THROW(parse_quantity("1 m^-2147483648"), UnitError);
  EXPECT_THROW(parse_quantity("1 m^99999999999"), UnitError);
  EXPECT_THROW(parse_quantity("1 ((m^99)^99)^99"), UnitError);
  EXPECT_EQ(parse_quantity("1 m^-2").dimension.length, -2);
}

// Item 10: 1e308 MPa is not a number a double holds.
TEST(HostileUnits, ValuesThatOverflowWithTheirUnitAreRefused) {
  EXPECT_THROW(parse_quantity("1e308 MPa"), UnitError);
  EXPECT_THROW(parse_quantity("1 (km^99)^99"), UnitError);
  EXPECT_DOUBLE_EQ(parse_quantity("1e300 Pa").value, 1e300);
}

// Item 3: a skin of 1 km made the pair list quadratic (bad_alloc in an OpenMP region: abort).
TEST_F(Hostile, SkinOfManyDiametersIsRefusedAtItsLine) {
  const ScenarioError e = error_of(with(kBase, "run: {steps: 10}", "run: {steps: 10}\nneighbor: {skin: 1 km}"));
  EXPECT_EQ(e.key, "neighbor.skin");
  EXPECT_EQ(e.line, 17);
}

// Item 5: /dev/zero as a particle file grew to gigabytes; a folder, /dev/null
// and an empty file were reported at line 0.
TEST_F(Hostile, SpecialFilesAreRefusedAtTheKeyThatNamesThem) {
  fs::create_directories(dir / "folder");
  file("empty.csv", "");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::string list = R"(  list:
    - {x: 20 um, y: 20 um, z: 20 um, radius: 5 um, material: grain}
    - {x: 40 um, y: 20 um, z: 20 um, radius: 5 um, material: grain})";
  for (const std::string target : {"/dev/zero", "/dev/null", "folder", "fifo"}) {
    const auto start = std::chrono::steady_clock::now();
    const ScenarioError e = error_of(with(kBase, list, "  csv: " + target + "\n  material: grain"));
    EXPECT_EQ(e.key, "particles.csv") << e.what();
    EXPECT_EQ(e.line, 7) << e.what();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0) << target;
  }
  const ScenarioError e = error_of(with(kBase, list, "  csv: empty.csv\n  material: grain"));
  EXPECT_EQ(e.file, (dir / "empty.csv").string());
  EXPECT_EQ(e.line, 1);
  EXPECT_TRUE(says(e, "empty")) << e.what();
}

TEST_F(Hostile, ParticleFileLinesAndSizesAreBounded) {
  const std::string path = file("long.csv", "x,y,z,diameter\n" + std::string(200000, '1') + "\n");
  try {
    read_particle_csv(path, 1e-6);
    FAIL() << "a 200 kB line was read";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line, 2) << e.what();
  }
  // A sparse file of 5 GB (no disk used) is refused by its size, before reading.
  const std::string huge = (dir / "huge.csv").string();
  { std::ofstream(huge) << "x"; }
  fs::resize_file(huge, uintmax_t{5} << 30);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(read_particle_csv(huge, 1.0), ScenarioError);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST_F(Hostile, ParticleCountBeyondTheMemoryIsRefusedBeforeAllocating) {
  const std::string text =
      with(kBase, R"(  list:
    - {x: 20 um, y: 20 um, z: 20 um, radius: 5 um, material: grain}
    - {x: 40 um, y: 20 um, z: 20 um, radius: 5 um, material: grain})",
           R"(  insert: {count: 1000000000000, diameters: [1 um], height: 50 um, material: grain})");
  const ScenarioError e = error_of(text);
  EXPECT_EQ(e.key, "particles.insert.count");
  EXPECT_TRUE(says(e, "particles")) << e.what();
}

// Item 6: a thickness of 1e23 um overflowed the count's integer.
TEST(HostileCounts, RecipeOfAnAstronomicalCountIsRefusedBeforeItIsAnInteger) {
  ElectrodeRecipe r;
  r.box_x = r.box_y = 100e-6;
  r.thickness = 1e17;
  r.porosity = 0.4;
  PhaseRecipe p;
  p.material = 0;
  p.mass_fraction = 1.0;
  p.classes = {{10e-6, 1.0}};
  r.phases = {p};
  EXPECT_THROW(plan_counts(r, {test::grain()}, r.thickness), std::invalid_argument);
}

// Item 6: bond ids of 2^32 were read as 4294967295 (or 0); version 2^32 + 1 as 1.
TEST_F(Hostile, BondIdsBeyond32BitsAreRefusedAtTheirRow) {
  const std::string path = file("bonds.csv", "id_a,id_b,radius\n0,1,1e-6\n4294967296,1,1e-6\n");
  try {
    read_bond_csv(path, 1.0);
    FAIL() << "read";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line, 3);
    EXPECT_EQ(e.key, "id_a");
  }
}

TEST_F(Hostile, FormatVersionBeyond32BitsIsRefused) {
  const ScenarioError e = error_of(with(kBase, "caldem: 1", "caldem: 4294967297"));
  EXPECT_EQ(e.key, "caldem");
}

TEST_F(Hostile, BoxOf1e308MetresIsRefused) {
  const ScenarioError e = error_of(with(kBase, "box: {x: 100 um, y: 100 um}", "box: {x: 1e308 m, y: 1e308 m}"));
  EXPECT_EQ(e.key, "box.x");
}

// Item 7: a 5 MB name made a 30-step run take 20 s; items 10 and 11: a name
// that is a path or not UTF-8.
TEST_F(Hostile, NameIsAShortNameNotAPath) {
  for (const std::string& name : {std::string(5'000'000, 'n'), std::string("../../x"), std::string("/tmp/x"),
                                  std::string("a/b"), std::string(".."), std::string("tab\there")}) {
    const ScenarioError e = error_of(with(kBase, "name: hostile", "name: \"" + name + "\""));
    EXPECT_EQ(e.key, "name") << name.substr(0, 20);
    EXPECT_EQ(e.line, 2);
  }
  const ScenarioError e = error_of(with(kBase, "name: hostile", "name: host\xff\xfeile"));
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.column, 11);
  EXPECT_TRUE(says(e, "UTF-8")) << e.what();
}

// Item 9: a duplicate key was silently ignored (first wins).
TEST_F(Hostile, DuplicateKeyIsAnErrorNamingBothLines) {
  const ScenarioError e = error_of(with(kBase, "run: {steps: 10}", "run: {steps: 10}\nrun: {steps: 7}"));
  EXPECT_EQ(e.line, 17);
  EXPECT_EQ(e.key, "run");
  EXPECT_TRUE(says(e, "line 16")) << e.what();
  const ScenarioError inner = error_of(with(kBase, "{x: 100 um, y: 100 um}", "{x: 100 um, y: 100 um, x: 7 um}"));
  EXPECT_EQ(inner.line, 5);
  EXPECT_EQ(inner.key, "box.x");
}

// Item 10: yaml-cpp's "bad conversion" for a key that is a list, without file or key.
TEST_F(Hostile, KeyThatIsNotASingleNameIsRefusedWithItsFile) {
  const ScenarioError e = error_of(with(kBase, "run: {steps: 10}", "run: {steps: 10}\n? [a, b]\n: 1"));
  EXPECT_EQ(e.line, 17);
  const ScenarioError flow = error_of(with(kBase, "{x: 100 um, y: 100 um}", "{[k]: 1, x: 100 um, y: 100 um}"));
  EXPECT_EQ(flow.line, 5);
  EXPECT_EQ(flow.key, "box");
}

TEST_F(Hostile, NestingBeyondTheLimitIsRefused) {
  const std::string deep = std::string(1000, '[') + std::string(1000, ']');
  const ScenarioError e = error_of(with(kBase, "run: {steps: 10}", "run: {steps: 10}\ndeep: " + deep));
  EXPECT_EQ(e.line, 17);
}

// Item 10: accepted and wrong.
TEST_F(Hostile, PositionsOf1e302MetresAreRefused) {
  const ScenarioError e = error_of(with(kBase, "{x: 20 um, y: 20 um, z: 20 um", "{x: 1e302 m, y: 20 um, z: 20 um"));
  EXPECT_EQ(e.key, "particles.list[0].x");
}

TEST_F(Hostile, ModulusThatOverflowsIsRefused) {
  const ScenarioError e = error_of(with(kBase, "youngs_modulus: 1 GPa", "youngs_modulus: 1e308 MPa"));
  EXPECT_EQ(e.key, "materials.grain.youngs_modulus");
}

TEST_F(Hostile, RunTimeOfMoreStepsThanTheLimitIsRefused) {
  const ScenarioError e = error_of(with(kBase, "run: {steps: 10}", "run: {time: 1e300 s}"));
  EXPECT_EQ(e.key, "run.time");
}

TEST_F(Hostile, LammpsBoxWithItsBoundsReversedIsRefused) {
  const std::string path = file("bed.data", "title\n\n1 atoms\n0 6e-05 xlo xhi\n6e-05 0 ylo yhi\n0 6e-05 zlo zhi\n\n"
                                            "Atoms # sphere\n\n1 1 1e-05 2200 1e-05 1e-05 1e-05\n");
  try {
    read_lammps_data(path);
    FAIL() << "read";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line, 5);
  }
}

TEST_F(Hostile, TwoWallsOfOneNameAreRefusedNamingTheFirst) {
  const ScenarioError e = error_of(with(kBase, "  - {name: collector, z: 0 um, facing: up, material: grain}",
                                        "  - {name: collector, z: 0 um, facing: up, material: grain}\n"
                                        "  - {name: collector, z: 90 um, facing: down, material: grain}"));
  EXPECT_EQ(e.line, 12);
  EXPECT_TRUE(says(e, "line 11")) << e.what();
}

TEST_F(Hostile, EmptyParticleListIsRefusedAtItsKey) {
  const ScenarioError e = error_of(with(kBase, R"(  list:
    - {x: 20 um, y: 20 um, z: 20 um, radius: 5 um, material: grain}
    - {x: 40 um, y: 20 um, z: 20 um, radius: 5 um, material: grain})",
                                        "  list: []"));
  EXPECT_EQ(e.key, "particles");
}

// Item 8 in the loader: what the engine refuses at set-up, with the bond file's line.
TEST_F(Hostile, SelfBondAndFarBondAreRefusedAtTheirRow) {
  const std::string text =
      with(with(kBase, "    model: hertz_mindlin", "    model: hertz_mindlin\n    bond: {model: parallel_bond}"),
           "run: {steps: 10}", "run: {steps: 10}\nbonds: {csv: bonds.csv}");
  file("bonds.csv", "id_a,id_b,radius\n0,1,1e-6\n1,1,1e-6\n");
  ScenarioError e = error_of(text);
  EXPECT_EQ(e.file, (dir / "bonds.csv").string());
  EXPECT_EQ(e.line, 3);
  file("bonds.csv", "id_a,id_b,radius\n0,1,1e-6\n");
  e = error_of(with(text, "{x: 40 um, y: 20 um", "{x: 40 um, y: 9 m"));
  EXPECT_EQ(e.line, 2);
  EXPECT_TRUE(says(e, "100 periodic cells")) << e.what();
}

// Item 12: a state with flipped bytes resumed and ran to the end.
TEST(HostileStateFile, AnyFlippedByteIsRefused) {
  Scenario s = test::bare(0.5, 0.3, 60e-6);
  for (int k = 0; k < 8; ++k)
    s.particles.push_back(test::sphere({(k % 4 + 0.5) * 14e-6, (k / 4 + 0.5) * 14e-6, 6e-6}, 5e-6));
  s.walls = {test::floor_wall(0.0)};
  Engine e(s);
  e.run(20);
  const std::string bytes = encode_state(e.state(), 60e-6, 60e-6);
  EXPECT_NO_THROW(decode_state(bytes, "intact"));
  int accepted = 0;
  for (size_t at = 12; at < bytes.size(); at += 7) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    try {
      decode_state(damaged, "damaged");
      ++accepted;
    } catch (const std::runtime_error&) {
    }
  }
  EXPECT_EQ(accepted, 0);
  std::string ff = bytes;
  std::memset(ff.data() + 16, 0xff, 8);  // the step
  EXPECT_THROW(decode_state(ff, "ff"), std::runtime_error);
}

}  // namespace
}  // namespace caldem
