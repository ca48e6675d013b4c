#include "core/io/electrode_loader.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/generate/bonds.h"
#include "core/generate/size_distribution.h"

namespace caldem {
namespace {

int material_named(const Scenario& s, const YamlField& f) {
  const int m = s.material_index(f.text());
  if (m < 0) {
    std::string known;
    for (const Material& mat : s.materials) known += (known.empty() ? "" : ", ") + mat.name;
    f.fail("unknown material '" + f.text() + "' (defined: " + known + ")");
  }
  return m;
}

double fraction(const YamlField& f) {
  const double v = f.quantity(dim::none);
  if (!(v >= 0.0 && v <= 1.0)) f.fail("must be in [0, 1]");
  return v;
}

std::vector<double> fractions_summing_to_one(const YamlField& f, size_t expected) {
  std::vector<double> out;
  double sum = 0.0;
  for (const YamlField& x : f.items()) {
    out.push_back(fraction(x));
    sum += out.back();
  }
  if (out.size() != expected) f.fail("needs one fraction per diameter (" + std::to_string(expected) + ")");
  if (std::abs(sum - 1.0) > 1e-3) f.fail("fractions must sum to 1, they sum to " + std::to_string(sum));
  for (double& v : out) v /= sum;
  return out;
}

// size: {diameter: d} | {diameters: [...], volume_fractions|number_fractions: [...]}
//     | {x10: , x50: , x90: , classes: 5, class_diameter: volume_median | number_preserving,
//        fit: exact | log_normal}
void read_size(const YamlField& f, PhaseRecipe& phase) {
  f.allow_only({"diameter", "diameters", "volume_fractions", "number_fractions", "x10", "x50", "x90", "classes",
                "class_diameter", "fit"});
  if (auto d = f.find("diameter")) {
    phase.classes = {{d->quantity(dim::length, 0.0), 1.0}};
    return;
  }
  if (auto ds = f.find("diameters")) {
    std::vector<double> diameters;
    for (const YamlField& d : ds->items()) diameters.push_back(d.quantity(dim::length, 0.0));
    if (diameters.empty()) ds->fail("give at least one diameter");
    if (auto v = f.find("volume_fractions")) {
      const std::vector<double> fr = fractions_summing_to_one(*v, diameters.size());
      for (size_t k = 0; k < diameters.size(); ++k) phase.classes.push_back({diameters[k], fr[k]});
    } else if (auto n = f.find("number_fractions")) {
      phase.classes = classes_from_number_fractions(diameters, fractions_summing_to_one(*n, diameters.size()));
    } else {
      f.fail("measured classes need 'volume_fractions' or 'number_fractions'");
    }
    return;
  }
  QuantileSpec q;
  q.x10 = f.at("x10").quantity(dim::length, 0.0);
  q.x50 = f.at("x50").quantity(dim::length, 0.0);
  q.x90 = f.at("x90").quantity(dim::length, 0.0);
  if (!(q.x10 < q.x50 && q.x50 < q.x90)) f.fail("quantiles must satisfy x10 < x50 < x90");
  if (auto c = f.find("classes")) {
    q.classes = static_cast<int>(c->integer(1, 50));
  }
  if (auto c = f.find("class_diameter")) {
    const std::string rule = c->text();
    if (rule == "number_preserving") q.class_diameter = QuantileSpec::ClassDiameter::number_preserving;
    else if (rule != "volume_median")
      c->fail("unknown class_diameter '" + rule + "' (known: volume_median, number_preserving)");
  }
  if (auto c = f.find("fit")) {
    const std::string fit = c->text();
    if (fit == "log_normal") q.fit = QuantileSpec::Fit::log_normal;
    else if (fit != "exact") c->fail("unknown fit '" + fit + "' (known: exact, log_normal)");
  }
  phase.quantiles = q;
  phase.classes = classes_of(q);
}

PhaseRecipe read_phase(const YamlField& f, const Scenario& s, bool importing) {
  f.allow_only({"name", "material", "mass_fraction", "size", "implicit", "binder", "density"});
  PhaseRecipe p;
  p.name = f.at("name").text();
  p.mass_fraction = fraction(f.at("mass_fraction"));
  if (auto imp = f.find("implicit")) p.implicit_in_bonds = imp->boolean();
  p.binder = p.implicit_in_bonds;
  if (auto b = f.find("binder")) p.binder = b->boolean();
  if (p.implicit_in_bonds) {
    if (auto d = f.find("density")) p.density = d->quantity(dim::density, 0.0);
    else if (auto m = f.find("material")) p.density = s.materials[material_named(s, *m)].density;
    else f.fail("an implicit phase needs 'density' (or a 'material' to take it from)");
    if (f.has("size")) f.at("size").fail("an implicit phase is bond volume: it has no size");
    return p;
  }
  p.material = material_named(s, f.at("material"));
  if (f.has("density")) f.at("density").fail("a particle phase takes its density from its material");
  if (auto size = f.find("size")) read_size(*size, p);
  else if (!importing) f.fail("missing required key 'size' (diameter, measured classes or x10/x50/x90)");
  return p;
}

void read_growth(const YamlField& f, GrowthRecipe& g) {
  f.allow_only({"initial_size_fraction", "steps", "max_overlap", "max_pause_steps", "final_overlap", "max_relax_steps",
                "restitution", "friction", "velocity_damping", "rayleigh_fraction"});
  if (auto v = f.find("initial_size_fraction")) {
    g.initial_size_fraction = v->quantity(dim::none);
    if (!(g.initial_size_fraction > 0.0 && g.initial_size_fraction < 1.0)) v->fail("must be in (0, 1)");
  }
  if (auto v = f.find("steps")) {
    g.growth_steps = v->integer(1, 1000000000);
  }
  if (auto v = f.find("max_overlap")) g.max_overlap = v->quantity(dim::none, 0.0);
  if (auto v = f.find("final_overlap")) g.final_overlap = v->quantity(dim::none, 0.0);
  if (auto v = f.find("max_pause_steps")) {
    g.max_pause_steps = v->integer(0, 1000000000);
  }
  if (auto v = f.find("max_relax_steps")) {
    g.max_relax_steps = v->integer(0, 1000000000);
  }
  if (auto v = f.find("restitution")) g.restitution = v->quantity(dim::none, 0.0);
  if (auto v = f.find("friction")) g.friction = v->quantity(dim::none);
  if (auto v = f.find("velocity_damping")) {
    g.velocity_damping = v->quantity(dim::none);
    if (!(g.velocity_damping >= 0.0 && g.velocity_damping < 1.0)) v->fail("must be in [0, 1)");
  }
  if (auto v = f.find("rayleigh_fraction")) {
    g.rayleigh_fraction = v->quantity(dim::none, 0.0);
    if (g.rayleigh_fraction > 0.4) v->fail("a step above 0.4 of the Rayleigh time is unstable for Hertz contacts");
  }
}

BondRecipe read_bonds(const YamlField& f) {
  f.allow_only({"criterion", "factor", "probability", "radius", "radius_multiplier", "volume_length"});
  BondRecipe b;
  const YamlField c = f.at("criterion");
  if (c.text() == "gimenez2018") b.criterion = BondCriterion::gimenez2018;
  else if (c.text() == "ge2022") b.criterion = BondCriterion::ge2022;
  else c.fail("must be 'gimenez2018' (f_b, eqs. 6-7) or 'ge2022' (zeta_b, eqs. 27-28)");
  if (auto v = f.find("factor")) {
    const double x = v->quantity(dim::none);
    if (x < min_bond_factor(b.criterion) || x > 10.0) v->fail("out of range");
    b.factor = x;
  }
  if (auto v = f.find("probability")) b.probability = fraction(*v);
  if (auto v = f.find("volume_length")) {
    if (v->text() == "centre_distance") b.volume_from_centre_distance = true;
    else if (v->text() != "gap") v->fail("must be 'gap' (L_ij - r_i - r_j) or 'centre_distance' (L_ij)");
  }
  if (auto v = f.find("radius")) {
    if (v->text() == "reduced") b.radius = BondRadius::reduced;
    else if (v->text() == "min") b.radius = BondRadius::lambda_min;
    else
      v->fail("must be 'reduced' (r_i r_j / (r_i + r_j), gimenez2018 eq. 7) or 'min' (radius_multiplier x min(r_i, "
              "r_j), ge2022 eq. 28)");
  }
  if (auto v = f.find("radius_multiplier")) {
    if (bond_radius_rule(b) != BondRadius::lambda_min)
      v->fail("only the 'min' bond radius takes a radius multiplier (lambda_b): give 'radius: min'");
    b.radius_multiplier = v->quantity(dim::none, 0.0);
  }
  return b;
}

ImportRecipe read_import(const YamlField& f, const Scenario& s, const std::string& base_dir) {
  f.allow_only({"csv", "length_unit", "origin", "materials"});
  ImportRecipe im;
  const YamlField csv = f.at("csv");
  std::filesystem::path path = csv.text();
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  im.csv = path.string();
  if (!std::filesystem::exists(path)) csv.fail("particle file not found: " + im.csv);
  im.length_unit = f.unit_or("length_unit", dim::length, 1.0);
  if (auto o = f.find("origin")) {
    const std::vector<YamlField> xyz = o->items();
    if (xyz.size() != 3) o->fail("expected [x, y, z]");
    for (int k = 0; k < 3; ++k) im.origin[k] = xyz[k].quantity(dim::length);
  }
  if (auto m = f.find("materials"))
    for (const auto& [phase, value] : m->entries()) im.phase_materials.push_back({phase, material_named(s, value)});
  return im;
}

void read_measure(const YamlField& f, ElectrodeRecipe& r) {
  f.allow_only({"grid_spacing", "monte_carlo_points", "slices", "thickness_buckets"});
  if (auto v = f.find("grid_spacing")) r.grid_spacing = v->quantity(dim::length, 0.0);
  if (auto v = f.find("monte_carlo_points")) {
    r.monte_carlo_points = v->integer(100, 10000000000);
  }
  if (auto v = f.find("slices")) {
    r.profile_slices = static_cast<int>(v->integer(1, 1 << 20));
    if (r.profile_slices < 1) v->fail("must be >= 1");
  }
  if (auto v = f.find("thickness_buckets")) {
    r.thickness_buckets = static_cast<int>(v->integer(1, 1 << 20));
    if (r.thickness_buckets < 1) v->fail("must be >= 1");
  }
}

}  // namespace

ElectrodeRecipe read_electrode(const YamlField& f, Scenario& s, const std::string& base_dir) {
  f.allow_only({"box", "thickness", "porosity", "solids_fraction", "phases", "finish", "cutoff_extra_height", "growth",
                "bonds", "import", "measure", "repeat_x"});
  ElectrodeRecipe r;
  const YamlField box = f.at("box");
  box.allow_only({"x", "y"});
  r.box_x = box.at("x").quantity(dim::length, 0.0);
  r.box_y = box.at("y").quantity(dim::length, 0.0);
  if (s.box_x > 0.0 && (std::abs(s.box_x - r.box_x) > 1e-12 || std::abs(s.box_y - r.box_y) > 1e-12))
    box.fail("differs from the scenario's 'box'; give the box once");
  s.box_x = r.box_x;
  s.box_y = r.box_y;
  r.thickness = f.at("thickness").quantity(dim::length, 0.0);
  const bool importing = f.has("import");
  if (auto p = f.find("porosity")) {
    if (f.has("solids_fraction")) p->fail("give 'porosity' or 'solids_fraction', not both");
    r.porosity = p->quantity(dim::none);
  } else if (auto sf = f.find("solids_fraction")) {
    r.porosity = 1.0 - sf->quantity(dim::none);
  } else if (!importing) {
    f.fail("missing required key 'porosity' (or 'solids_fraction')");
  }
  if (!(r.porosity >= 0.0 && r.porosity < 1.0))
    f.at(f.has("porosity") ? "porosity" : "solids_fraction").fail("porosity must be in [0, 1)");
  const YamlField phases = f.at("phases");
  double mass_sum = 0.0;
  bool any_particles = false;
  for (const YamlField& p : phases.items()) {
    r.phases.push_back(read_phase(p, s, importing));
    mass_sum += r.phases.back().mass_fraction;
    any_particles = any_particles || !r.phases.back().implicit_in_bonds;
  }
  if (!any_particles) phases.fail("needs at least one particle phase (not implicit)");
  if (std::abs(mass_sum - 1.0) > 1e-3)
    phases.fail("mass fractions must sum to 1, they sum to " + std::to_string(mass_sum));
  if (auto fin = f.find("finish")) {
    if (fin->text() == "plate") r.finish = Finish::plate;
    else if (fin->text() == "cutoff") r.finish = Finish::cutoff;
    else fin->fail("must be 'plate' (grow under a plate at the thickness) or 'cutoff' (schreiner2023 §5.1)");
  }
  if (auto h = f.find("cutoff_extra_height")) {
    if (r.finish != Finish::cutoff) h->fail("only with 'finish: cutoff'");
    r.cutoff_extra_height = h->quantity(dim::length, 0.0);
  }
  if (auto g = f.find("growth")) read_growth(*g, r.growth);
  if (auto b = f.find("bonds")) {
    r.bonds = read_bonds(*b);
    bool implicit = false;
    for (const PhaseRecipe& p : r.phases) implicit = implicit || p.implicit_in_bonds;
    if (!r.bonds->factor && !implicit)
      b->fail("without 'factor' the bonds are calibrated to the binder volume, which needs an implicit phase");
    // Nothing to calibrate against: every pair meeting the criterion is bonded.
    if (!implicit && !r.bonds->probability) r.bonds->probability = 1.0;
  }
  if (auto im = f.find("import")) r.import = read_import(*im, s, base_dir);
  if (auto m = f.find("measure")) read_measure(*m, r);
  if (auto n = f.find("repeat_x")) {
    const int64_t copies = n->integer();
    if (copies < 1 || copies > 10000) n->fail("must be a whole number of copies from 1 to 10000");
    r.repeat_x = static_cast<int>(copies);
  }
  return r;
}

}  // namespace caldem
