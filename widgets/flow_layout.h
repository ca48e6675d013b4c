// A layout that places its widgets in a row and wraps them onto the next row
// when the row is full, like words in a paragraph: the view's display
// controls take two rows in a wide window and four in a narrow one instead of
// setting the window's minimum width. (Qt ships this only as an example.)
#pragma once

#include <vector>

#include <QLayout>

namespace caldem::widgets {

class FlowLayout : public QLayout {
 public:
  explicit FlowLayout(QWidget* parent = nullptr, int spacing = 6);
  ~FlowLayout() override;
  void addItem(QLayoutItem* item) override;
  int count() const override { return static_cast<int>(items_.size()); }
  QLayoutItem* itemAt(int index) const override;
  QLayoutItem* takeAt(int index) override;
  Qt::Orientations expandingDirections() const override { return {}; }
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int width) const override { return arrange(QRect(0, 0, width, 0), false); }
  void setGeometry(const QRect& rect) override;
  QSize sizeHint() const override;
  QSize minimumSize() const override;
  // A break: the next widget starts a new row.
  void add_break();

 private:
  std::vector<QLayoutItem*> items_;
  std::vector<int> breaks_;  // indices of items that start a row
  int spacing_;
  int arrange(const QRect& rect, bool place) const;
};

}  // namespace caldem::widgets
