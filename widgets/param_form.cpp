#include "widgets/param_form.h"

#include <QLayout>
#include <QWidget>

#include <cmath>
#include <cstdio>

#include <QGridLayout>
#include <QRegularExpressionValidator>

#include "core/io/units.h"

namespace caldem::widgets {

double unit_scale(const ParamDesc& p) {
  if (p.unit.empty() || p.unit == "-") return 1.0;
  try {
    return parse_value("1 " + p.unit, p.dimension);
  } catch (const std::exception&) {
    return 1.0;
  }
}

namespace {
std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Whole numbers as digits, up to the largest a double holds exactly and beyond
// (a seed may be any 64-bit number).
std::string integer_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f", std::round(v));
  return buf;
}
}  // namespace

std::string file_text(const ParamDesc& p, double si_value, bool integer) {
  if (integer) return integer_text(si_value);
  if (p.unit.empty() || p.unit == "-") return number_text(si_value);
  try {
    // With its unit even when that is SI: "0.05 m/s" reads better than "0.05".
    return number_text(si_value / parse_value("1 " + p.unit, p.dimension)) + " " + p.unit;
  } catch (const std::exception&) {
    return number_text(si_value);
  }
}

QString display_text(const ParamDesc& p, double si_value, bool integer) {
  if (integer) return QString::fromStdString(integer_text(si_value));
  return QString::fromStdString(number_text(si_value / unit_scale(p)));
}

ParamField::ParamField(const ParamDesc& desc, QGridLayout* grid, int row, QWidget* parent, bool integer)
    : QObject(parent),
      desc_(desc),
      integer_(integer),
      name_(new QLabel(QString::fromStdString(desc.name), parent)),
      edit_(new QLineEdit(parent)),
      unit_(new QLabel(QString::fromStdString(desc.unit == "-" ? "" : desc.unit), parent)),
      message_(new QLabel(parent)) {
  std::string range = std::isfinite(desc.min) || std::isfinite(desc.max)
                          ? std::string(desc.min_inclusive ? "[" : "(") + file_text(desc, desc.min) + ", " +
                                file_text(desc, desc.max) + (desc.max_inclusive ? "]" : ")")
                          : "any value";
  const QString help = QString::fromStdString(desc.help + "\ndefault " + file_text(desc, desc.default_value, integer) +
                                              ", range " + range + (integer ? ", a whole number" : ""));
  name_->setToolTip(help);
  edit_->setToolTip(help);
  edit_->setObjectName(QString::fromStdString("param_" + desc.name));
  edit_->setMinimumWidth(90);
  if (integer_) {
    // Digits only: a decimal point or an exponent cannot be typed.
    edit_->setValidator(new QRegularExpressionValidator(QRegularExpression("[+-]?[0-9]*"), edit_));
    edit_->setAlignment(Qt::AlignRight);
  }
  message_->setObjectName(QString::fromStdString("message_" + desc.name));
  message_->setStyleSheet("color: #b00020;");
  message_->setWordWrap(true);
  grid->addWidget(name_, row, 0);
  grid->addWidget(edit_, row, 1);
  grid->addWidget(unit_, row, 2);
  grid->addWidget(message_, row + 1, 0, 1, 3);
  message_->hide();
  connect(edit_, &QLineEdit::editingFinished, this, &ParamField::commit);
  set_value(desc.default_value);
}

void ParamField::set_value(double si_value) {
  value_ = si_value;
  error_.clear();
  edit_->setText(display_text(desc_, si_value, integer_));
  edit_->setStyleSheet("");
  message_->hide();
}

std::string parse_field(const ParamDesc& p, const QString& text, double& si_value, bool integer) {
  const QString trimmed = text.trimmed();
  bool ok = false;
  if (integer) {
    const double v = trimmed.toDouble(&ok);
    if (!ok) return "not a whole number: '" + trimmed.toStdString() + "'";
    if (v != std::floor(v)) return "must be a whole number, got " + trimmed.toStdString();
    si_value = v;
    return p.check(si_value);
  }
  const double shown = trimmed.toDouble(&ok);
  if (ok) {
    si_value = shown * unit_scale(p);
  } else {
    // A value with its own unit ("0.2 GPa") is accepted too.
    try {
      si_value = parse_value(trimmed.toStdString(), p.dimension);
    } catch (const std::exception& e) {
      return "not a number: " + std::string(e.what());
    }
  }
  return p.check(si_value);
}

void ParamField::commit() {
  double si = 0.0;
  const std::string problem = parse_field(desc_, edit_->text(), si, integer_);
  if (!problem.empty()) {
    error_ = QString::fromStdString(desc_.name + ": " + problem);
    message_->setText(error_);
    message_->show();
    edit_->setStyleSheet("background: #fde7ea;");
    return;
  }
  error_.clear();
  message_->hide();
  edit_->setStyleSheet("");
  if (si == value_) return;
  value_ = si;
  emit edited(QString::fromStdString(desc_.name), si, QString::fromStdString(file_text(desc_, si, integer_)));
}

void ParamField::set_live(bool live) {
  if (live) connect(edit_, &QLineEdit::textEdited, this, &ParamField::commit, Qt::UniqueConnection);
  else disconnect(edit_, &QLineEdit::textEdited, this, &ParamField::commit);
}

void ParamField::remove_from(QGridLayout* grid) {
  for (QWidget* w : {static_cast<QWidget*>(name_), static_cast<QWidget*>(edit_), static_cast<QWidget*>(unit_),
                     static_cast<QWidget*>(message_)}) {
    grid->removeWidget(w);
    w->deleteLater();
  }
}

ParamForm::ParamForm(QWidget* parent) : QWidget(parent), grid_(new QGridLayout(this)) {
  grid_->setContentsMargins(0, 0, 0, 0);
  grid_->setColumnStretch(1, 1);
}

void ParamForm::build(const std::vector<ParamDesc>& params, const std::map<std::string, double>& values,
                      const std::set<std::string>& integers) {
  for (ParamField* f : fields_) {
    f->remove_from(grid_);
    f->deleteLater();
  }
  fields_.clear();
  int row = 0;
  for (const ParamDesc& p : params) {
    auto* f = new ParamField(p, grid_, row, this, integers.count(p.name) > 0);
    auto it = values.find(p.name);
    f->set_value(it != values.end() ? it->second : p.default_value);
    connect(f, &ParamField::edited, this, &ParamForm::edited);
    fields_.push_back(f);
    row += 2;
  }
}

ParamField* ParamForm::field(const std::string& name) const {
  for (ParamField* f : fields_)
    if (f->desc().name == name) return f;
  return nullptr;
}

std::map<std::string, double> ParamForm::values() const {
  std::map<std::string, double> v;
  for (ParamField* f : fields_) v[f->desc().name] = f->value();
  return v;
}

void clear_layout_later(QLayout* layout) {
  while (QLayoutItem* item = layout->takeAt(0)) {
    if (QWidget* w = item->widget()) {
      w->hide();
      w->setParent(nullptr);
      w->deleteLater();
    }
    delete item;
  }
}

}  // namespace caldem::widgets
