// GUI tests of caldem-gui's main window, run under Xvfb by tests/widgets/xvfb_run.sh
// (the test command starts its own X server, so CI needs no display).
#include <filesystem>
#include <fstream>
#include <sstream>

#include <QAbstractButton>
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>

#include <yaml-cpp/yaml.h>

#include "core/io/scenario_loader.h"
#include "core/run/runner.h"
#include "widgets/contact_editor.h"
#include "widgets/live_plots.h"
#include "widgets/main_window.h"
#include "widgets/recipe_editor.h"
#include "widgets/vtk_view.h"

using caldem::widgets::MainWindow;
namespace fs = std::filesystem;

namespace {

QString example(const char* name) { return QString(CALDEM_RESOURCE_DIR) + "/scenarios/" + name; }

std::string read(const QString& path) {
  std::ifstream in(path.toStdString());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string emitted(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

// Types into a parameter field and leaves it, as a user does.
void type_into(QLineEdit* edit, const QString& text) {
  edit->setFocus();
  edit->selectAll();
  QTest::keyClicks(edit, text);
  QTest::keyClick(edit, Qt::Key_Return);
}

// A small case that runs to its end in a second or two.
QString small_scenario(const QTemporaryDir& dir, int steps) {
  std::string text = read(example("compaction_snapshots.yaml"));
  auto replace = [&](const std::string& a, const std::string& b) { text.replace(text.find(a), a.size(), b); };
  replace("count: 1200", "count: 250");
  replace("box: {x: 120 um, y: 120 um}", "box: {x: 60 um, y: 60 um}");
  replace("run: {steps: 4000}", "run: {steps: " + std::to_string(steps) + "}");
  replace("output: {every: 200}", "output: {every: 50}");
  const QString path = dir.filePath("small.yaml");
  std::ofstream(path.toStdString()) << text;
  return path;
}

bool wait_stopped(MainWindow& w, int timeout_ms = 60000) {
  QSignalSpy spy(&w, &MainWindow::run_stopped);
  return w.running() ? spy.wait(timeout_ms) : true;
}

}  // namespace

class GuiTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void ContactEditSavesExactlyThatKey() {
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(example("compaction_snapshots.yaml")));
    auto* contacts = w.contact_editor();
    QCOMPARE(contacts->entries(), size_t(1));
    type_into(contacts->params(0)->field("friction")->edit(), "0.3");
    QVERIFY(w.document().modified());
    QTemporaryDir dir;
    const QString out = dir.filePath("edited.yaml");
    QVERIFY(w.save_to(out));
    // The saved document is the original with that one key changed.
    YAML::Node original = YAML::LoadFile(example("compaction_snapshots.yaml").toStdString());
    original["contacts"][0]["friction"] = "0.3";
    QCOMPARE(emitted(YAML::LoadFile(out.toStdString())), emitted(original));
    const caldem::Scenario s = caldem::load_scenario_file(out.toStdString());
    QCOMPARE(s.contacts.front().params.at("friction"), 0.3);
  }

  void OpenedAndSavedUnchangedIsTheSameScenario() {
    MainWindow w;
    w.set_ask_on_close(false);
    for (const QString& file : MainWindow::example_files()) {
      QVERIFY2(w.open_file(file), qPrintable(file));
      QTemporaryDir dir;
      const QString out = dir.filePath(fs::path(file.toStdString()).filename().c_str());
      QVERIFY(!w.document().modified());
      QVERIFY(w.save_to(out));
      QCOMPARE(emitted(YAML::LoadFile(out.toStdString())), emitted(YAML::LoadFile(file.toStdString())));
    }
  }

