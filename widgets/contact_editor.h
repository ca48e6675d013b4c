// The contact-parameter editor: one box per `contacts:` entry of the file (a
// pair of materials, or the ["*", "*"] default), with the contact model chosen
// from the registry and its parameters as typed fields, and the bond model and
// its parameters. Everything is built from the registry's descriptions, so a
// model added to core/contact/registry.cpp appears here without GUI code.
#pragma once

#include <string>
#include <vector>

#include <QComboBox>
#include <QWidget>

#include "core/io/scenario.h"
#include "widgets/param_form.h"
#include "widgets/scenario_document.h"

class QVBoxLayout;

namespace caldem::widgets {

class ContactEditor : public QWidget {
  Q_OBJECT
 public:
  explicit ContactEditor(QWidget* parent = nullptr);
  void build(const ScenarioDocument& doc, const Scenario& scenario);

  size_t entries() const { return boxes_.size(); }
  QComboBox* model_combo(size_t entry) const { return boxes_.at(entry).model; }
  QComboBox* bond_combo(size_t entry) const { return boxes_.at(entry).bond; }
  ParamForm* params(size_t entry) const { return boxes_.at(entry).params; }
  ParamForm* bond_params(size_t entry) const { return boxes_.at(entry).bond_params; }
  // The pairs of materials an entry governs (all pairs left over for "*").
  const std::vector<std::pair<int, int>>& pairs(size_t entry) const { return boxes_.at(entry).pairs; }
  // What the entry's fields say now, for the pair (a, b).
  ContactSpec spec(size_t entry, int a, int b) const;

 signals:
  // A change to write into contacts[entry] (path below it) and to send to the engine.
  void param_edited(int entry, const QString& key, const QString& file_text);
  void bond_param_edited(int entry, const QString& key, const QString& file_text);
  void model_changed(int entry, const QString& model);
  void bond_model_changed(int entry, const QString& model);  // "" for none

 private:
  struct Box {
    QWidget* frame = nullptr;
    QComboBox* model = nullptr;
    QComboBox* bond = nullptr;
    ParamForm* params = nullptr;
    ParamForm* bond_params = nullptr;
    std::vector<std::pair<int, int>> pairs;
  };
  QVBoxLayout* layout_;
  std::vector<Box> boxes_;
};

}  // namespace caldem::widgets
