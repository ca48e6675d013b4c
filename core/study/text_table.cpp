#include "core/study/text_table.h"

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace caldem {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cell += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

}  // namespace

int TextTable::column(const std::string& name) const {
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return static_cast<int>(c);
  return -1;
}

double TextTable::number(size_t row, int c) const {
  const std::string& cell = rows[row][c];
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size())
    throw std::runtime_error(file + ":" + std::to_string(lines[row]) + ": column '" + columns[c] +
                             "': not a number: '" + cell + "'");
  return v;
}

std::vector<double> TextTable::numbers(int c) const {
  std::vector<double> out;
  for (size_t r = 0; r < rows.size(); ++r) out.push_back(number(r, c));
  return out;
}

TextTable read_text_table(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open the file");
  TextTable t;
  t.file = file;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string bare = trim(line);
    if (bare.empty() || bare[0] == '#') continue;
    std::vector<std::string> cells = split_csv_line(line);
    if (t.columns.empty()) {
      t.columns = std::move(cells);
      continue;
    }
    if (cells.size() != t.columns.size())
      throw std::runtime_error(file + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                               " cells, but the header has " + std::to_string(t.columns.size()) + " columns");
    t.rows.push_back(std::move(cells));
    t.lines.push_back(line_no);
  }
  if (t.columns.empty()) throw std::runtime_error(file + ": no header row (an empty file)");
  return t;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace caldem
