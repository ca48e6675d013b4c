// The process editor: each wall of the scenario with its height and its list
// of motion stages; each stage's form is built from its description
// (process_descriptors.h). Edits are reported as key paths under `walls`.
#pragma once

#include <QWidget>

#include "core/io/scenario.h"
#include "widgets/param_form.h"
#include "widgets/scenario_document.h"

class QVBoxLayout;

namespace caldem::widgets {

class ProcessEditor : public QWidget {
  Q_OBJECT
 public:
  explicit ProcessEditor(QWidget* parent = nullptr);
  void build(const ScenarioDocument& doc, const Scenario& scenario);

 signals:
  void scalar_edited(const caldem::widgets::YamlPath& path, const QString& file_text);
  void node_replaced(const caldem::widgets::YamlPath& path, const YAML::Node& node);
  void stage_removed(const caldem::widgets::YamlPath& path);

 private:
  QVBoxLayout* layout_;
  QWidget* stage_widget(const YAML::Node& stage, const WallStage& resolved, int wall, int index);
};

}  // namespace caldem::widgets
