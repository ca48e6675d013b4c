// Tools and the cell: the current collector and the plate as translucent
// planes over the periodic cell, and the outline of the cell. The flat punch
// and the roll segment of later issues add their shapes here.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/io/render_spec.h"
#include "scenes/snapshot.h"

#include <vtkActor.h>
class vtkPropCollection;

namespace caldem::scenes {

// The drawn extent in metres: the cell in x and y, and in z from the
// collector (or the lowest particle) to the plate (or the highest particle).
std::array<double, 6> scene_bounds(const SceneSnapshot& s);

class ToolsLayer {
 public:
  ToolsLayer();
  vtkActor* cell_box() const { return box_; }
  const std::vector<vtkSmartPointer<vtkActor>>& walls() const { return walls_; }
  void update(const SceneSnapshot& s);

 private:
  std::optional<uint64_t> version_;
  vtkSmartPointer<vtkActor> box_;
  std::vector<vtkSmartPointer<vtkActor>> walls_;
};

}  // namespace caldem::scenes
