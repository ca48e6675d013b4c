#include "scenes/plots.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "scenes/color_map.h"
#include "scenes/scene.h"

namespace caldem::scenes {

int CsvTable::column(const std::string& name) const {
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return static_cast<int>(c);
  return -1;
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  CsvTable t;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::stringstream cells(line);
    std::string cell;
    if (t.columns.empty()) {
      while (std::getline(cells, cell, ',')) t.columns.push_back(cell);
      continue;
    }
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) {
      try {
        row.push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number: '" + cell + "'");
      }
    }
    if (row.size() != t.columns.size())
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(t.columns.size()) +
                               " values, got " + std::to_string(row.size()));
    t.rows.push_back(std::move(row));
  }
  if (t.columns.empty()) throw std::runtime_error(path + ": empty file");
  return t;
}

std::string column_stem(const std::string& column) {
  const size_t bracket = column.find(" [");
  return bracket == std::string::npos ? column : column.substr(0, bracket);
}

std::string axis_title(const std::string& column) {
  std::string title = column;
  for (char& c : title)
    if (c == '_') c = ' ';
  return title;
}

std::vector<std::pair<std::string, Plot>> timeseries_plots(const CsvTable& t, const std::string& label) {
  std::vector<std::pair<std::string, Plot>> out;
  const int time = t.column("time [s]");
  if (time < 0) return out;
  for (size_t c = 0; c < t.columns.size(); ++c) {
    if (static_cast<int>(c) == time || t.columns[c] == "step") continue;
    Plot p;
    p.x_title = "time [us]";
    p.y_title = axis_title(t.columns[c]);
    p.title = axis_title(column_stem(t.columns[c])) + " vs time";
    Curve curve;
    curve.label = label;
    for (const auto& row : t.rows) {
      curve.x.push_back(row[time] * 1e6);
      curve.y.push_back(row[c]);
    }
    p.curves.push_back(std::move(curve));
    out.emplace_back(column_stem(t.columns[c]), std::move(p));
  }
  return out;
}

namespace {

// One process curve: columns of a process file, scaled to the units the
// axes are read in.
struct ProcessCurve {
  const char* file;
  const char* stem;
  const char* title;
  const char* x_column;
  double x_scale;
  const char* x_title;
  const char* y_column;
  double y_scale;
  const char* y_title;
};

const ProcessCurve kProcessCurves[] = {
    {"compaction.csv", "compaction_pressure_porosity", "pressure vs porosity", "porosity", 1.0, "porosity",
     "pressure [Pa]", 1e-6, "pressure [MPa]"},
    {"indentation.csv", "indentation_force_depth", "force vs depth", "depth [m]", 1e6, "depth [um]", "force [N]", 1e3,
     "force [mN]"},
    {"calendering.csv", "calendering_line_load", "line load vs roll position", "roll_x [m]", 1e6, "roll x [um]",
     "line_load [N/m]", 1.0, "line load [N/m]"},
    {"thickness_profile.csv", "thickness_profile", "thickness along x", "x [m]", 1e6, "x [um]", "thickness [m]", 1e6,
     "thickness [um]"},
    {"nip.csv", "nip_thickness", "thickness along the nip", "x [m]", 1e3, "position along the nip [mm]",
     "thickness [m]", 1e6, "thickness [um]"},
    {"nip.csv", "nip_pressure", "roll pressure along the nip", "x [m]", 1e3, "position along the nip [mm]",
     "pressure [Pa]", 1e-6, "pressure [MPa]"},
};

}  // namespace

std::vector<std::pair<std::string, Plot>> process_plots(const std::string& file_name, const CsvTable& t,
                                                        const std::string& label) {
  std::vector<std::pair<std::string, Plot>> out;
  for (const ProcessCurve& c : kProcessCurves) {
    const int x = t.column(c.x_column), y = t.column(c.y_column);
    if (file_name != c.file || x < 0 || y < 0) continue;
    Curve curve;
    curve.label = label;
    for (const auto& row : t.rows) {
      curve.x.push_back(row[x] * c.x_scale);
      curve.y.push_back(row[y] * c.y_scale);
    }
    out.emplace_back(c.stem, Plot{c.title, c.x_title, c.y_title, {std::move(curve)}});
  }
  return out;
}

