// Curves as PNG plots, drawn offscreen with VTK's chart classes: axes with
// quantities and units, a legend. A run plots each column of its time series
// against time and its process curves; a batch overlays the same time-series
// column of every scenario.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class vtkRenderWindow;

namespace caldem::scenes {

struct Curve {
  Curve() = default;
  Curve(std::string label_, std::vector<double> x_, std::vector<double> y_)
      : label(std::move(label_)), x(std::move(x_)), y(std::move(y_)) {}
  std::string label;
  std::vector<double> x, y;
  bool line = true;      // the points joined by a line
  bool markers = false;  // a circle at each point (a curve with neither draws points)
  bool dashed = false;
  std::optional<std::array<double, 3>> color;  // RGB in [0, 1]; by default from the curve's index
};

struct Plot {
  std::string title, x_title, y_title;
  std::vector<Curve> curves;
};

// A CSV with one header row of "quantity [unit]" names and numeric rows.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 when absent
};
CsvTable read_csv_table(const std::string& path);  // throws naming the file and line

// One plot per column of a time series against time (in us), keyed by a file
// stem from the column name ("kinetic_energy [J]" -> "kinetic_energy");
// the time and step columns are axes, not curves.
std::vector<std::pair<std::string, Plot>> timeseries_plots(const CsvTable& t, const std::string& label);

// The curves of a process file (compaction.csv, indentation.csv,
// calendering.csv, thickness_profile.csv, nip.csv; process/process.h) against the
// quantity they are read by rather than time: pressure against porosity,
// force against depth, line load against the roll's position, thickness
// along x or along the nip. Keyed by file stems ("indentation_force_depth"); none for other files.
std::vector<std::pair<std::string, Plot>> process_plots(const std::string& file_name, const CsvTable& t,
                                                        const std::string& label);
// The process files process_plots knows.
const std::vector<std::string>& process_plot_files();

// "plate_force_z [N]" -> "plate force z [N]"; stem: "plate_force_z".
std::string axis_title(const std::string& column);
std::string column_stem(const std::string& column);

void render_plot_png(const Plot& plot, vtkRenderWindow* window, int width, int height, const std::string& path);

}  // namespace caldem::scenes
