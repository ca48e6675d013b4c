// Bonds: intact bonds as thin cylinders of their bond radius between the
// centres (split across periodic boundaries), broken bonds as small markers
// where they broke, a crack map (gimenez2018 fig. 10, ge2022 fig. 8). The
// bond models of a later issue fill SceneSnapshot::bonds; until then it is empty.
#pragma once

#include <optional>

#include <vtkSmartPointer.h>

#include "core/io/render_spec.h"
#include "scenes/snapshot.h"

#include <vtkActor.h>

namespace caldem::scenes {

class BondsLayer {
 public:
  BondsLayer();
  vtkActor* intact_actor() const { return intact_; }
  vtkActor* broken_actor() const { return broken_; }
  void update(const SceneSnapshot& s, const RenderView& v);
  size_t intact_drawn() const { return intact_drawn_; }
  size_t broken_drawn() const { return broken_drawn_; }

 private:
  struct Key {
    uint64_t version = 0;
    ClipSpec clip;
    bool operator==(const Key&) const = default;
  };
  std::optional<Key> key_;
  vtkSmartPointer<vtkActor> intact_, broken_;
  size_t intact_drawn_ = 0, broken_drawn_ = 0;
};

}  // namespace caldem::scenes
