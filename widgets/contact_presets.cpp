#include "widgets/contact_presets.h"

#include <filesystem>
#include <optional>

#include "core/contact/registry.h"

namespace caldem::widgets {

namespace {

std::string emitted(const YAML::Node& n) {
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

// Same model, parameters and bond: the same preset, wherever it comes from.
bool same_entry(const ContactPreset& a, const ContactPreset& b) {
  return a.model == b.model && a.params == b.params && a.bond.IsDefined() == b.bond.IsDefined() &&
         (!a.bond.IsDefined() || emitted(a.bond) == emitted(b.bond));
}

std::optional<ContactPreset> preset_of(const YAML::Node& entry, const std::string& file) {
  if (!entry.IsMap() || !entry["model"] || !entry["between"] || !entry["between"].IsSequence() ||
      entry["between"].size() != 2)
    return std::nullopt;
  ContactPreset p;
  p.file = file;
  p.model = entry["model"].Scalar();
  if (!find_contact_model(p.model)) return std::nullopt;
  p.between = entry["between"][0].Scalar() + " - " + entry["between"][1].Scalar();
  if (p.between == "* - *") p.between = "every pair";
  p.bond = YAML::Node(YAML::NodeType::Undefined);
  for (auto it = entry.begin(); it != entry.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "between" || key == "model") continue;
    if (key == "bond") {
      if (it->second.IsMap() && it->second["model"] && find_bond_model(it->second["model"].Scalar()))
        p.bond = YAML::Clone(it->second);
      continue;
    }
    if (it->second.IsScalar()) p.params.push_back({key, it->second.Scalar()});
  }
  return p;
}

}  // namespace

std::string ContactPreset::label() const {
  return file + ": " + between + ", " + model + (bond.IsDefined() ? " + " + bond["model"].Scalar() : "");
}

std::string ContactPreset::description() const {
  std::string out = "model: " + model;
  for (const auto& [key, text] : params) out.append("\n").append(key).append(": ").append(text);
  if (bond.IsDefined())
    for (auto it = bond.begin(); it != bond.end(); ++it)
      out += "\nbond " + it->first.Scalar() + ": " + (it->second.IsScalar() ? it->second.Scalar() : "...");
  if (!also_in.empty()) {
    out += "\nalso in";
    for (const std::string& f : also_in) out += " " + f;
  }
  return out;
}

std::vector<ContactPreset> contact_presets(const std::vector<std::string>& files) {
  std::vector<ContactPreset> out;
  for (const std::string& path : files) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::Exception&) {
      continue;  // an example that does not parse offers nothing
    }
    const YAML::Node contacts = root["contacts"];
    if (!contacts || !contacts.IsSequence()) continue;
    const std::string file = std::filesystem::path(path).filename().string();
    for (const YAML::Node& entry : contacts) {
      std::optional<ContactPreset> p = preset_of(entry, file);
      if (!p) continue;
      bool known = false;
      for (ContactPreset& q : out)
        if (same_entry(q, *p) && q.between == p->between) {
          if (q.file != file) q.also_in.push_back(file);
          known = true;
          break;
        }
      if (!known) out.push_back(std::move(*p));
    }
  }
  return out;
}

}  // namespace caldem::widgets
