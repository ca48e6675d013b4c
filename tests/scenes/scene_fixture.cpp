#include "scene_fixture.h"

#include "app/offscreen.h"

#include <filesystem>
#include <stdexcept>

#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

namespace caldem::scenes::testing {

SceneSnapshot lattice_snapshot() {
  SceneSnapshot s;
  s.version = next_snapshot_version();
  s.scenario_name = "lattice";
  s.time = 1.5e-6;
  s.step = 300;
  s.box_x = s.box_y = 60e-6;
  s.material_names = {"nmc", "cbd"};
  const int n = 6, layers = 2;
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        s.id.push_back(static_cast<uint32_t>(s.id.size()));
        s.material.push_back((x + y) % 2);
        s.radius.push_back(4e-6 + 2e-6 * x / (n - 1));
        s.position.push_back({(x + 0.5) * 10e-6, (y + 0.5) * 10e-6, (z + 0.6) * 10e-6});
        s.displacement.push_back({0, 0, -0.5e-6 * z});
        s.velocity.push_back({0, 0, -0.01 * z});
      }
  for (int z = 0; z < layers; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const uint32_t i = (z * n + y) * n + x, j = (z * n + y) * n + (x + 1) % n;
        const int8_t shift = x + 1 == n ? 1 : 0;
        s.contacts.push_back({i, j, {shift, 0}, 1e-3 * (1 + y)});
      }
  derive_particle_contact_fields(s);
  s.walls = {{"collector", 0.0, +1, 0.0}, {"plate", 22e-6, -1, -0.2}};
  s.strain = 0.1;
  return s;
}

Image read_png(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such PNG: " + path);
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  Image im;
  int dims[3];
  data->GetDimensions(dims);
  im.width = dims[0];
  im.height = dims[1];
  const int comps = data->GetNumberOfScalarComponents();
  const auto* src = static_cast<const unsigned char*>(data->GetScalarPointer());
  im.rgb.resize(static_cast<size_t>(im.width) * im.height * 3);
  for (size_t k = 0; k < static_cast<size_t>(im.width) * im.height; ++k)
    for (int c = 0; c < 3; ++c) im.rgb[3 * k + c] = src[comps * k + c];
  return im;
}

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "caldem_scenes_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

vtkRenderWindow* offscreen_window() {
  static app::OffscreenWindow offscreen(320, 240);
  return offscreen.window();
}

}  // namespace caldem::scenes::testing
