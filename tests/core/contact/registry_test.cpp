// Every registered contact and bond law, by iterating the registry: its
// defaults are valid, a value outside its range is refused by the loader with
// the key named, and its force is symmetric (momentum of an oblique,
// spinning pair is conserved through the contact).
#include <gtest/gtest.h>

#include <cmath>

#include "core/contact/registry.h"
#include "core/engine/engine.h"
#include "core/io/scenario_loader.h"
#include "core/io/yaml_reader.h"
#include "tests/core/test_scenarios.h"

namespace caldem {
namespace {

TEST(Registry, DefaultsAreInRange) {
  for (const auto* list : {&contact_models(), &bond_models()})
    for (const ContactModelDesc& m : *list)
      for (const ParamDesc& p : m.params) EXPECT_EQ(p.check(p.default_value), "") << m.name << "." << p.name;
}

TEST(Registry, OutOfRangeValuesAreRefusedWithTheirKey) {
  for (const ContactModelDesc& m : contact_models())
    for (const ParamDesc& p : m.params) {
      if (!std::isfinite(p.min)) continue;
      const double bad = p.min - 1.0;
      const std::string text = "caldem: 1\nmaterials:\n  g: {density: 1000, youngs_modulus: 1e9, poisson_ratio: 0.3}\n"
                               "box: {x: 1e-4, y: 1e-4}\nparticles:\n  list:\n    - {x: 5e-5, y: 5e-5, z: 5e-5, "
                               "radius: 5e-6, material: g}\ncontacts:\n  - between: [g, g]\n    model: " +
                               m.name + "\n    " + p.name + ": " + std::to_string(bad) + "\nrun: {steps: 1}\n";
      try {
        load_scenario_text(text, "registry.yaml", ".");
        ADD_FAILURE() << m.name << "." << p.name << " accepted " << bad;
      } catch (const ScenarioError& e) {
        EXPECT_EQ(e.key, "contacts[0]." + p.name);
        EXPECT_EQ(e.line, 11);
      }
    }
}

TEST(Registry, EveryContactLawConservesMomentum) {
  for (const ContactModelDesc& m : contact_models()) {
    Scenario s = test::bare(0.5, 0.3);
    s.contacts[0].model = m.name;
    s.contacts[0].params = with_defaults(m, {});
    s.particles = {test::sphere({100e-6, 100e-6, 100e-6}, 5e-6, {0.2, 0.05, -0.03}, {1e4, 0, 3e3}),
                   test::sphere({109.9e-6, 101e-6, 100e-6}, 4e-6, {-0.2, 0, 0.02}, {0, -2e4, 0})};
    Engine engine(s);
    auto momentum = [&engine]() {
      const ParticleArrays& p = engine.state().particles;
      Vec3 total;
      for (size_t k = 0; k < p.size(); ++k) total += p.velocity[k] * (1.0 / p.inv_mass[k]);
      return total;
    };
    const Vec3 before = momentum();
    int touching_steps = 0;
    for (int k = 0; k < 3000; ++k) {
      engine.step();
      touching_steps += engine.diagnostics().contact_count > 0;
    }
    ASSERT_GT(touching_steps, 10) << m.name;
    const Vec3 after = momentum();
    EXPECT_LT(norm(after - before), 1e-9 * norm(before)) << m.name;
  }
}

}  // namespace
}  // namespace caldem
