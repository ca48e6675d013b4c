#include "widgets/gravity_editor.h"

#include <cstdio>

#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>

#include "core/io/units.h"

namespace caldem::widgets {

namespace {

const ParamDesc& gravity_desc() {
  static const ParamDesc d{
      "gravity", dim::acceleration, "m/s2", 0.0, -1e300, 1e300, true, true, "a body force on every particle"};
  return d;
}

const char* kAxes[3] = {"x", "y", "z"};

// A component as the file is to give it: zero as the docs write it ("0"), a
// number in m/s2, a value with another unit converted to m/s2; what the units
// cannot read, as typed (the loader then says what is wrong with it).
QString file_component(const QString& typed) {
  const QString t = typed.trimmed();
  if (t.isEmpty()) return "0";
  bool number = false;
  double si = t.toDouble(&number);
  if (!number) {
    try {
      si = parse_value(t.toStdString(), gravity_desc().dimension);
    } catch (const std::exception&) {
      return t;
    }
  }
  return si == 0.0 ? QString("0") : QString::fromStdString(file_text(gravity_desc(), si));
}

// A component as its field shows it: the number in m/s2, or the file's text
// when the units cannot read it (the loader's message says why).
QString shown_component(const QString& file_text) {
  try {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", parse_value(file_text.toStdString(), gravity_desc().dimension));
    return buf;
  } catch (const std::exception&) {
    return file_text;
  }
}

bool is_zero(const QString& file_text) {
  try {
    return parse_value(file_text.toStdString(), gravity_desc().dimension) == 0.0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

GravityEditor::GravityEditor(QWidget* parent) : QGroupBox("Gravity", parent), message_(new MessageLabel(this, 3)) {
  setObjectName("gravity_group");
  auto* grid = new QGridLayout(this);
  const QString help =
      "gravity: a body force on every particle, [x, y, z] in m/s2 (a value with its own unit is converted).\n"
      "All three zero or empty: no gravity, the key is left out of the file.\nEsc: back to the last valid value";
  for (int k = 0; k < 3; ++k) {
    auto* label = new QLabel(kAxes[k], this);
    auto* edit = new QLineEdit(this);
    edit->setObjectName(QString("gravity_%1").arg(kAxes[k]));
    edit->setMinimumWidth(60);
    edit->setToolTip(help);
    edit->setProperty("caldem_help", help);
    edit->setProperty("caldem_field", QString("gravity %1").arg(kAxes[k]));
    revert_on_escape(edit, [this] { revert(); });
    connect(edit, &QLineEdit::editingFinished, this, &GravityEditor::commit);
    grid->addWidget(label, 0, 2 * k);
    grid->addWidget(edit, 0, 2 * k + 1);
    grid->setColumnStretch(2 * k + 1, 1);
    edits_[k] = edit;
  }
  grid->addWidget(new QLabel("m/s2", this), 0, 6);
  auto* earth = new QPushButton("Earth, -z", this);
  earth->setObjectName("gravity_earth");
  earth->setToolTip("[0, 0, -9.81 m/s2]");
  auto* off = new QPushButton("Off", this);
  off->setObjectName("gravity_off");
  off->setToolTip("no gravity: the key is taken out of the file");
  auto* buttons = new QHBoxLayout();
  buttons->addWidget(earth);
  buttons->addWidget(off);
  buttons->addStretch(1);
  grid->addLayout(buttons, 1, 0, 1, 7);
  connect(earth, &QPushButton::clicked, this, [this] {
    const QString values[3] = {"0", "0", "-9.81"};
    for (int k = 0; k < 3; ++k) edits_[k]->setText(values[k]);
    commit();
  });
  connect(off, &QPushButton::clicked, this, [this] {
    for (QLineEdit* e : edits_) e->setText("0");
    commit();
  });
  grid->addWidget(message_, 2, 0, 1, 7);
  message_->setObjectName("gravity_problem");
  auto* note = new QLabel("A body force on every particle (off by default: at micrometres it is small beside the "
                          "contact forces). It applies at the next Reset.",
                          this);
  note->setWordWrap(true);
  note->setStyleSheet("color: #555;");
  grid->addWidget(note, 3, 0, 1, 7);
}

void GravityEditor::build(const ScenarioDocument& doc) {
  const YamlPath key{std::string("gravity")};
  const bool given = doc.sequence_size(key) == 3;
  for (int k = 0; k < 3; ++k) {
    const std::string text = given ? doc.scalar({std::string("gravity"), k}, "0") : std::string("0");
    file_[k] = QString::fromStdString(text);
    shown_[k] = shown_component(file_[k]);
    edits_[k]->setText(shown_[k]);
    field_problems().mark(edits_[k], {});
  }
  message_->show_message({});
}

void GravityEditor::commit() {
  std::array<QString, 3> out;
  bool changed = false, off = true;
  for (int k = 0; k < 3; ++k) {
    const bool typed = edits_[k]->text().trimmed() != shown_[k];
    changed |= typed;
    out[k] = typed ? file_component(edits_[k]->text()) : file_[k];
    off &= is_zero(out[k]);
  }
  if (!changed) {  // typed back to what the document has
    show_verdict({});
    return;
  }
  sent_ = out;
  emit edited(off ? QStringList() : QStringList{out[0], out[1], out[2]});
}

void GravityEditor::show_verdict(const QString& problem) {
  for (int k = 0; k < 3; ++k) {
    const bool typed = edits_[k]->text().trimmed() != shown_[k];
    if (problem.isEmpty()) {
      if (typed) {
        file_[k] = sent_[k];
        shown_[k] = shown_component(sent_[k]);
        edits_[k]->setText(shown_[k]);
      }
      field_problems().mark(edits_[k], {});
    } else {
      field_problems().mark(edits_[k], typed ? QString("gravity %1: %2").arg(kAxes[k], problem) : QString());
    }
  }
  message_->show_message(problem);
}

void GravityEditor::revert() {
  for (int k = 0; k < 3; ++k) {
    edits_[k]->setText(shown_[k]);
    field_problems().mark(edits_[k], {});
  }
  message_->show_message({});
}

}  // namespace caldem::widgets
