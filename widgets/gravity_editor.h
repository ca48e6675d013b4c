// The scenario's `gravity:` (a body force on every particle, off when the key
// is absent): three components in m/s2 side by side. The editor does not judge
// a value: it reports the three components as the file is to give them, and
// the main window asks the core loader about the document with them before it
// takes the edit (show_verdict: the loader's message, naming the key, stays
// beside the fields and the file is not changed). A component typed with its
// own unit ("-981 cm/s2") is written in m/s2, as the other fields do; one the
// units cannot read goes to the loader as typed, for its message.
#pragma once

#include <array>

#include <QGroupBox>
#include <QStringList>

#include "widgets/param_form.h"
#include "widgets/scenario_document.h"

class QLineEdit;

namespace caldem::widgets {

class GravityEditor : public QGroupBox {
  Q_OBJECT
 public:
  explicit GravityEditor(QWidget* parent = nullptr);
  void build(const ScenarioDocument& doc);  // the file's gravity, 0 0 0 when it has none
  QLineEdit* component(int axis) const { return edits_[axis]; }
  MessageLabel* message() const { return message_; }
  // After edited(): empty when the document took the edit, else the loader's
  // message (the changed fields stay red until corrected or taken back).
  void show_verdict(const QString& problem);

 signals:
  // The three components as the file is to give them ("0", "-9.81 m/s2");
  // empty when all three are zero: the key goes (no gravity).
  void edited(const QStringList& components);

 private:
  std::array<QLineEdit*, 3> edits_{};
  std::array<QString, 3> shown_;  // the fields' texts of the document
  std::array<QString, 3> file_;   // the document's own text of each component ("0" without the key)
  std::array<QString, 3> sent_;   // of the edit waiting for its verdict
  MessageLabel* message_;
  void commit();
  void revert();
};

}  // namespace caldem::widgets
