#include "widgets/material_editor.h"

#include <set>

#include <QGroupBox>
#include <QLabel>
#include <QVBoxLayout>

namespace caldem::widgets {

namespace {

// Who uses material m: the particles (or the recipe's phases), walls, tools, the process.
QString used_by(const Scenario& s, int m) {
  QStringList uses;
  std::set<std::string> phases;
  if (s.electrode)
    for (const PhaseRecipe& p : s.electrode->phases)
      if (!p.implicit_in_bonds && p.material == m) phases.insert(p.name);
  for (const std::string& p : phases) uses << QString::fromStdString("phase " + p);
  if (phases.empty())
    for (const ParticleInit& p : s.particles)
      if (p.material == m) {
        uses << "particles";
        break;
      }
  for (const WallSpec& w : s.walls)
    if (w.material == m) uses << QString::fromStdString("wall " + w.name);
  for (const ToolSpec& t : s.tools)
    if (t.material == m) uses << QString::fromStdString(t.name);
  const std::string& name = s.materials[m].name;
  if (s.process.kind == ProcessSpec::Kind::indentation && s.process.indentation.material == name && s.tools.empty())
    uses << "punch";
  if (s.process.kind == ProcessSpec::Kind::roll && s.process.roll.material == name && s.tools.empty()) uses << "roll";
  return uses.isEmpty() ? QString("not used") : "used by " + uses.join(", ");
}

}  // namespace

MaterialEditor::MaterialEditor(QWidget* parent) : QWidget(parent), layout_(new QVBoxLayout(this)) {}

ParamForm* MaterialEditor::form(const std::string& material) const {
  for (const auto& [name, f] : forms_)
    if (name == material) return f;
  return nullptr;
}

void MaterialEditor::build(const ScenarioDocument& doc, const Scenario& scenario) {
  clear_layout_later(layout_);
  forms_.clear();
  const YAML::Node materials = doc.root()["materials"];
  if (!materials || !materials.IsMap()) {
    layout_->addStretch(1);
    return;
  }
  for (const auto& entry : materials) {
    const std::string name = entry.first.as<std::string>();
    const int m = scenario.material_index(name);
    auto* group = new QGroupBox(QString::fromStdString(name), this);
    group->setObjectName(QString::fromStdString("material_" + name));
    auto* v = new QVBoxLayout(group);
    auto* uses = new QLabel(m >= 0 ? used_by(scenario, m) : QString(), group);
    uses->setStyleSheet("color: #555;");
    uses->setWordWrap(true);
    v->addWidget(uses);
    // The values as the file gives them (so the form follows the document
    // even while the loader rejects it); the optional rows when given.
    std::vector<ParamDesc> params;
    std::map<std::string, double> values;
    for (const MaterialParam& p : material_params()) {
      const YamlPath path{std::string("materials"), name, p.desc.name};
      if (!p.required && !doc.has(path)) continue;
      params.push_back(p.desc);
      double value = p.desc.default_value;
      try {
        value = parse_value(doc.scalar(path), p.desc.dimension);
      } catch (const std::exception&) {
      }
      values[p.desc.name] = value;
    }
    auto* form = new ParamForm(group);
    form->setObjectName(QString::fromStdString("material_form_" + name));
    form->build(params, values);
    v->addWidget(form);
    connect(form, &ParamForm::edited, this, [this, name](const QString& key, double, const QString& text) {
      emit scalar_edited({std::string("materials"), name, key.toStdString()}, text);
    });
    layout_->addWidget(group);
    forms_.push_back({name, form});
  }
  auto* note = new QLabel("Materials are read when the engine is built: changes apply at the next Reset "
                          "(and to a structure at the next Generate).",
                          this);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  layout_->addWidget(note);
  layout_->addStretch(1);
}

}  // namespace caldem::widgets