const std::vector<std::string>& process_plot_files() {
  static const std::vector<std::string> files = [] {
    std::vector<std::string> out;
    for (const ProcessCurve& c : kProcessCurves)
      if (std::find(out.begin(), out.end(), c.file) == out.end()) out.push_back(c.file);
    return out;
  }();
  return files;
}

namespace {

void style_axis(vtkAxis* axis, const std::string& title, int font) {
  axis->SetTitle(title);
  axis->GetTitleProperties()->SetFontSize(font);
  axis->GetTitleProperties()->SetColor(0.1, 0.1, 0.1);
  axis->GetTitleProperties()->BoldOff();
  axis->GetLabelProperties()->SetFontSize(font * 5 / 6);
  axis->GetLabelProperties()->SetColor(0.1, 0.1, 0.1);
  axis->SetNotation(vtkAxis::PRINTF_NOTATION);
  axis->SetLabelFormat("%.4g");
  axis->GetGridPen()->SetColor(220, 220, 220);
}

}  // namespace

void render_plot_png(const Plot& plot, vtkRenderWindow* window, int width, int height, const std::string& path) {
  vtkRendererCollection* all = window->GetRenderers();
  while (all->GetNumberOfItems() > 0) window->RemoveRenderer(all->GetFirstRenderer());
  window->SetSize(width, height);
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(window);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  view->GetScene()->AddItem(chart);
  const int font = std::max(12, height / 36);
  chart->SetTitle(plot.title);
  chart->GetTitleProperties()->SetFontSize(font + 2);
  chart->GetTitleProperties()->SetColor(0.1, 0.1, 0.1);
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), plot.x_title, font);
  style_axis(chart->GetAxis(vtkAxis::LEFT), plot.y_title, font);

  std::vector<vtkSmartPointer<vtkTable>> tables;  // kept alive until rendered
  for (size_t k = 0; k < plot.curves.size(); ++k) {
    const Curve& c = plot.curves[k];
    auto table = vtkSmartPointer<vtkTable>::New();
    auto x = vtkSmartPointer<vtkDoubleArray>::New();
    x->SetName("x");
    auto y = vtkSmartPointer<vtkDoubleArray>::New();
    y->SetName(c.label.empty() ? "value" : c.label.c_str());
    table->AddColumn(x);
    table->AddColumn(y);
    table->SetNumberOfRows(static_cast<vtkIdType>(c.x.size()));
    for (size_t r = 0; r < c.x.size(); ++r) {
      table->SetValue(r, 0, c.x[r]);
      table->SetValue(r, 1, c.y[r]);
    }
    vtkPlot* line = chart->AddPlot(c.line ? vtkChart::LINE : vtkChart::POINTS);
    line->SetInputData(table, 0, 1);
    const double t = plot.curves.size() > 1 ? k / double(plot.curves.size() - 1) : 0.15;
    const std::array<double, 3> rgb = c.color ? *c.color : map_color("viridis", 0.9 * t);
    line->SetColor(static_cast<unsigned char>(rgb[0] * 255), static_cast<unsigned char>(rgb[1] * 255),
                   static_cast<unsigned char>(rgb[2] * 255), 255);
    line->SetWidth(2.5);
    if (auto* points = vtkPlotPoints::SafeDownCast(line)) {
      points->SetMarkerStyle(c.markers || !c.line ? vtkPlotPoints::CIRCLE : vtkPlotPoints::NONE);
      points->SetMarkerSize(10.0f);
    }
    if (c.dashed) line->GetPen()->SetLineType(vtkPen::DASH_LINE);
    tables.push_back(table);
  }
  chart->SetShowLegend(true);
  chart->GetLegend()->GetLabelProperties()->SetFontSize(font * 5 / 6);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  window->Render();
  write_window_png(window, path);
  window->RemoveRenderer(view->GetRenderer());
}

}  // namespace caldem::scenes
