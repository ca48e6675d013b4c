// Contact presets: the `contacts:` entries of the example scenarios
// (resources/scenarios/), offered in the contact editor by file and pair of
// materials, so that a user starts from a set the examples take from the
// papers (gimenez2018 table 2, schreiner2023 tables 6-8, ...) rather than
// from the registry's defaults. A preset is the entry's text as the file
// gives it: its model, its parameters and its bond map.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace caldem::widgets {

struct ContactPreset {
  std::string file;     // "gimenez2018_c1.yaml"
  std::string between;  // "mcmb - mcmb"
  std::string model;
  std::vector<std::pair<std::string, std::string>> params;  // key and text, in the file's order
  YAML::Node bond;                                          // the entry's `bond:` map; undefined when none
  std::vector<std::string> also_in;                         // other files with the same entry
  // "gimenez2018_c1.yaml: mcmb - mcmb, hertz_mindlin + hertzian_bond"
  std::string label() const;
  std::string description() const;  // every key, for a tooltip
};

// The entries of these scenario files whose models the registry knows, the
// same entry listed once (with the other files in also_in).
std::vector<ContactPreset> contact_presets(const std::vector<std::string>& files);

}  // namespace caldem::widgets
