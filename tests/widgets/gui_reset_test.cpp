// Reset as the user meets it: after Generate it keeps the built structure and
// takes every edit made since (run length, contact laws); after an edit of the
// recipe it says the structure is from before it; and Reset or Open right
// after Run stops that run (tests/widgets/gui_fixture.h).
#include <QAction>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QToolBar>
#include <QUndoStack>

#include "gui_fixture.h"
#include "widgets/contact_editor.h"
#include "widgets/main_window.h"
#include "widgets/param_form.h"
#include "widgets/recipe_editor.h"
#include "widgets/vtk_view.h"

using caldem::widgets::MainWindow;
using caldem::widgets::ParamField;
using namespace gui_test;

namespace {

// A tool bar button (Run, Reset, ...), clicked.
void click_tool(MainWindow& w, const QString& text) {
  for (QAction* a : w.findChild<QToolBar*>("run_toolbar")->actions())
    if (a->text() == text) return a->trigger();
  qWarning("no tool bar button '%s'", qPrintable(text));
}

// The recipe of `file` opened and generated, as the user does it.
bool open_and_generate(MainWindow& w, const QString& file) {
  if (!w.open_file(file)) return false;
  QSignalSpy finished(&w, &MainWindow::generation_finished);
  click_generate(w);
  return finished.wait(120000) && finished.front().front().toString() == "done";
}

// Run to the end into `out`: the final particles it wrote, empty when it wrote none.
std::string run_to_end(MainWindow& w, const QString& out) {
  w.set_output_dir(out);
  QSignalSpy written(&w, &MainWindow::outputs_written);
  click_tool(w, "Run");
  if (!written.wait(120000)) return {};
  return read(out + "/particles_final.csv");
}

}  // namespace

class GuiResetTest : public QObject {
  Q_OBJECT
 private slots:
  void ResetAfterGenerateTakesTheRunStepsTypedSince() {
    QTemporaryDir dir;
    TestWindow w;
    QVERIFY(open_and_generate(w, small_recipe(dir)));
    const size_t n = w.generated()->particles.size();
    w.show_editor("Output");
    ParamField* steps = w.output_form()->field("run steps");
    QVERIFY(steps != nullptr);
    type_into(steps->edit(), "123");
    QVERIFY2(w.status_text().contains("applies at the next Reset"), qPrintable(w.status_text()));
    click_tool(w, "Reset");
    QTRY_VERIFY2_WITH_TIMEOUT(w.status_text().contains("step 0 / 123"), qPrintable(w.status_text()), 20000);
    // The generated structure is what it runs, to the new end.
    QTRY_VERIFY_WITH_TIMEOUT(w.view()->snapshot() != nullptr && w.view()->snapshot()->size() == n, 20000);
    QVERIFY(!run_to_end(w, dir.filePath("gui")).empty());
    QCOMPARE(w.current_step(), int64_t(123));
  }

  void ResetAfterGenerateRunsTheContactLawEditedSince() {
    // The edited run is the one a fresh Generate of the edited file gives
    // (same seed, same structure), and not the run before the edit.
    QTemporaryDir dir;
    TestWindow w;
    QVERIFY(open_and_generate(w, small_recipe(dir)));
    const std::string before_edit = run_to_end(w, dir.filePath("before"));
    type_into(w.contact_editor()->params(0)->field("restitution")->edit(), "0.9");
    QCOMPARE(w.scenario()->contacts.front().params.at("restitution"), 0.9);
    click_tool(w, "Reset");
    QTRY_COMPARE_WITH_TIMEOUT(w.current_step(), int64_t(0), 20000);
    const std::string after_edit = run_to_end(w, dir.filePath("after"));
    const QString edited_file = dir.filePath("edited.yaml");
    QVERIFY(w.save_to(edited_file));

    TestWindow fresh;
    QVERIFY(open_and_generate(fresh, edited_file));
    QCOMPARE(fresh.scenario()->contacts.front().params.at("restitution"), 0.9);
    const std::string fresh_run = run_to_end(fresh, dir.filePath("fresh"));
    QVERIFY(!before_edit.empty() && !after_edit.empty() && !fresh_run.empty());
    QVERIFY2(after_edit != before_edit, "the restitution edit changed nothing the run wrote");
    QVERIFY2(after_edit == fresh_run, "Reset after the edit did not run what Generate of the edited file runs");
  }

  void ResetAfterARecipeEditSaysTheStructureIsFromBeforeIt() {
    QTemporaryDir dir;
    TestWindow w;
    QVERIFY(open_and_generate(w, small_recipe(dir)));
    const size_t n = w.generated()->particles.size();
    auto* thickness = w.recipe_editor()->findChild<QLineEdit*>("param_thickness");
    QVERIFY(thickness != nullptr);
    type_into(thickness, QString::number(thickness->text().toDouble() * 1.2));
    click_tool(w, "Reset");
    // The structure the user sees is kept, and the status says it is not the edited recipe's.
    QVERIFY2(w.status_text().contains("generated before the recipe was edited"), qPrintable(w.status_text()));
    QVERIFY2(w.status_text().contains("Generate"), qPrintable(w.status_text()));
    QTRY_VERIFY_WITH_TIMEOUT(w.view()->snapshot() != nullptr && w.view()->snapshot()->size() == n, 20000);
    QCOMPARE(w.generated()->particles.size(), n);
    // The edit undone, the structure matches the recipe again.
    w.undo_stack()->undo();
    click_tool(w, "Reset");
    QVERIFY2(w.status_text().startsWith("reset to time 0 |"), qPrintable(w.status_text()));
  }

  void ResetOrOpenRightAfterRunStopsThatRun() {
    // Run, then Reset before the engine began the run: the run does not go
    // on (here it would take hours) behind the new engine.
    QTemporaryDir dir;
    TestWindow w;
    const QString file = small_scenario(dir, 10'000'000'000LL);
    QVERIFY(w.open_file(file));
    click_tool(w, "Run");
    click_tool(w, "Reset");
    QVERIFY(wait_stopped(w, 20000));
    QTRY_VERIFY2_WITH_TIMEOUT(w.status_text().contains("step 0 / "), qPrintable(w.status_text()), 20000);
    // Run, then Open: likewise.
    click_tool(w, "Run");
    QVERIFY(w.open_file(file));
    QVERIFY(wait_stopped(w, 20000));
    QVERIFY(!w.running());
  }
};

int main(int argc, char** argv) { return gui_test::run<GuiResetTest>(argc, argv); }

#include "gui_reset_test.moc"
