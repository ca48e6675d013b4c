// The main window's editors: the five tabs (Recipe, Materials, Contacts,
// Process, Output) and what each editor's signals do to the document
// (main_window.h; the edits themselves are in main_window_edits.cpp).
#include "widgets/main_window.h"

#include <set>

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QTabWidget>
#include <QVBoxLayout>

#include "core/io/yaml_reader.h"
#include "widgets/contact_editor.h"
#include "widgets/contact_presets.h"
#include "widgets/material_editor.h"
#include "widgets/param_form.h"
#include "widgets/process_editor.h"
#include "widgets/recipe_editor.h"

namespace caldem::widgets {

namespace {

QScrollArea* scrolled(QWidget* w) {
  auto* area = new QScrollArea();
  area->setWidget(w);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  // The editors fit the panel's width; a scroll bar is the fallback for a very narrow one.
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  return area;
}

// A new particle phase of mass fraction 0: a name no phase has, and a
// material no other phase uses when there is one (else the first phase's).
YAML::Node new_phase_node(const ScenarioDocument& doc, const Scenario& s) {
  const YamlPath list{std::string("electrode"), std::string("phases")};
  const size_t n = doc.sequence_size(list);
  std::set<std::string> names, materials;
  for (size_t k = 0; k < n; ++k) {
    YamlPath p = list;
    p.emplace_back(static_cast<int>(k));
    p.emplace_back(std::string("name"));
    names.insert(doc.scalar(p));
    p.back() = std::string("material");
    if (doc.has(p)) materials.insert(doc.scalar(p));
  }
  std::string name = "phase" + std::to_string(n + 1);
  for (int k = 2; names.count(name); ++k) name = "phase" + std::to_string(n + k);
  std::string material = materials.empty() ? std::string() : *materials.begin();
  std::set<int> walls;
  for (const WallSpec& w : s.walls) walls.insert(w.material);
  for (size_t m = 0; m < s.materials.size(); ++m)
    if (!materials.count(s.materials[m].name) && !walls.count(static_cast<int>(m))) {
      material = s.materials[m].name;
      break;
    }
  if (material.empty() && !s.materials.empty()) material = s.materials.front().name;
  YAML::Node size(YAML::NodeType::Map);
  size.SetStyle(YAML::EmitterStyle::Flow);
  size["x10"] = "5 um";
  size["x50"] = "10 um";
  size["x90"] = "20 um";
  size["classes"] = "5";
  YAML::Node phase(YAML::NodeType::Map);
  phase["name"] = name;
  phase["material"] = material;
  phase["mass_fraction"] = "0";
  phase["size"] = size;
  return phase;
}

}  // namespace

QWidget* MainWindow::build_editors() {
  tabs_ = new QTabWidget();
  tabs_->setMinimumWidth(370);  // its five tabs side by side
  recipe_ = new RecipeEditor();
  materials_ = new MaterialEditor();
  contacts_ = new ContactEditor();
  process_ = new ProcessEditor();
  std::vector<std::string> examples;
  for (const QString& f : example_files()) examples.push_back(f.toStdString());
  contacts_->set_presets(contact_presets(examples));
  tabs_->addTab(scrolled(recipe_), "Recipe");
  tabs_->addTab(scrolled(materials_), "Materials");
  tabs_->addTab(scrolled(contacts_), "Contacts");
  tabs_->addTab(scrolled(process_), "Process");
  tabs_->addTab(scrolled(build_output_tab()), "Output");

  connect(recipe_, &RecipeEditor::scalar_edited, this,
          [this](const YamlPath& p, const QString& t) { edit_scalar(p, t, true); });
  connect(recipe_, &RecipeEditor::generate_requested, this, &MainWindow::generate);
  connect(recipe_, &RecipeEditor::phase_added, this, [this] {
    const YamlPath list{std::string("electrode"), std::string("phases")};
    YamlPath at = list;
    at.push_back(static_cast<int>(doc_.sequence_size(list)));
    change("add a phase", [&] { doc_.set_node(at, new_phase_node(doc_, *scenario_)); });
    recipe_restructured("phase added (mass fraction 0)");
  });
  connect(recipe_, &RecipeEditor::phase_removed, this, [this](int phase) {
    change(QString("remove phase %1").arg(phase + 1), [&] {
      doc_.remove({std::string("electrode"), std::string("phases"), phase});
    });
    recipe_restructured(QString("phase %1 removed").arg(phase + 1));
  });
  connect(recipe_, &RecipeEditor::cancel_requested, this, &MainWindow::cancel_generation);
  connect(materials_, &MaterialEditor::scalar_edited, this, [this](const YamlPath& p, const QString& t) {
    if (edit_scalar(p, t, true).isEmpty()) {
      show_message(QString("%1 = %2: it applies at the next Reset").arg(QString::fromStdString(path_text(p)), t));
      recipe_->build(doc_, *scenario_);  // the phases' densities, the implied count
    }
  });
  connect(contacts_, &ContactEditor::param_edited, this, [this](int entry, const QString& key, const QString& text) {
    edit_scalar({std::string("contacts"), entry, key.toStdString()}, text, false);
    contact_changed(entry, key);
  });
  connect(contacts_, &ContactEditor::bond_param_edited, this,
          [this](int entry, const QString& key, const QString& text) {
            edit_scalar({std::string("contacts"), entry, std::string("bond"), key.toStdString()}, text, false);
            contact_changed(entry, "bond " + key);
          });
  connect(contacts_, &ContactEditor::model_changed, this, [this](int entry, const QString& model) {
    const YamlPath base{std::string("contacts"), entry};
    const ContactModelDesc* desc = find_contact_model(model.toStdString());
    change(QString("contact %1 model %2").arg(entry).arg(model), [&] {
      // Parameters the new model does not take would make the file invalid.
      std::vector<std::string> drop;
      for (const auto& kv : doc_.root()["contacts"][entry]) {
        const std::string key = kv.first.as<std::string>();
        if (key == "between" || key == "model" || key == "bond") continue;
        bool known = false;
        for (const ParamDesc& p : desc->params) known |= p.name == key;
        if (!known) drop.push_back(key);
      }
      for (const std::string& key : drop) doc_.remove({std::string("contacts"), entry, key});
      doc_.set_scalar({std::string("contacts"), entry, std::string("model")}, model.toStdString());
    });
    contact_changed(entry, "model " + model);
  });
  connect(contacts_, &ContactEditor::bond_model_changed, this, [this](int entry, const QString& model) {
    const YamlPath path{std::string("contacts"), entry, std::string("bond")};
    change(QString("contact %1 bond %2").arg(entry).arg(model.isEmpty() ? "none" : model), [&] {
      if (model.isEmpty()) {
        doc_.remove(path);
      } else {
        YAML::Node bond(YAML::NodeType::Map);
        bond.SetStyle(YAML::EmitterStyle::Flow);
        bond["model"] = model.toStdString();
        doc_.set_node(path, bond);
      }
    });
    contact_changed(entry, model.isEmpty() ? QString("no bonds") : "bond " + model);
  });
  connect(contacts_, &ContactEditor::preset_chosen, this,
          [this](int entry, int preset) { apply_contact_preset(entry, contacts_->presets().at(preset)); });
  connect(contacts_, &ContactEditor::entry_removed, this, [this](int entry) {
    change(QString("remove contact entry %1").arg(entry), [&] { doc_.remove({std::string("contacts"), entry}); });
    contacts_restructured(QString("contact entry %1 removed").arg(entry));
  });
  connect(contacts_, &ContactEditor::entry_added, this, [this](const QString& a, const QString& b) {
    YAML::Node between(YAML::NodeType::Sequence);
    between.SetStyle(YAML::EmitterStyle::Flow);
    between.push_back(a.toStdString());
    between.push_back(b.toStdString());
    YAML::Node entry(YAML::NodeType::Map);
    entry["between"] = between;
    entry["model"] = contact_models().front().name;
    const int n = static_cast<int>(doc_.sequence_size({std::string("contacts")}));
    change(QString("add contact entry %1 - %2").arg(a, b), [&] { doc_.set_node({std::string("contacts"), n}, entry); });
    contacts_restructured(QString("contact entry %1 - %2 added").arg(a, b));
  });

  connect(process_, &ProcessEditor::scalar_edited, this, [this](const YamlPath& p, const QString& t) {
    const QString problem = edit_scalar(p, t, true);
    process_->show_problem(problem);
    if (problem.isEmpty())
      show_message(QString("%1 = %2: it applies at the next Reset").arg(QString::fromStdString(path_text(p)), t));
  });
  connect(process_, &ProcessEditor::node_replaced, this, [this](const YamlPath& p, const YAML::Node& n) {
    change("change " + QString::fromStdString(path_text(p)), [&] { doc_.set_node(p, n); });
    process_restructured();
  });
  connect(process_, &ProcessEditor::node_removed, this, [this](const YamlPath& p) {
    change("remove " + QString::fromStdString(path_text(p)), [&] { doc_.remove(p); });
    process_restructured();
  });
  connect(process_, &ProcessEditor::gravity_edited, this, [this](const QStringList& components) {
    const QString problem = edit_gravity(components);
    process_->gravity_editor()->show_verdict(problem);
  });
  connect(process_, &ProcessEditor::rigid_changed, this, &MainWindow::set_wall_rigid);
  connect(process_, &ProcessEditor::key_swapped, this,
          [this](const YamlPath& from, const YamlPath& to, const QString& text) {
            change("give " + QString::fromStdString(path_text(to)), [&] {
              doc_.remove(from);
              doc_.set_scalar(to, text.toStdString());
            });
            process_restructured();
          });
  return tabs_;
}

void MainWindow::show_editor(const QString& tab) {
  for (int i = 0; i < tabs_->count(); ++i)
    if (tabs_->tabText(i).compare(tab, Qt::CaseInsensitive) == 0) tabs_->setCurrentIndex(i);
}

QWidget* MainWindow::build_output_tab() {
  auto* w = new QWidget();
  auto* v = new QVBoxLayout(w);
  auto* run_box = new QGroupBox("Run and outputs", w);
  auto* rv = new QVBoxLayout(run_box);
  output_form_ = new ParamForm(run_box);
  output_form_->setObjectName("output_form");
  rv->addWidget(output_form_);
  connect(output_form_, &ParamForm::edited, this, [this](const QString& name, double, const QString& text) {
    static const std::map<std::string, YamlPath> paths = {
        {"run steps", {std::string("run"), std::string("steps")}},
        {"run time", {std::string("run"), std::string("time")}},
        {"output every", {std::string("output"), std::string("every")}},
        {"state every", {std::string("output"), std::string("state_every")}},
        {"snapshot every", {std::string("render"), std::string("snapshot_every")}},
        {"paraview every", {std::string("render"), std::string("paraview_every")}}};
    const auto it = paths.find(name.toStdString());
    if (it != paths.end() && edit_scalar(it->second, text, true).isEmpty())
      show_message(QString("%1 = %2: it applies at the next Reset").arg(name, text));
  });
  auto* dir_box = new QGroupBox("Output folder", w);
  auto* dv = new QVBoxLayout(dir_box);
  auto* dir_row = new QHBoxLayout();
  out_dir_edit_ = new QLineEdit(dir_box);
  out_dir_edit_->setObjectName("output_dir");
  out_dir_edit_->setToolTip("Where a run that reaches its end writes timeseries.csv, particles_final.csv, "
                            "summary.json and the pictures (as caldem run does)");
  auto* browse = new QPushButton("Choose...", dir_box);
  dir_row->addWidget(out_dir_edit_, 1);
  dir_row->addWidget(browse);
  dv->addLayout(dir_row);
  out_dir_note_ = new QLabel(dir_box);
  out_dir_note_->setWordWrap(true);
  out_dir_note_->setStyleSheet("color: #555;");
  dv->addWidget(out_dir_note_);
  connect(out_dir_edit_, &QLineEdit::editingFinished, this, [this] {
    const QString dir = out_dir_edit_->text().trimmed();
    if (dir.isEmpty() || dir == out_dir_) return out_dir_edit_->setText(out_dir_);
    set_output_dir(QDir::isRelativePath(dir) ? QDir(QFileInfo(out_dir_).absolutePath()).absoluteFilePath(dir) : dir);
    show_message("output folder: " + out_dir_);
  });
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Output folder", QFileInfo(out_dir_).absolutePath());
    if (!dir.isEmpty()) set_output_dir(dir);
  });
  v->addWidget(run_box);
  v->addWidget(dir_box);
  auto* note = new QLabel(
      "A scenario run to its end writes the same files, with the same values, as <tt>caldem run</tt>, and the "
      "snapshots, plots and ParaView files its <tt>render:</tt> section asks for. File &gt; Export writes a "
      "picture of the view at any size and the live curves (CSV, PNG).",
      w);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  v->addWidget(note);
  v->addStretch(1);
  return w;
}

}  // namespace caldem::widgets
