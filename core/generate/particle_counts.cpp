#include "core/generate/particle_counts.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/io/limits.h"

namespace caldem {

double sphere_volume(double diameter) { return std::numbers::pi / 6.0 * diameter * diameter * diameter; }

int64_t CountPlan::total() const {
  int64_t n = 0;
  for (const ClassCount& c : classes) n += c.count;
  return n;
}

double CountPlan::counted_volume() const {
  double v = 0.0;
  for (const ClassCount& c : classes) v += c.count * sphere_volume(c.diameter);
  return v;
}

double packing_height(const ElectrodeRecipe& recipe) {
  if (recipe.finish == Finish::plate) return recipe.thickness;
  if (recipe.cutoff_extra_height > 0.0) return recipe.thickness + recipe.cutoff_extra_height;
  double d_max = 0.0;
  for (const PhaseRecipe& p : recipe.phases)
    for (const SizeClass& c : p.classes) d_max = std::max(d_max, c.diameter);
  return recipe.thickness + d_max;
}

CountPlan plan_counts(const ElectrodeRecipe& recipe, const std::vector<Material>& materials, double height) {
  CountPlan plan;
  plan.height = height;
  plan.particle_volume = recipe.box_x * recipe.box_y * height * (1.0 - recipe.porosity);
  double share_sum = 0.0;
  for (const PhaseRecipe& p : recipe.phases)
    if (!p.implicit_in_bonds) share_sum += p.mass_fraction / materials[p.material].density;
  if (share_sum <= 0.0) throw std::invalid_argument("the recipe has no particle phase");
  plan.phase_volume.assign(recipe.phases.size(), 0.0);
  for (size_t ph = 0; ph < recipe.phases.size(); ++ph) {
    const PhaseRecipe& p = recipe.phases[ph];
    if (p.implicit_in_bonds) continue;
    const double volume = plan.particle_volume * p.mass_fraction / materials[p.material].density / share_sum;
    plan.phase_volume[ph] = volume;
    const size_t first = plan.classes.size();
    double leftover = volume;
    for (const SizeClass& c : p.classes) {
      ClassCount cc;
      cc.phase = static_cast<int>(ph);
      cc.material = p.material;
      cc.diameter = c.diameter;
      cc.volume_fraction = c.volume_fraction;
      cc.exact_count = volume * c.volume_fraction / sphere_volume(c.diameter);
      // Checked before it becomes an integer (a thickness of 1e23 um is 10^40 particles).
      if (const std::string why = limits::particle_count_problem(cc.exact_count); !why.empty())
        throw std::invalid_argument("the recipe implies " + why);
      cc.count = static_cast<int64_t>(std::floor(cc.exact_count));
      leftover -= cc.count * sphere_volume(c.diameter);
      plan.classes.push_back(cc);
    }
    auto smallest = std::min_element(plan.classes.begin() + first, plan.classes.end(),
                                     [](const ClassCount& a, const ClassCount& b) { return a.diameter < b.diameter; });
    const double v_small = sphere_volume(smallest->diameter);
    smallest->count += static_cast<int64_t>(std::floor(leftover / v_small + 0.5));
    if (const std::string why = limits::particle_count_problem(static_cast<double>(plan.total())); !why.empty())
      throw std::invalid_argument("the recipe implies " + why);
  }
  return plan;
}

double implicit_phase_volume(const ElectrodeRecipe& recipe, double explicit_mass) {
  double explicit_fraction = 0.0, implicit_share = 0.0;
  for (const PhaseRecipe& p : recipe.phases) {
    if (p.implicit_in_bonds) implicit_share += p.mass_fraction / p.density;
    else explicit_fraction += p.mass_fraction;
  }
  return explicit_fraction > 0.0 ? explicit_mass * implicit_share / explicit_fraction : 0.0;
}

}  // namespace caldem
