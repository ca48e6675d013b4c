#include "widgets/flow_layout.h"

#include <algorithm>

#include <QWidget>

namespace caldem::widgets {

FlowLayout::FlowLayout(QWidget* parent, int spacing) : QLayout(parent), spacing_(spacing) {}

FlowLayout::~FlowLayout() {
  for (QLayoutItem* item : items_) delete item;
}

void FlowLayout::addItem(QLayoutItem* item) { items_.push_back(item); }

QLayoutItem* FlowLayout::itemAt(int index) const {
  return index >= 0 && index < count() ? items_[static_cast<size_t>(index)] : nullptr;
}

QLayoutItem* FlowLayout::takeAt(int index) {
  if (index < 0 || index >= count()) return nullptr;
  QLayoutItem* item = items_[static_cast<size_t>(index)];
  items_.erase(items_.begin() + index);
  return item;
}

void FlowLayout::add_break() { breaks_.push_back(count()); }

void FlowLayout::setGeometry(const QRect& rect) {
  QLayout::setGeometry(rect);
  arrange(rect, true);
}

QSize FlowLayout::sizeHint() const {
  // One row: as wide as everything side by side.
  int width = 0, height = 0;
  for (QLayoutItem* item : items_) {
    width += item->sizeHint().width() + spacing_;
    height = std::max(height, item->sizeHint().height());
  }
  const QMargins m = contentsMargins();
  return {width + m.left() + m.right(), height + m.top() + m.bottom()};
}

QSize FlowLayout::minimumSize() const {
  // As narrow as its widest item.
  QSize size;
  for (QLayoutItem* item : items_) size = size.expandedTo(item->minimumSize());
  const QMargins m = contentsMargins();
  return size + QSize(m.left() + m.right(), m.top() + m.bottom());
}

// Lays the items out left to right in rows within `rect` (placing them when
// `place`); returns the height used.
int FlowLayout::arrange(const QRect& rect, bool place) const {
  const QMargins m = contentsMargins();
  const QRect area = rect.adjusted(m.left(), m.top(), -m.right(), -m.bottom());
  int x = area.x(), y = area.y(), row_height = 0;
  for (int k = 0; k < count(); ++k) {
    QLayoutItem* item = items_[static_cast<size_t>(k)];
    if (item->widget() && item->widget()->isHidden()) continue;
    const QSize size = item->sizeHint();
    const bool forced = std::find(breaks_.begin(), breaks_.end(), k) != breaks_.end();
    if (x > area.x() && (forced || x + size.width() > area.right() + 1)) {
      x = area.x();
      y += row_height + spacing_;
      row_height = 0;
    }
    if (place) item->setGeometry(QRect(QPoint(x, y), size));
    x += size.width() + spacing_;
    row_height = std::max(row_height, size.height());
  }
  return y + row_height - rect.y() + m.bottom();
}

}  // namespace caldem::widgets
