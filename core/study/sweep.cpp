#include "core/study/sweep.h"

#include <cstdio>

#include "core/io/yaml_reader.h"
#include "core/study/text_table.h"

namespace caldem {

namespace {

std::string describe_values(const std::vector<SweepAxis>& axes, const std::vector<std::string>& values) {
  std::string out;
  for (size_t k = 0; k < axes.size(); ++k) out += (k ? ", " : "") + axes[k].key_text + " = " + values[k];
  return out;
}

// The loader names the key it stopped at; `stages[2].value` reaches it as
// `stages[2].pressure`.
bool error_is_at(const SweepAxis& axis, const std::string& key) {
  if (key == axis.key_text) return true;
  const std::string alias = ".value";
  const std::string& k = axis.key_text;
  if (k.size() > alias.size() && k.compare(k.size() - alias.size(), alias.size(), alias) == 0) {
    const std::string parent = k.substr(0, k.size() - alias.size() + 1);
    return key.compare(0, parent.size(), parent) == 0 && key.find_first_of(".[", parent.size()) == std::string::npos;
  }
  return false;
}

}  // namespace

SweepAxis parse_set_argument(const std::string& argument) {
  const std::string arg = "--set " + argument;
  const size_t eq = argument.find('=');
  if (eq == std::string::npos) throw StudyError(arg, "expected KEY=V1,V2,... (no '=')");
  SweepAxis axis;
  axis.key_text = trim(argument.substr(0, eq));
  axis.origin = arg;
  try {
    axis.key = parse_key_path(axis.key_text);
  } catch (const StudyError& e) {
    throw StudyError(arg, e.what());
  }
  const std::string list = argument.substr(eq + 1);
  if (trim(list).empty()) throw StudyError(arg, "an empty list of values");
  size_t start = 0;
  while (true) {
    const size_t comma = list.find(',', start);
    const std::string value = trim(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (value.empty())
      throw StudyError(arg, "value " + std::to_string(axis.values.size() + 1) + " of the list is empty");
    axis.values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return axis;
}

SweepSpec read_sweep_section(const YamlField& section) {
  section.allow_only({"mode", "set"});
  SweepSpec spec;
  if (auto mode = section.find("mode")) {
    const std::string m = mode->text();
    if (m == "grid") spec.mode = SweepMode::grid;
    else if (m == "zip") spec.mode = SweepMode::zip;
    else mode->fail("must be 'grid' (every combination) or 'zip' (the i-th values together)");
  }
  const YamlField set = section.at("set");
  for (const auto& [key, values] : set.entries()) {
    SweepAxis axis;
    axis.key_text = key;
    axis.origin = values.file() + ":" + std::to_string(values.node().Mark().line + 1) + ": sweep.set." + key;
    try {
      axis.key = parse_key_path(key);
    } catch (const StudyError& e) {
      values.fail(e.message);
    }
    if (values.is_scalar()) {
      axis.values.push_back(values.text());
    } else {
      for (const YamlField& v : values.items()) axis.values.push_back(v.text());
    }
    if (axis.values.empty()) values.fail("an empty list of values");
    spec.axes.push_back(axis);
  }
  if (spec.axes.empty()) set.fail("give at least one key and its values");
  return spec;
}

void merge_axes(SweepSpec& spec, const SweepSpec& extra) {
  for (const SweepAxis& a : extra.axes) {
    bool replaced = false;
    for (SweepAxis& b : spec.axes)
      if (b.key_text == a.key_text) {
        b = a;
        replaced = true;
      }
    if (!replaced) spec.axes.push_back(a);
  }
}

std::vector<std::vector<std::string>> combinations(const SweepSpec& spec) {
  std::vector<std::vector<std::string>> out;
  if (spec.axes.empty()) return out;
  if (spec.mode == SweepMode::zip) {
    const size_t n = spec.axes.front().values.size();
    for (const SweepAxis& a : spec.axes)
      if (a.values.size() != n)
        throw StudyError(a.origin, "zipped lists must be as long as each other: " + std::to_string(a.values.size()) +
                                       " values here, " + std::to_string(n) + " for " + spec.axes.front().key_text);
    for (size_t i = 0; i < n; ++i) {
      std::vector<std::string> row;
      for (const SweepAxis& a : spec.axes) row.push_back(a.values[i]);
      out.push_back(row);
    }
    return out;
  }
  out.push_back({});
  for (const SweepAxis& a : spec.axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& head : out)
      for (const std::string& v : a.values) {
        next.push_back(head);
        next.back().push_back(v);
      }
    out = std::move(next);
  }
  return out;
}

Variant make_variant(const ScenarioTree& base, const std::vector<SweepAxis>& axes,
                     const std::vector<std::string>& values, const std::string& name) {
  Variant v;
  v.name = name;
  v.values = values;
  v.tree = base;
  v.tree.remove_section("sweep");
  const std::string which = "variant " + name + " (" + describe_values(axes, values) + ")";
  for (size_t k = 0; k < axes.size(); ++k) {
    try {
      v.tree.set(axes[k].key, values[k]);
    } catch (const StudyError& e) {
      throw StudyError(axes[k].origin, e.message + " in " + base.file());
    }
  }
  try {
    v.scenario = v.tree.load(base.file() + " [" + name + "]");
  } catch (const ScenarioError& e) {
    // Point at the key's line in the base file, where the user can see it.
    std::string argument = which;
    for (const SweepAxis& a : axes)
      if (error_is_at(a, e.key)) argument = a.origin + ": " + which;
    std::pair<int, int> at{0, 0};
    try {
      at = base.position(parse_key_path(e.key));
    } catch (const StudyError&) {
    }
    std::string where = base.file();
    if (at.first > 0) where += ":" + std::to_string(at.first) + ":" + std::to_string(at.second);
    throw StudyError(argument, where + ": " + (e.key.empty() ? "" : e.key + ": ") + e.message);
  }
  return v;
}

std::vector<Variant> make_variants(const ScenarioTree& base, const SweepSpec& spec) {
  const std::vector<std::vector<std::string>> rows = combinations(spec);
  const int width = rows.size() >= 1000 ? static_cast<int>(std::to_string(rows.size()).size()) : 3;
  std::vector<Variant> out;
  for (size_t i = 0; i < rows.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "v%0*zu", width, i + 1);
    out.push_back(make_variant(base, spec.axes, rows[i], name));
  }
  return out;
}

}  // namespace caldem
