// Particles as shaded spheres: glyph spheres (vtkGlyph3DMapper, print
// quality) or sphere splats (vtkPointGaussianMapper, about eight times faster
// on the software renderer), coloured by a chosen quantity.
#pragma once

#include <string>

#include <vtkSmartPointer.h>

#include "core/io/render_spec.h"
#include "scenes/snapshot.h"

#include <vtkActor.h>
#include <vtkScalarsToColors.h>

namespace caldem::scenes {

class ParticlesLayer {
 public:
  ParticlesLayer();
  vtkActor* actor() const { return actor_; }
  // Rebuilds only when the snapshot or a parameter it depends on changed.
  void update(const SceneSnapshot& s, const RenderView& v);
  vtkScalarsToColors* lookup_table() const;
  const std::string& scalar_title() const { return title_; }
  size_t drawn() const { return drawn_; }

 private:
  struct Key {
    uint64_t version = 0;
    ColorBy color_by{};
    std::string color_map;
    std::optional<std::array<double, 2>> range;
    ParticleStyle style{};
    double opacity = 0.0;
    ClipSpec clip;
    bool operator==(const Key&) const = default;
  };
  std::optional<Key> key_;
  vtkSmartPointer<vtkActor> actor_;
  vtkSmartPointer<vtkScalarsToColors> lut_;
  std::string title_;
  size_t drawn_ = 0;
};

// True when the particle's centre lies in the view's slab (always without a clip).
inline bool in_slab(const ClipSpec& clip, const Vec3& p) {
  if (!clip.enabled) return true;
  const double x = clip.axis == 0 ? p.x : clip.axis == 1 ? p.y : p.z;
  return x >= clip.min && x <= clip.max;
}

}  // namespace caldem::scenes
