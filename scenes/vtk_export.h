// ParaView files: particles as a .vtp point cloud with all their fields,
// contacts and bonds as .vtp lines with their force, and .pvd time series
// that list them. VTK XML writers, each file written to a temporary name and
// renamed into place.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "scenes/snapshot.h"

namespace caldem::scenes {

// Points in metres with id, phase, radius, velocity, displacement,
// contact_force, coordination (and stress, temperature when computed).
void write_particles_vtp(const SceneSnapshot& s, const std::string& path);
// Contacts as lines between centres (split at periodic boundaries) with
// force [N] and normalised_force (ge2022 eq. 35); bonds likewise with
// bond_radius and intact (0/1), broken bonds at their break point.
void write_contacts_vtp(const SceneSnapshot& s, const std::string& path);

// A .pvd collection: (time, file relative to the .pvd) entries, rewritten in full at each add.
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& relative_file);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace caldem::scenes
