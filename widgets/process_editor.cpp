#include "widgets/process_editor.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "widgets/process_descriptors.h"

namespace caldem::widgets {

ProcessEditor::ProcessEditor(QWidget* parent) : QWidget(parent), layout_(new QVBoxLayout(this)) {}

namespace {

std::string stage_kind(const YAML::Node& stage) {
  for (const ProcessStageDesc& d : process_stage_kinds())
    if (stage[d.kind]) return d.kind;
  return "hold";
}

// The SI values of a stage as the loader read them.
std::map<std::string, double> stage_values(const WallStage& st) {
  std::map<std::string, double> v;
  v["velocity"] = st.velocity;
  v["move_to"] = st.target;
  v["speed"] = st.speed;
  v["steps"] = static_cast<double>(st.steps);
  v["time"] = st.duration;
  return v;
}

YAML::Node default_stage(const ProcessStageDesc& d) {
  YAML::Node n(YAML::NodeType::Map);
  n.SetStyle(YAML::EmitterStyle::Flow);
  if (d.kind_is_flag) n[d.kind] = true;
  for (const ParamDesc& p : d.params) n[p.name] = file_text(p, p.default_value);
  if (d.kind != "move_to") n["steps"] = "1000";
  return n;
}

}  // namespace

QWidget* ProcessEditor::stage_widget(const YAML::Node& stage, const WallStage& resolved, int wall, int index) {
  auto* frame = new QWidget(this);
  auto* v = new QVBoxLayout(frame);
  v->setContentsMargins(12, 2, 0, 6);
  auto* head = new QHBoxLayout();
  auto* label = new QLabel(QString("stage %1").arg(index + 1), frame);
  auto* kind = new QComboBox(frame);
  kind->setObjectName(QString("stage_kind_%1_%2").arg(wall).arg(index));
  for (const ProcessStageDesc& d : process_stage_kinds()) {
    kind->addItem(QString::fromStdString(d.label), QString::fromStdString(d.kind));
    kind->setItemData(kind->count() - 1, QString::fromStdString(d.help), Qt::ToolTipRole);
  }
  const std::string k = stage_kind(stage);
  kind->setCurrentIndex(kind->findData(QString::fromStdString(k)));
  head->addWidget(label);
  head->addWidget(kind, 1);
  v->addLayout(head);

  const ProcessStageDesc* desc = find_process_stage(k);
  std::vector<ParamDesc> params = desc ? desc->params : std::vector<ParamDesc>{};
  if (stage["time"]) params.push_back(stage_time_param());
  else if (stage["steps"] || k != "move_to") params.push_back(stage_steps_param());
  auto* form = new ParamForm(frame);
  form->build(params, stage_values(resolved));
  v->addWidget(form);
  const YamlPath base{std::string("walls"), wall, std::string("motion"), index};
  connect(form, &ParamForm::edited, this, [this, base](const QString& name, double, const QString& text) {
    YamlPath p = base;
    p.push_back(name.toStdString());
    emit scalar_edited(p, text);
  });
  connect(kind, &QComboBox::currentIndexChanged, this, [this, kind, base](int) {
    if (const ProcessStageDesc* d = find_process_stage(kind->currentData().toString().toStdString()))
      emit node_replaced(base, default_stage(*d));
  });
  return frame;
}

void ProcessEditor::build(const ScenarioDocument& doc, const Scenario& scenario) {
  while (QLayoutItem* item = layout_->takeAt(0)) {
    if (item->widget()) item->widget()->deleteLater();
    delete item;
  }
  const YAML::Node walls = doc.root()["walls"];
  auto* note = new QLabel(
      "Wall motion: stages run in order; after the last one the wall stays. Changes apply at the next Reset.", this);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  layout_->addWidget(note);
  if (!walls || !walls.IsSequence()) {
    layout_->addStretch(1);
    return;
  }
  for (size_t i = 0; i < walls.size() && i < scenario.walls.size(); ++i) {
    const WallSpec& w = scenario.walls[i];
    const int wall = static_cast<int>(i);
    auto* group = new QGroupBox(QString::fromStdString(w.name + (w.normal_sign > 0 ? "  (collector, facing up)"
                                                                                   : "  (plate, facing down)")),
                                this);
    auto* v = new QVBoxLayout(group);
    auto* z_form = new ParamForm(group);
    z_form->build({{"z", dim::length, "um", 0.0, -1e300, 1e300, true, true, "initial height of the wall"}},
                  {{"z", w.z}});
    v->addWidget(z_form);
    connect(z_form, &ParamForm::edited, this, [this, wall](const QString&, double, const QString& text) {
      emit scalar_edited({std::string("walls"), wall, std::string("z")}, text);
    });
    const YAML::Node motion = walls[i]["motion"];
    const size_t stages = motion && motion.IsSequence() ? motion.size() : 0;
    for (size_t j = 0; j < stages && j < w.stages.size(); ++j)
      v->addWidget(stage_widget(motion[j], w.stages[j], wall, static_cast<int>(j)));
    auto* buttons = new QHBoxLayout();
    auto* add = new QPushButton("Add stage", group);
    auto* remove = new QPushButton("Remove last", group);
    remove->setEnabled(stages > 0);
    buttons->addWidget(add);
    buttons->addWidget(remove);
    buttons->addStretch(1);
    v->addLayout(buttons);
    connect(add, &QPushButton::clicked, this, [this, wall, stages] {
      emit node_replaced({std::string("walls"), wall, std::string("motion"), static_cast<int>(stages)},
                         default_stage(*find_process_stage("hold")));
    });
    connect(remove, &QPushButton::clicked, this, [this, wall, stages] {
      emit stage_removed({std::string("walls"), wall, std::string("motion"), static_cast<int>(stages) - 1});
    });
    layout_->addWidget(group);
  }
  layout_->addStretch(1);
}

}  // namespace caldem::widgets
