// Time per frame and peak memory of offscreen snapshots (not a test):
//   scenes_render_benchmark N spheres|splats chains|nochains [WxH] [frames]
// A jittered lattice of N spheres (radius 4-6 um) whose neighbours along x,
// y and z touch, so about 3N contacts with random forces; the strong
// network (F > mean) is drawn as force chains. Each frame is a new snapshot
// version, so every layer is rebuilt, as during a run.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "app/offscreen.h"
#include "scene_fixture.h"
#include "scenes/scene.h"

using namespace caldem;
using namespace caldem::scenes;

SceneSnapshot lattice(size_t n) {
  const int side = static_cast<int>(std::ceil(std::cbrt(n / 0.5)));  // a film half as high as wide
  const int nz = std::max(1, static_cast<int>(std::ceil(double(n) / (side * side))));
  const double a = 10e-6;
  SceneSnapshot s;
  s.version = next_snapshot_version();
  s.scenario_name = "benchmark lattice";
  s.box_x = s.box_y = side * a;
  s.material_names = {"nmc"};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side && s.size() < n; ++x) {
        s.id.push_back(s.size());
        s.material.push_back(0);
        s.radius.push_back(4e-6 + 2e-6 * u(rng));
        s.position.push_back({(x + 0.5 + 0.1 * u(rng)) * a, (y + 0.5 + 0.1 * u(rng)) * a, (z + 0.6) * a});
        s.displacement.push_back({0, 0, -1e-6 * z});
        s.velocity.push_back({0, 0, 0});
      }
  auto index = [&](int x, int y, int z) -> long {
    const long k = (static_cast<long>(z) * side + y) * side + x;
    return k < static_cast<long>(s.size()) ? k : -1;
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const long i = index(x, y, z);
        if (i < 0) continue;
        const long nb[3] = {index((x + 1) % side, y, z), index(x, (y + 1) % side, z), z + 1 < nz ? index(x, y, z + 1) : -1};
        const int8_t sx = x + 1 == side, sy = y + 1 == side;
        const std::array<int8_t, 2> shifts[3] = {{sx, 0}, {0, sy}, {0, 0}};
        for (int d = 0; d < 3; ++d)
          if (nb[d] >= 0)
            s.contacts.push_back({static_cast<uint32_t>(i), static_cast<uint32_t>(nb[d]), shifts[d], 1e-3 * -std::log(u(rng) + 1e-12)});
      }
  derive_particle_contact_fields(s);
  s.walls = {{"collector", 0.0, +1, 0.0}, {"plate", (nz + 0.2) * a, -1, -1.0}};
  return s;
}

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s N spheres|splats chains|nochains [WxH] [frames]\n", argv[0]);
    return 2;
  }
  const size_t n = std::stoul(argv[1]);
  int width = 1600, height = 1000;
  if (argc > 4) std::sscanf(argv[4], "%dx%d", &width, &height);
  const int frames = argc > 5 ? std::atoi(argv[5]) : 3;
  RenderView v;
  v.particle_style = std::string(argv[2]) == "splats" ? ParticleStyle::splats : ParticleStyle::spheres;
  v.color_by = ColorBy::contact_force;
  v.layers.force_chains = std::string(argv[3]) == "chains";
  SceneSnapshot s = lattice(n);
  app::OffscreenWindow offscreen(width, height);
  Scene scene;
  double total = 0.0, first = 0.0;
  for (int f = 0; f < frames + 1; ++f) {
    s.version = next_snapshot_version();
    const auto t0 = std::chrono::steady_clock::now();
    render_png(scene, offscreen.window(), s, v, width, height, "/tmp/caldem_render_benchmark.png");
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (f == 0) first = dt;  // shader compilation and first allocation
    else total += dt;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("%zu particles, %zu contacts, %s, %s, %dx%d: first frame %.2f s, then %.2f s/frame; peak RSS %.0f MB\n",
              s.size(), s.contacts.size(), argv[2], argv[3], width, height, first, total / frames,
              usage.ru_maxrss / 1024.0);
  return 0;
}
