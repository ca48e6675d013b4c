#include "core/io/process_loader.h"

#include <stdexcept>

#include "core/process/process.h"
#include "core/process/process_registry.h"

namespace caldem {

namespace {

double checked_number(const YamlField& v, const ParamDesc& desc, bool integer) {
  const double x = integer ? static_cast<double>(v.integer()) : v.quantity(desc.dimension);
  if (const std::string why = desc.check(x); !why.empty()) v.fail(why);
  return x;
}

// The names and numbers of a process, read and range-checked from its row of
// the registry (process/process_registry.h).
void read_keys(const YamlField& f, const ProcessDesc& d, ProcessSpec& spec) {
  f.allow_only(process_keys(d));
  for (const ProcessName& n : d.names) {
    if (auto v = f.find(n.key)) n.set(spec, v->text());
    else if (!n.default_name.empty()) n.set(spec, n.default_name);
    else f.at(n.key);  // names the missing key
  }
  for (const ProcessNumber& n : d.numbers) {
    const auto v = f.find(n.desc.name);
    if (v) {
      if (!n.alternative.empty() && f.has(n.alternative))
        v->fail("give " + n.desc.name + " or " + n.alternative + ", not both");
      n.set(spec, checked_number(*v, n.desc, n.integer));
    } else if (!n.alternative.empty()) {
      // Not given: 0 in the spec, and its alternative must be there.
      if (n.required && !f.has(n.alternative)) f.fail("give " + n.desc.name + " or " + n.alternative);
      n.set(spec, 0.0);
    } else if (n.required) {
      f.at(n.desc.name);
    } else {
      n.set(spec, n.desc.default_value);
    }
  }
}

void read_stages(const YamlField& f, const ProcessDesc& d, CompactionSpec& c) {
  std::vector<std::string> keys;
  std::string list;
  for (const CompactionStageDesc& k : d.stages) {
    keys.push_back(k.value.name);
    list += (list.empty() ? "" : ", ") + k.value.name;
  }
  c.stages.clear();
  for (const YamlField& st : f.at("stages").items()) {
    st.allow_only(keys);
    const CompactionStageDesc* kind = nullptr;
    for (const CompactionStageDesc& k : d.stages) {
      auto v = st.find(k.value.name);
      if (!v) continue;
      if (kind) st.fail("a stage is one of " + list + ": give one");
      kind = &k;
      c.stages.push_back({k.kind, checked_number(*v, k.value, false)});
    }
    if (!kind) st.fail("a stage needs one of " + list);
  }
  if (c.stages.empty()) f.at("stages").fail("give at least one stage");
}

}  // namespace

void read_process(const YamlField& root, Scenario& s) {
  auto f = root.find("process");
  if (!f) return;
  std::vector<std::string> keys;
  std::string list;
  for (const ProcessDesc& p : processes()) {
    keys.push_back(p.name);
    list += (list.empty() ? "" : keys.size() == processes().size() ? " or " : ", ") + p.name;
  }
  keys.push_back(quasi_static_limit_param().name);
  f->allow_only(keys);
  if (auto q = f->find(quasi_static_limit_param().name))
    s.process.quasi_static_limit = checked_number(*q, quasi_static_limit_param(), false);
  int given = 0;
  for (const ProcessDesc& p : processes()) {
    auto v = f->find(p.name);
    if (!v) continue;
    s.process.kind = p.kind;
    read_keys(*v, p, s.process);
    if (!p.stages.empty()) read_stages(*v, p, s.process.compaction);
    ++given;
  }
  if (given != 1) f->fail("give exactly one of " + list);
  // A recipe-only scenario gets its process once its structure is built (run/prepare.h).
  if (s.particles.empty() && s.electrode) return;
  try {
    set_up_process(s.process, s);
  } catch (const std::invalid_argument& e) {
    f->fail(e.what());
  }
}

}  // namespace caldem
