#include "app/study_plots.h"

#include <cstdio>
#include <filesystem>
#include <map>

#include "app/offscreen.h"
#include "core/io/atomic_file.h"

namespace caldem::app {

namespace fs = std::filesystem;

std::string file_stem(const std::string& name) {
  std::string stem = scenes::column_stem(name);
  std::string out;
  for (char c : stem) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-';
    if (keep) out += c;
    else if (!out.empty() && out.back() != '_') out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "figure" : out;
}

std::vector<std::string> render_plots(const std::vector<std::pair<std::string, scenes::Plot>>& plots,
                                      const std::string& out_dir, int width, int height) {
  std::vector<std::string> files;
  if (plots.empty()) return files;
  ensure_directory((fs::path(out_dir) / "plots").string());
  OffscreenWindow offscreen(width, height);
  for (const auto& [stem, plot] : plots) {
    const std::string file = (fs::path("plots") / (stem + ".png")).string();
    scenes::render_plot_png(plot, offscreen.window(), width, height, (fs::path(out_dir) / file).string());
    files.push_back(file);
  }
  return files;
}

std::vector<std::string> overlay_plots(const std::vector<LabelledRun>& runs, const std::string& out_dir,
                                       const std::string& prefix) {
  std::map<std::string, scenes::Plot> by_stem;
  std::vector<std::string> order;
  auto add = [&](const std::vector<std::pair<std::string, scenes::Plot>>& plots) {
    for (const auto& [stem, plot] : plots) {
      auto [it, fresh] = by_stem.try_emplace(stem, plot);
      if (fresh) order.push_back(stem);
      else it->second.curves.push_back(plot.curves.front());
    }
  };
  for (const LabelledRun& r : runs) {
    try {
      const fs::path series = fs::path(r.dir) / "timeseries.csv";
      if (fs::exists(series)) add(scenes::timeseries_plots(scenes::read_csv_table(series.string()), r.label));
      for (const std::string& f : scenes::process_plot_files()) {
        const fs::path file = fs::path(r.dir) / f;
        if (fs::exists(file)) add(scenes::process_plots(f, scenes::read_csv_table(file.string()), r.label));
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "caldem: no overlay of %s: %s\n", r.label.c_str(), e.what());
    }
  }
  std::vector<std::pair<std::string, scenes::Plot>> plots;
  for (const std::string& stem : order) {
    scenes::Plot plot = by_stem[stem];
    plot.title += " (" + std::to_string(plot.curves.size()) + (plot.curves.size() == 1 ? " run)" : " runs)");
    plots.emplace_back(prefix + stem, plot);
  }
  return render_plots(plots, out_dir);
}

}  // namespace caldem::app
