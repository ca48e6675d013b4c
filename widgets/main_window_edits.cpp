// The main window's edits of the document, with Undo, and the Generate of a
// recipe (main_window.h).
#include "widgets/main_window.h"

#include <filesystem>
#include <set>

#include <QMessageBox>
#include <QPushButton>
#include <QUndoCommand>

#include "core/io/yaml_reader.h"
#include "core/run/prepare.h"
#include "widgets/contact_editor.h"
#include "widgets/engine_worker.h"
#include "widgets/live_plots.h"
#include "widgets/material_editor.h"
#include "widgets/param_form.h"
#include "widgets/process_editor.h"
#include "widgets/recipe_editor.h"

namespace caldem::widgets {

namespace fs = std::filesystem;

// One change of the document for Undo: its text before and after. The change
// is made when it is pushed (redo is then a no-op); keystrokes of one field
// (the same merge key) fold into one step.
class DocumentChange : public QUndoCommand {
 public:
  DocumentChange(MainWindow* window, const QString& what, std::string before, std::string after, QString merge)
      : QUndoCommand(what),
        window_(window),
        before_(std::move(before)),
        after_(std::move(after)),
        merge_(std::move(merge)) {}
  void undo() override { window_->restore_document(before_, "undone: " + text()); }
  void redo() override {
    if (done_) return window_->restore_document(after_, "redone: " + text());
    done_ = true;
  }
  int id() const override { return merge_.isEmpty() ? -1 : 1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const DocumentChange*>(other);
    if (o->merge_ != merge_) return false;
    after_ = o->after_;
    setObsolete(after_ == before_);
    return true;
  }

