// What the GUI tests share: the window every test drives (shown at the
// default size, closing without asking), the user's typing, and small
// scenarios that run in seconds. Run under Xvfb by tests/widgets/xvfb_run.sh.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <QApplication>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>

#include "widgets/main_window.h"
#include "widgets/recipe_editor.h"

namespace gui_test {

// The main window as a user meets it: shown at the default size; closing it
// asks nothing (a test has no one to answer).
class TestWindow : public caldem::widgets::MainWindow {
 public:
  TestWindow() {
    set_ask_on_close(false);
    show();
  }
};

inline QString example(const char* name) { return QString(CALDEM_RESOURCE_DIR) + "/scenarios/" + name; }

inline std::string read(const QString& path) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write(const QString& path, const std::string& text) { std::ofstream(path.toStdString()) << text; }

// `text` with its one occurrence of `from` replaced by `to` (empty, with a
// warning that names it, when it is not there exactly once).
inline std::string with_replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    qWarning("'%s' is not in the text exactly once", from.c_str());
    return {};
  }
  return text.replace(at, from.size(), to);
}

// Types into a field and leaves it with Return, as a user does.
inline void type_into(QLineEdit* edit, const QString& text) {
  edit->setFocus();
  edit->selectAll();
  QTest::keyClicks(edit, text);
  QTest::keyClick(edit, Qt::Key_Return);
}

// A small case that runs to its end in a second or two (compaction_snapshots
// on a quarter of its footprint).
inline QString small_scenario(const QTemporaryDir& dir, long long steps) {
  std::string text = read(example("compaction_snapshots.yaml"));
  text = with_replaced(text, "count: 1200", "count: 250");
  text = with_replaced(text, "box: {x: 120 um, y: 120 um}", "box: {x: 60 um, y: 60 um}");
  text = with_replaced(text, "run: {steps: 4000}", "run: {steps: " + std::to_string(steps) + "}");
  text = with_replaced(text, "output: {every: 200}", "output: {every: 50}");
  const QString path = dir.filePath("small.yaml");
  write(path, text);
  return path;
}

// A compaction process (plate to 20 bar, hold, release) on 150 particles:
// about 11 000 steps, a second on two cores; it saves a state every 1000 steps.
inline const char* kSmallCompaction = R"(caldem: 1
name: small-compaction
seed: 11
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m3, youngs_modulus: 210 GPa, poisson_ratio: 0.3}
box: {x: 60 um, y: 60 um}
particles:
  insert: {count: 150, diameters: [8 um, 10 um, 12 um], number_fractions: [0.25, 0.5, 0.25], height: 110 um, min_gap: 0.08 um, material: grain}
walls:
  - {name: collector, z: 0 um, facing: up, material: steel}
  - {name: plate, z: 110 um, facing: down, material: steel}
contacts:
  - {between: ["*", "*"], model: hertz_mindlin, restitution: 0.5, friction: 0.4}
process:
  compaction:
    plate: plate
    speed: 1 m/s
    stages:
      - {pressure: 20 bar}
      - {hold: 1 us}
time_step: {rayleigh_fraction: 0.2}
run: {steps: 200000}
output: {every: 100, state_every: 1000}
neighbor: {skin: 2 um}
)";

inline QString small_compaction(const QTemporaryDir& dir) {
  const QString path = dir.filePath("small_compaction.yaml");
  write(path, kSmallCompaction);
  return path;
}

// A recipe that builds in well under a second: gimenez2018 C1 on a 40 um x 40 um section.
inline QString small_recipe(const QTemporaryDir& dir) {
  const std::string text =
      with_replaced(read(example("gimenez2018_c1.yaml")), "box: {x: 150 um, y: 150 um}", "box: {x: 40 um, y: 40 um}");
  const QString path = dir.filePath("small_recipe.yaml");
  write(path, text);
  return path;
}

// Generate, as the user clicks it; a recipe whose binder bonds have no bond
// law asks first, and is answered "without bonds" (the bonds caldem run drops).
inline void click_generate(caldem::widgets::MainWindow& w) {
  w.recipe_editor()->generate_button()->click();
  if (QMessageBox* question = w.question_dialog(); question && question->isVisible())
    question->findChild<QPushButton*>("generate_without_bonds")->click();
}

inline bool wait_stopped(caldem::widgets::MainWindow& w, int timeout_ms = 60000) {
  QSignalSpy spy(&w, &caldem::widgets::MainWindow::run_stopped);
  return w.running() ? spy.wait(timeout_ms) : true;
}

// summary.json without the lines that depend on the clock.
inline std::string without_clock(const std::string& text) {
  std::stringstream in(text), out;
  for (std::string line; std::getline(in, line);)
    if (line.find("wall_time_s") == std::string::npos && line.find("per_second") == std::string::npos)
      out << line << '\n';
  return out.str();
}

// The test program: the OpenGL format VTK's view needs, settings kept apart
// from the user's (QStandardPaths' test mode), then the test cases of `Tests`.
template <class Tests>
int run(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  Tests tests;
  return QTest::qExec(&tests, argc, argv);
}

}  // namespace gui_test
