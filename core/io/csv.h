// CSV text for the outputs: one header row with units in the names, numbers
// with 10 significant digits (-0 printed as 0).
#pragma once

#include <string>
#include <vector>

namespace caldem {

std::string csv_number(double v);
// All 17 significant digits: the value reads back bit for bit (particles_final.csv).
std::string csv_exact_number(double v);
std::string csv_table(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows);
// The non-empty fields of `text` between separators (CSV lines, option lists).
std::vector<std::string> split_fields(const std::string& text, char sep);

}  // namespace caldem