 private:
  MainWindow* window_;
  std::string before_, after_;
  QString merge_;
  bool done_ = false;
};

namespace {

bool same_law(const ContactSpec& a, const ContactSpec& b) {
  return a.material_a == b.material_a && a.material_b == b.material_b && a.model == b.model && a.params == b.params &&
         a.bond_model == b.bond_model && a.bond_params == b.bond_params;
}

// The bond law that goes with a recipe's bond criterion (core/generate/recipe.h).
std::string bond_law_for(BondCriterion c) { return c == BondCriterion::ge2022 ? "parallel_bond" : "hertzian_bond"; }

bool recipe_bonds_dropped(const Scenario& s) {
  return s.electrode && s.electrode->bonds && s.particles.empty() && !names_a_bond_law(s);
}

}  // namespace

// ---- edits

void MainWindow::change(const QString& what, const std::function<void()>& edit, const QString& merge) {
  const std::string before = doc_.text();
  edit();
  if (doc_.text() == before) return;
  undo_->push(new DocumentChange(this, what, before, doc_.text(), merge));
  refresh_title();
}

void MainWindow::restore_document(const std::string& text, const QString& what) {
  pause();
  const std::optional<Scenario> before = scenario_;
  doc_.replace_text(text);
  QString problem;
  try {
    scenario_ = doc_.resolve();
  } catch (const std::exception& e) {
    problem = e.what();
  }
  rebuild_editors();
  refresh_title();
  if (!problem.isEmpty()) {
    recipe_->refresh(nullptr, problem);
    contacts_->show_problem(problem);
    process_->show_problem(problem);
    show_message(what + ": " + problem, true);
    return;
  }
  // The contact laws reach the engine between steps, as an edit of them does;
  // everything else applies at the next Reset.
  bool laws = false;
  for (const ContactSpec& c : scenario_->contacts) {
    bool same = false;
    if (before)
      for (const ContactSpec& b : before->contacts) same |= same_law(c, b);
    if (same) continue;
    worker_->queue_contact(c);
    laws = true;
  }
  if (laws) {
    last_edit_ = what;
    if (!running_) plots_->mark_edit(what);
  }
  show_message(what + (laws ? " (the contact laws applied between steps)" : ""));
}

QString MainWindow::edit_scalar(const YamlPath& path, const QString& text, bool resolve_now) {
  const QString key = QString::fromStdString(path_text(path));
  try {
    change(
        key + " = " + text, [&] { doc_.set_scalar(path, text.toStdString()); }, key);
  } catch (const std::exception& e) {
    show_message(e.what(), true);
    return e.what();
  }
  if (!resolve_now) return {};
  try {
    scenario_ = doc_.resolve();
    recipe_->refresh(&*scenario_, {});
    show_message(QString("%1 = %2").arg(key, text));
    return {};
  } catch (const std::exception& e) {
    recipe_->refresh(nullptr, e.what());
    show_message(e.what(), true);
    return e.what();
  }
}

QString MainWindow::edit_gravity(const QStringList& components) {
  const YamlPath key{std::string("gravity")};
  auto apply = [&](ScenarioDocument& d) {
    // Off is the key taken out, not zeros written: a file without gravity
    // means none, and setting then clearing it gives back the file as it was.
    if (components.isEmpty()) return d.remove(key);
    if (d.sequence_size(key) == 3) {  // each component in place
      for (int k = 0; k < 3; ++k) d.set_scalar({std::string("gravity"), k}, components[k].toStdString());
      return;
    }
    YAML::Node g(YAML::NodeType::Sequence);
    g.SetStyle(YAML::EmitterStyle::Flow);
    for (const QString& c : components) g.push_back(c.toStdString());
    d.set_node(key, g);
  };
  const QString what = components.isEmpty() ? QString("gravity off") : "gravity = [" + components.join(", ") + "]";
  ScenarioDocument candidate = doc_;  // edits clone the tree: doc_ is not touched
  try {
    apply(candidate);
    candidate.resolve();
  } catch (const std::exception& e) {
    // Refused for a problem this edit brings; one the document had before is
    // not blamed on the gravity (it is shown where it was made).
    QString before;
    try {
      doc_.resolve();
    } catch (const std::exception& b) {
      before = b.what();
    }
    if (before != e.what()) {
      show_message(what + " refused: " + e.what(), true);
      return e.what();
    }
  }
  change(what, [&] { apply(doc_); });
  try {
    scenario_ = doc_.resolve();
    show_message(what + ": it applies at the next Reset");
  } catch (const std::exception& e) {
    show_message(e.what(), true);
  }
  return {};
}

void MainWindow::set_wall_rigid(int wall, bool rigid) {
  const YamlPath path{std::string("walls"), wall, std::string("rigid")};
  const QString name = QString::fromStdString(doc_.scalar({std::string("walls"), wall, std::string("name")}));
  // Unticked, the key goes: a wall is not rigid unless its entry says so.
  const QString what = QString("wall %1 %2").arg(name, rigid ? "rigid" : "not rigid");
  change(what, [&] {
    if (rigid) doc_.set_scalar(path, "true");
    else doc_.remove(path);
  });
  try {
    scenario_ = doc_.resolve();
    show_message(what + ": it applies at the next Reset");
  } catch (const std::exception& e) {
    show_message(e.what(), true);
  }
}

void MainWindow::recipe_restructured(const QString& what) {
  QString problem;
  try {
    scenario_ = doc_.resolve();
    show_message(what);
  } catch (const std::exception& e) {
    problem = e.what();
    show_message(problem, true);
  }
  recipe_->build(doc_, *scenario_);
  if (!problem.isEmpty()) recipe_->refresh(nullptr, problem);
}

void MainWindow::contacts_restructured(const QString& what) {
  QString problem;
  try {
    scenario_ = doc_.resolve();
    show_message(what + ": it applies at the next Reset");
  } catch (const std::exception& e) {
    problem = e.what();
    show_message(problem, true);
  }
  contacts_->build(doc_, *scenario_);
  contacts_->show_problem(problem);
}

// A change of the process's structure (its kind, a stage added or removed):
// the editor is rebuilt from the document, valid or not, with the loader's verdict.
void MainWindow::process_restructured() {
  QString problem;
  try {
    scenario_ = doc_.resolve();
    show_message("process changed: it applies at the next Reset");
  } catch (const std::exception& e) {
    problem = e.what();
    show_message(problem, true);
  }
  process_->build(doc_, *scenario_);
  process_->show_problem(problem);
}

void MainWindow::apply_contact_preset(int entry, const ContactPreset& preset) {
  const YamlPath base{std::string("contacts"), entry};
  auto at = [&base](const std::string& key) {
    YamlPath p = base;
    p.push_back(key);
    return p;
  };
  change(QString::fromStdString("contact " + std::to_string(entry) + " preset " + preset.label()), [&] {
    // The entry becomes the preset's: keys it lacks go (they take their defaults), its keys are set in place.
    std::vector<std::string> drop;
    for (const auto& kv : doc_.root()["contacts"][entry]) {
      const std::string key = kv.first.as<std::string>();
      bool keep = key == "between" || key == "model" || (key == "bond" && preset.bond.IsDefined());
      for (const auto& [k, text] : preset.params) keep = keep || k == key;
      if (!keep) drop.push_back(key);
    }
    for (const std::string& key : drop) doc_.remove(at(key));
    doc_.set_scalar(at("model"), preset.model);
    for (const auto& [key, text] : preset.params) doc_.set_scalar(at(key), text);
    if (preset.bond.IsDefined()) doc_.set_node(at("bond"), preset.bond);
  });
  contacts_restructured(QString::fromStdString("preset " + preset.label()));
  if (contacts_->problem_label()->isHidden()) contact_changed(entry, QString::fromStdString("preset " + preset.file));
}

void MainWindow::contact_changed(int entry, const QString& what) {
  refresh_title();
  for (auto [a, b] : contacts_->pairs(entry)) {
    const ContactSpec spec = contacts_->spec(entry, a, b);
    // Kept in the resolved scenario, and sent to the engine between steps.
    for (ContactSpec& c : scenario_->contacts)
      if ((c.material_a == a && c.material_b == b) || (c.material_a == b && c.material_b == a)) c = spec;
    worker_->queue_contact(spec);
  }
  last_edit_ = what;
  show_message(QString("contact %1 changed: %2 (applied between steps)").arg(entry).arg(what));
  if (!running_) {
    // Paused: the change is applied before the next step; mark it now.
    plots_->mark_edit(what);
  }
}

// ---- generate

void MainWindow::generate() {
  if (!scenario_ || !scenario_->electrode || generating_) return;
  if (refuse_while_invalid("generate")) return;
  if (!recipe_bonds_dropped(*scenario_)) return start_generation();
  // The recipe makes binder bonds, but they carry load only through a bond
  // law of their pair (run/prepare.h): without one they would be dropped.
  const std::string law = bond_law_for(scenario_->electrode->bonds->criterion);
  QStringList entries;
  for (int k : bonded_entries()) {
    const YAML::Node between = doc_.root()["contacts"][k]["between"];
    entries << QString::fromStdString(between[0].as<std::string>() + " - " + between[1].as<std::string>());
  }
  if (question_) question_->deleteLater();
  question_ = new QMessageBox(
      QMessageBox::Question, "The binder bonds need a bond law",
      QString("The recipe makes binder bonds (%1 criterion), but no contact entry names a bond law, so the bonds "
              "would carry no load and are dropped, as caldem run drops them.\n\nAdd %2 (at the registry's "
              "defaults; the Contacts tab shows them) to the entry of %3 and generate?")
          .arg(QString::fromStdString(law == "parallel_bond" ? "ge2022" : "gimenez2018"), QString::fromStdString(law),
               entries.isEmpty() ? QString("the particles' pairs") : entries.join(", ")),
      QMessageBox::NoButton, this);
  question_->setObjectName("bond_law_question");
  QPushButton* add =
      question_->addButton(QString("Add %1 and generate").arg(QString::fromStdString(law)), QMessageBox::AcceptRole);
  add->setObjectName("add_bond_law");
  add->setEnabled(!entries.isEmpty());
  QPushButton* without = question_->addButton("Generate without bonds", QMessageBox::DestructiveRole);
  without->setObjectName("generate_without_bonds");
  question_->addButton(QMessageBox::Cancel);
  connect(question_, &QMessageBox::buttonClicked, this, [this, add, without](QAbstractButton* b) {
    if (b == add) add_bond_law_and_generate();
    else if (b == without) start_generation();
    else show_message("generation not started");
  });
  question_->open();
}

// The contact entries whose every pair is of two bonded materials (the
// materials of the recipe's particle phases): where the binder bonds act.
std::vector<int> MainWindow::bonded_entries() const {
  std::set<int> bonded;
  for (const PhaseRecipe& p : scenario_->electrode->phases)
    if (!p.implicit_in_bonds) bonded.insert(p.material);
  std::vector<int> out;
  for (size_t k = 0; k < contacts_->entries(); ++k) {
    bool particles_only = !contacts_->pairs(k).empty();
    for (auto [a, b] : contacts_->pairs(k)) particles_only &= bonded.count(a) && bonded.count(b);
    if (particles_only) out.push_back(static_cast<int>(k));
  }
  return out;
}

void MainWindow::add_bond_law_and_generate() {
  if (!scenario_ || !scenario_->electrode || !scenario_->electrode->bonds) return;
  const std::string law = bond_law_for(scenario_->electrode->bonds->criterion);
  const std::vector<int> entries = bonded_entries();
  change(QString::fromStdString("add the bond law " + law), [&] {
    for (int k : entries) {
      YAML::Node bond(YAML::NodeType::Map);
      bond.SetStyle(YAML::EmitterStyle::Flow);
      bond["model"] = law;
      doc_.set_node({std::string("contacts"), k, std::string("bond")}, bond);
    }
  });
  contacts_restructured(QString::fromStdString("bond law " + law + " added"));
  if (!scenario_->electrode || recipe_bonds_dropped(*scenario_)) return;
  start_generation();
}

void MainWindow::start_generation() {
  if (!scenario_ || !scenario_->electrode || generating_) return;
  pause();
  generating_ = true;
  const uint64_t id = ++generation_;
  cancel_generation_ = std::make_shared<std::atomic<bool>>(false);
  recipe_->set_generating(true);
  show_message("generating the electrode structure...");
  const bool dropped = recipe_bonds_dropped(*scenario_);
  // The build runs on its own thread; it polls the flag between growth steps
  // and posts its progress and its result back to this (GUI) thread.
  const std::string recipe = recipe_key();
  QThread* thread = QThread::create([this, s = *scenario_, cancel = cancel_generation_, id, dropped, recipe]() mutable {
    BuildProgress progress;
    progress.cancelled = [cancel] { return cancel->load(); };
    progress.fraction = [this, id](double done) {
      QMetaObject::invokeMethod(this, [this, id, done] {
        if (id == generation_) recipe_->set_progress(done);
      });
    };
    QString outcome = "done", problem;
    try {
      prepare_scenario(s, progress);
    } catch (const BuildCancelled&) {
      outcome = "cancelled";
    } catch (const std::exception& e) {
      outcome = "failed";
      problem = e.what();
    }
    QMetaObject::invokeMethod(this, [this, id, outcome, problem, dropped, recipe, g = std::move(s)] {
      if (id != generation_) return;  // a newer document or build took over
      generating_ = false;
      const std::string resume = std::exchange(resume_after_generate_, {});
      if (outcome == "done") {
        QString counts = QString("%1 particles, %2 bonds").arg(g.particles.size()).arg(g.bonds.size());
        if (dropped) counts += " (no bond law)";
        recipe_->set_generating(false, counts, true);
        generated_ = g;
        generated_recipe_ = recipe;
        resume_from_ = resume;
        // With the edits made while it was built, as a Reset takes them.
        QString note;
        try {
          start_engine(on_generated_structure(note));
        } catch (const std::exception& e) {
          show_error("The process cannot be set up on the generated structure", e.what());
          emit generation_finished("failed");
          return;
        }
        QString message = "generated " + counts + " (kept for this session; caldem generate writes them as CSV files)";
        if (dropped)
          message = "generated " + QString("%1 particles").arg(g.particles.size()) +
                    "; the recipe's binder bonds were dropped: no contact entry names a bond law (Contacts tab)";
        if (!resume.empty()) message = "generated again; continuing " + QString::fromStdString(resume);
        show_message(message + note, !note.isEmpty());
      } else if (outcome == "cancelled") {
        recipe_->set_generating(false, "cancelled");
        show_message("generation cancelled: the scenario is as it was");
      } else {
        recipe_->set_generating(false, "failed");
        show_error("Generation failed", problem);
      }
      emit generation_finished(outcome);
    });
  });
  connect(thread, &QThread::finished, thread, &QObject::deleteLater);
  std::erase_if(generate_threads_, [](const QPointer<QThread>& t) { return t.isNull(); });
  generate_threads_.push_back(thread);
  thread->start();
}

void MainWindow::cancel_generation() {
  if (!generating_ || !cancel_generation_) return;
  cancel_generation_->store(true);
  recipe_->set_cancelling();
  show_message("cancelling the generation: it stops at its next growth step");
}

}  // namespace caldem::widgets
