// A CSV file read as text: one header row, then rows of cells, with the line
// of each row kept for messages. Lines starting with '#' and blank lines are
// skipped; a cell may be quoted ("a, b"). Target files of calibrations and
// the curves of runs are read through it.
#pragma once

#include <string>
#include <vector>

namespace caldem {

struct TextTable {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // the file line of each row, 1-based

  int column(const std::string& name) const;  // -1 when absent
  // The cell as a number; throws std::runtime_error naming file, line and column.
  double number(size_t row, int column) const;
  std::vector<double> numbers(int column) const;
};

// Throws std::runtime_error naming the file (and line) when it cannot be read,
// has no header, or a row has another number of cells than the header.
TextTable read_text_table(const std::string& file);

// The text without the spaces, tabs and carriage returns at its ends (cells,
// and the study commands' KEY=VALUE arguments).
std::string trim(const std::string& s);

// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

}  // namespace caldem