  void BadValueShowsItsValidationMessage() {
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(example("compaction_snapshots.yaml")));
    caldem::widgets::ParamField* restitution = w.contact_editor()->params(0)->field("restitution");
    type_into(restitution->edit(), "1.5");
    QVERIFY(!restitution->valid());
    QTRY_VERIFY(restitution->message()->isVisible());
    QVERIFY2(restitution->message()->text().contains("must be in (0, 1]"), qPrintable(restitution->message()->text()));
    QVERIFY(!w.document().modified());  // nothing written
    type_into(restitution->edit(), "0.6");
    QVERIFY(restitution->valid());
    QVERIFY(!restitution->message()->isVisible());
  }

  void RunPauseAndStepCountStepsAndPlot() {
    QTemporaryDir dir;
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(small_scenario(dir, 1000000)));  // never reaches its end here
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.run();
    QTRY_VERIFY_WITH_TIMEOUT(w.current_step() >= 200, 60000);
    w.pause();
    QVERIFY(wait_stopped(w));
    const int64_t paused_at = w.current_step();
    QVERIFY(paused_at >= 200);
    QVERIFY(w.plots()->points() > 1);
    QTest::qWait(300);
    QCOMPARE(w.current_step(), paused_at);  // paused means paused
    w.step_n(200);
    QVERIFY(wait_stopped(w));
    QCOMPARE(w.current_step(), paused_at + 200);
    QVERIFY(w.status_text().contains(QString("step %1").arg(paused_at + 200)));
    w.reset();
    QTRY_COMPARE_WITH_TIMEOUT(w.current_step(), int64_t(0), 10000);
  }

  void ViewRendersANonBlankFrame() {
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(example("compaction_snapshots.yaml")));
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY_WITH_TIMEOUT(w.view()->snapshot() != nullptr, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(w.view()->frames() > 0, 10000);
    const QImage frame = w.view()->grabFramebuffer();
    QVERIFY(!frame.isNull());
    // The background is white: count pixels that are not, and distinct colours.
    int64_t drawn = 0;
    QSet<QRgb> colours;
    for (int y = 0; y < frame.height(); y += 2)
      for (int x = 0; x < frame.width(); x += 2) {
        const QRgb p = frame.pixel(x, y);
        if (qRed(p) < 240 || qGreen(p) < 240 || qBlue(p) < 240) ++drawn;
        colours.insert(p);
      }
    const double fraction = drawn / (frame.width() * frame.height() / 4.0);
    QVERIFY2(fraction > 0.1, qPrintable(QString("only %1 of the frame is drawn").arg(fraction)));
    QVERIFY(colours.size() > 50);
    QTemporaryDir dir;
    QVERIFY(w.view()->save_png(dir.filePath("view.png")));
    QVERIFY(QFileInfo(dir.filePath("view.png")).size() > 1000);
  }

  void MalformedFileShowsTheLoaderMessageAndChangesNothing() {
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(example("compaction_snapshots.yaml")));
    const std::string before = w.document().text();
    const std::string name_before = w.scenario()->name;
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.yaml");
    std::string text = read(example("compaction_snapshots.yaml"));
    text.replace(text.find("restitution: 0.5"), 16, "restitution: 2.5");
    std::ofstream(bad.toStdString()) << text;
    QVERIFY(!w.open_file(bad));
    QMessageBox* box = w.error_dialog();
    QVERIFY(box != nullptr);
    QTRY_VERIFY(box->isVisible());
    const QString message = box->text();
    QVERIFY2(message.contains("bad.yaml") && message.contains("restitution") && message.contains("line"),
             qPrintable(message));
    box->button(QMessageBox::Ok)->click();  // auto-dismissed
    QTRY_VERIFY(w.error_dialog() == nullptr);
    QCOMPARE(w.document().text(), before);
    QCOMPARE(w.scenario()->name, name_before);
    QCOMPARE(QString::fromStdString(w.document().file()), example("compaction_snapshots.yaml"));
  }

  void ParameterChangedWhileRunningReachesTheEngineAndIsMarked() {
    QTemporaryDir dir;
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(small_scenario(dir, 1000000)));
    w.run();
    QTRY_VERIFY_WITH_TIMEOUT(w.current_step() >= 50, 60000);
    type_into(w.contact_editor()->params(0)->field("friction")->edit(), "0.1");
    QTRY_VERIFY_WITH_TIMEOUT(w.plots()->edit_marks() >= 1, 20000);
    w.pause();
    QVERIFY(wait_stopped(w));
    QCOMPARE(w.scenario()->contacts.front().params.at("friction"), 0.1);
  }

  void RunToTheEndWritesTheFilesOfCaldemRun() {
    QTemporaryDir dir;
    const QString file = small_scenario(dir, 300);
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(file));
    w.set_output_dir(dir.filePath("gui"));
    QSignalSpy written(&w, &MainWindow::outputs_written);
    w.run();
    QVERIFY(written.wait(60000));
    caldem::RunOptions options;
    options.out_dir = dir.filePath("headless").toStdString();
    caldem::run_scenario(caldem::load_scenario_file(file.toStdString()), options);
    for (const char* f : {"timeseries.csv", "particles_final.csv"})
      QCOMPARE(read(dir.filePath(QString("gui/") + f)), read(dir.filePath(QString("headless/") + f)));
    // summary.json: the same values apart from the wall-clock ones.
    auto without_clock = [](std::string text) {
      std::stringstream in(text), out;
      for (std::string line; std::getline(in, line);)
        if (line.find("wall_time_s") == std::string::npos && line.find("per_second") == std::string::npos)
          out << line << '\n';
      return out.str();
    };
    QCOMPARE(without_clock(read(dir.filePath("gui/summary.json"))),
             without_clock(read(dir.filePath("headless/summary.json"))));
  }

  void RecipeImpliesAParticleCountAsTheUserTypes() {
    MainWindow w;
    w.set_ask_on_close(false);
    w.show();
    QVERIFY(w.open_file(example("gimenez2018_c1.yaml")));
    QLabel* count = w.recipe_editor()->count_label();
    QVERIFY(count != nullptr);
    QVERIFY2(count->text().contains("implied particle count"), qPrintable(count->text()));
    const QString before = count->text();
    auto* thickness = w.recipe_editor()->findChild<QLineEdit*>("param_thickness");
    QVERIFY(thickness != nullptr);
    const double t = thickness->text().toDouble();
    thickness->setFocus();
    thickness->selectAll();
    QTest::keyClicks(thickness, QString::number(t * 2));  // no Return: it updates while typing
    QTRY_VERIFY(count->text() != before);
    QVERIFY(w.document().modified());
  }

  void ProcessEditorIsBuiltFromStageDescriptions() {
    MainWindow w;
    w.set_ask_on_close(false);
    QVERIFY(w.open_file(example("compaction_snapshots.yaml")));
    auto* kind = w.findChild<QComboBox*>("stage_kind_1_0");
    QVERIFY(kind != nullptr);
    QCOMPARE(kind->currentData().toString(), QString("velocity"));
    QVERIFY(kind->count() >= 3);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  GuiTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "gui_test.moc"
