// caldem bench: the peer benchmark of ../shared/peers (in.calender.lmp) run by
// caldem's engine on the same packing files: Hertz-Mindlin, e = 0.5, mu = 0.4,
// E = 1 GPa, nu = 0.3, rho = 2200, dt = 0.2 Rayleigh times of the smallest
// sphere, skin 2 um, top wall from 120 um at 2 m/s for 3000 steps ("compact"),
// then at 0.02 m/s ("dense", 1.2e8 particle-steps in all). Each configuration
// runs in its own process so that its peak memory is its own. --law eepa runs
// the same case with an adhesive, plastic EEPA law instead (no LAMMPS peer).
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "app/arguments.h"
#include "app/commands.h"
#include "core/contact/registry.h"
#include "core/engine/engine.h"
#include "core/engine/time_step.h"
#include "core/io/particle_files.h"
#include "core/parallel/launch.h"
#ifdef CALDEM_MPI
#include "core/parallel/decomposed_run.h"
#endif

namespace caldem::app {

namespace {

const char* kBenchHelp = R"(caldem bench [--n 10000,100000] [--threads 1,2] [--reps 1] [--data DIR]
             [--dense-steps S] [--profile on] [--bonds Z] [--memory on]
             [--law hertz|eepa]

Runs the peer calendering benchmark (../shared/peers/in.calender.lmp) on the
packing files DIR/data.nN written by ../shared/peers/gen_packing.py
(bench/make_packings.sh makes them) and prints, per N and thread count, the
particle-steps per second of both stages, the mean coordination number and the
top-wall force at the end of each stage (compare ../shared/peers/RESULTS.md),
and the peak resident memory, pairs per particle and neighbour rebuilds.
--dense-steps shortens the dense stage (default 1.2e8 / N steps); --profile on
prints the share of each engine stage in the dense stage. --bonds Z runs the
dense stage as a bonded bed: after the compaction the closest pairs get
parallel bonds, Z / 2 per particle (bond coordination Z), and a new engine
continues from the compacted state (for the memory and speed of bonded beds).
--memory on prints the resident memory and its peak during each phase (set-up,
compaction, bonding, bonded set-up, dense stage) in bytes per particle.
--law eepa runs both stages with the EEPA law (ge2022 eqs. 3-16) instead of
Hertz-Mindlin: e = 0.5, mu = 0.4 as the peer case, n = 1.5, lambda_p = 0.5,
surface energy 0.1 J/m2, X = 1.5 (for the speed of plastic, adhesive beds;
LAMMPS has no such law).

Under mpirun (`mpirun -np 2 caldem bench --n 10000 --threads 1`) the same
case runs decomposed over the ranks (docs/parallel.md), one thread each;
rank 0 prints the stages as above (threads shown as ranks x 1) and, per
stage and step, the payload a rank handed to MPI for the others (mean over
the ranks, most of one) and the time spent in MPI calls, waiting included.
--profile, --memory and --bonds are not run under mpirun.
)";

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(static_cast<int>(parse_whole("a list", item, 1, 100000000)));
  return out;
}

Scenario peer_scenario(const std::string& data_file, int64_t dense_steps, bool eepa) {
  Scenario s;
  s.name = "peer-" + std::filesystem::path(data_file).filename().string();
  s.source_file = data_file;
  s.materials.push_back({"grain", 2200.0, 1.0e9, 0.3});
  const LammpsData data = read_lammps_data(data_file);
  s.box_x = data.hi[0] - data.lo[0];
  s.box_y = data.hi[1] - data.lo[1];
  for (const ParticleRecord& r : data.particles) {
    ParticleInit p;
    p.position = {r.position.x - data.lo[0], r.position.y - data.lo[1], r.position.z};
    p.radius = r.radius;
    s.particles.push_back(p);
  }
  WallSpec bottom{"collector", 0.0, 0, +1, {}};
  WallSpec top{"plate", 120e-6, 0, -1, {}};
  WallStage compact;
  compact.kind = WallStage::Kind::velocity;
  compact.velocity = -2.0;
  compact.steps = 3000;
  WallStage dense = compact;
  dense.velocity = -0.02;
  dense.steps = dense_steps;
  top.stages = {compact, dense};
  s.walls = {bottom, top};
  if (eepa)
    s.contacts.push_back({0,
                          0,
                          "eepa",
                          with_defaults(*find_contact_model("eepa"), {{"restitution", 0.5},
                                                                      {"friction", 0.4},
                                                                      {"rolling_friction", 0.0},
                                                                      {"exponent", 1.5},
                                                                      {"plasticity_ratio", 0.5},
                                                                      {"surface_energy", 0.1},
                                                                      {"tensile_exponent", 1.5}}),
                          "",
                          {},
                          {}});
  else
    s.contacts.push_back(
        {0, 0, "hertz_mindlin", {{"restitution", 0.5}, {"friction", 0.4}, {"rolling_friction", 0.0}}, "", {}, {}});
  s.time_step.rayleigh_fraction = 0.2;
  s.neighbor_skin = 2e-6;
  s.run.steps = 3000 + dense_steps;
  return s;
}

// The compacted bed of `engine` as a new scenario whose Z n / 2 closest pairs
// (smallest gap first, touching ones included) carry parallel bonds of
// ge2022 eqs. 17-26: disk radius half the smaller sphere's, stiffness per area
// 1e13 N/m3 (omega dt about 0.05 at the peer step), strengths 100 MPa. The
// top wall goes on at the dense stage's speed for `dense_steps`.
Scenario bonded_continuation(const Engine& engine, double bond_coordination, int64_t dense_steps) {
  Scenario s = engine.scenario();
  const State& st = engine.state();
  const ParticleArrays& p = st.particles;
  const PairArrays& pairs = st.pairs;
  std::vector<std::pair<double, uint32_t>> by_gap(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double r_sum = p.radius[pairs.i[k]] + p.radius[pairs.j[k]];
    by_gap[k] = {norm(pair_separation(p, pairs, k, s.box_x, s.box_y)) - r_sum, static_cast<uint32_t>(k)};
  }
  const size_t count = std::min(by_gap.size(), static_cast<size_t>(0.5 * bond_coordination * p.size()));
  std::partial_sort(by_gap.begin(), by_gap.begin() + count, by_gap.end());
  s.particles.assign(p.size(), ParticleInit{});  // the engine keeps them in its state only
  for (size_t k = 0; k < p.size(); ++k) {
    ParticleInit& init = s.particles[p.id[k]];
    init.position = p.position[k];
    init.velocity = p.velocity[k];
    init.angular_velocity = p.angular_velocity[k];
    init.radius = p.radius[k];
    init.material = p.material[k];
  }
  s.bonds.clear();
  for (size_t b = 0; b < count; ++b) {
    const uint32_t k = by_gap[b].second, i = pairs.i[k], j = pairs.j[k];
    s.bonds.push_back({p.id[i], p.id[j], 0.5 * std::min(p.radius[i], p.radius[j])});
  }
  s.contacts[0].bond_model = "parallel_bond";
  s.contacts[0].bond_params = {{"normal_stiffness", 1e13}, {"shear_stiffness", 1e13}, {"tensile_strength", 1e8},
                               {"shear_strength", 1e8},    {"damping", 1.0},          {"conductivity", 0.0}};
  WallSpec& top = s.walls[1];
  top.z = st.walls[1].z;
  top.stages = {top.stages[1]};
  s.run.steps = dense_steps;
  return s;
}

// Resident memory now and its peak since the last call, from /proc/self/status;
// the peak is then reset (/proc/self/clear_refs, Linux >= 4.0), so that each
// phase of a run gets its own.
struct Resident {
  long now_kb = 0, peak_kb = 0;
};
Resident resident_and_reset_peak() {
  Resident r;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      std::sscanf(line, "VmRSS: %ld", &r.now_kb);
      std::sscanf(line, "VmHWM: %ld", &r.peak_kb);
    }
    std::fclose(f);
  }
  if (FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
  return r;
}

struct StageResult {
  double seconds = 0, rate = 0, coordination = 0, wall_force = 0, wall_z = 0;
};

void run_one(const std::string& data_file, int64_t dense_steps, int threads, bool profile, double bond_coordination,
             bool memory, bool eepa, int fd) {
  omp_set_num_threads(threads);
  if (memory) resident_and_reset_peak();
  auto compacting = std::make_unique<Engine>(peer_scenario(data_file, dense_steps, eepa));
  const double n = static_cast<double>(compacting->state().particles.size());
  long overall_peak_kb = 0;  // resetting the peak per phase also resets the one wait4 reports
  auto phase = [&](const char* name) {
    if (!memory) return;
    const Resident r = resident_and_reset_peak();
    overall_peak_kb = std::max(overall_peak_kb, r.peak_kb);
    std::fprintf(stderr, "  memory after %-14s now %7.0f B/particle, peak during it %7.0f B/particle\n", name,
                 r.now_kb * 1024.0 / n, r.peak_kb * 1024.0 / n);
  };
  phase("set-up");
  StageResult stages[2];
  const int64_t lengths[2] = {3000, dense_steps};
  std::unique_ptr<Engine> bonded;
  for (int st = 0; st < 2; ++st) {
    if (st == 1 && bond_coordination > 0.0) {
      Scenario next = bonded_continuation(*compacting, bond_coordination, dense_steps);
      compacting.reset();  // its memory goes back before the bonded engine is built
      phase("bonding");
      bonded = std::make_unique<Engine>(std::move(next));
      phase("bonded set-up");
    }
    Engine& engine = bonded ? *bonded : *compacting;
    engine.keep_pair_results(false);  // the bench reads no pair's result (LAMMPS keeps none either)
    if (st == 1) engine.set_profiling(profile);
    const auto t0 = std::chrono::steady_clock::now();
    engine.run(lengths[st]);
    stages[st].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stages[st].rate = n * lengths[st] / stages[st].seconds;
    const Diagnostics d = engine.diagnostics();
    stages[st].coordination = 2.0 * d.contact_count / n;
    stages[st].wall_force = engine.state().walls[1].force.z;
    stages[st].wall_z = engine.state().walls[1].z;
    phase(st == 0 ? "compaction" : "dense stage");
  }
  const Engine& engine = bonded ? *bonded : *compacting;
  char line[512];
  const int len =
      std::snprintf(line, sizeof line, "%.4f %.5g %.4f %.5g %.6g %.4f %.5g %.4f %.5g %.6g %lld %.4f %ld\n",
                    stages[0].seconds, stages[0].rate, stages[0].coordination, stages[0].wall_force, stages[0].wall_z,
                    stages[1].seconds, stages[1].rate, stages[1].coordination, stages[1].wall_force, stages[1].wall_z,
                    static_cast<long long>(engine.neighbor_rebuilds()), engine.state().pairs.size() / n,
                    overall_peak_kb);
  if (write(fd, line, len) != len) _exit(1);
  if (profile) {
    const Engine::StageSeconds& t = engine.stage_seconds();
    const double total = t.integrate + t.neighbors + t.pairs + t.bonds + t.finish + t.heat + t.checks;
    std::fprintf(
        stderr,
        "  dense stage, %d threads, share of %.2f s: pairs %.1f%%  gather+walls+kick %.1f%%  neighbours %.1f%%  "
        "integrate %.1f%%  checks %.1f%%  bonds %.1f%%\n",
        threads, total, 100 * t.pairs / total, 100 * t.finish / total, 100 * t.neighbors / total,
        100 * t.integrate / total, 100 * t.checks / total, 100 * t.bonds / total);
  }
}

void print_header() {
  std::printf("%-8s %-7s %-4s | %-8s %-10s %-5s %-8s | %-8s %-10s %-5s %-8s | %-8s %s\n", "N", "threads", "rep",
              "s1 [s]", "s1 p-st/s", "Z1", "F1 [N]", "s2 [s]", "s2 p-st/s", "Z2", "F2 [N]", "peak MB",
              "B/particle  pairs/p  rebuilds");
}

// `mpirun -np N caldem bench`: each configuration in this process (no fork
// under MPI), decomposed over the ranks; rank 0 prints.
int bench_under_mpi(const std::vector<int>& sizes, const std::string& dir, int reps, int64_t dense_override,
                    bool eepa) {
#ifndef CALDEM_MPI
  (void)sizes, (void)dir, (void)reps, (void)dense_override, (void)eepa;
  std::fprintf(stderr, "caldem bench: started by mpirun, but this caldem was built without MPI\n");
  return 1;
#else
  int rc = 0;
  try {
    for (int n : sizes) {
      const std::string file = (std::filesystem::path(dir) / ("data.n" + std::to_string(n))).string();
      if (!std::filesystem::exists(file))
        throw std::runtime_error(file + " is missing; run bench/make_packings.sh first");
      const int64_t dense_steps = dense_override > 0 ? dense_override : static_cast<int64_t>(1.2e8 / n);
      const Scenario s = peer_scenario(file, dense_steps, eepa);
      for (int rep = 0; rep < reps; ++rep) {
        const DecomposedBench b = bench_decomposed(s, {3000, dense_steps}, 1);
        if (mpi_rank() != 0) continue;
        if (n == sizes.front() && rep == 0) print_header();
        const DecomposedStage& a = b.stages[0];
        const DecomposedStage& c = b.stages[1];
        const std::string layout = std::to_string(b.ranks) + "x1";
        std::printf("%-8d %-7s %-4d | %-8.2f %-10.3g %-5.2f %-8.4f | %-8.2f %-10.3g %-5.2f %-8.4f | %-8.1f %-11.0f "
                    "%-8.2f %lld\n",
                    n, layout.c_str(), rep, a.seconds, n * 3000.0 / a.seconds, a.coordination, a.wall_force, c.seconds,
                    n * static_cast<double>(dense_steps) / c.seconds, c.coordination, c.wall_force,
                    b.most_peak_kb / 1024.0, b.most_peak_kb * 1024.0 / n * b.ranks, b.pairs_per_particle,
                    static_cast<long long>(b.rebuilds));
        for (int k = 0; k < 2; ++k) {
          const DecomposedStage& x = b.stages[k];
          std::printf("  stage %d per step: MPI payload %.0f B a rank (most %.0f), %.1f calls, %.1f us in MPI a rank "
                      "(most %.1f) of %.1f us\n",
                      k + 1, x.bytes_per_step, x.most_bytes_per_step, x.calls_per_step, 1e6 * x.mpi_seconds_per_step,
                      1e6 * x.most_mpi_seconds_per_step, 1e6 * x.seconds / (k == 0 ? 3000.0 : dense_steps));
        }
        std::printf("  %lld particles changed rank, a rank held at most %lld ghosts; %lld re-cuts, the most loaded "
                    "rank had at most %.3f of the mean work\n",
                    static_cast<long long>(b.migrations), static_cast<long long>(b.most_ghosts),
                    static_cast<long long>(b.recuts), b.most_imbalance);
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    if (mpi_rank() == 0) std::fprintf(stderr, "caldem bench: %s\n", e.what());
    rc = 1;
  }
  finalize_mpi();
  return rc;
#endif
}

}  // namespace

int command_bench(const Args& args) {
  if (wants_help(args)) {
    std::fputs(kBenchHelp, stdout);
    return 0;
  }
  std::vector<int> sizes = {10000, 100000}, thread_counts = {1, 2};
  int reps = 1;
  int64_t dense_override = 0;
  bool profile = false, memory = false, eepa = false, threads_given = false;
  double bond_coordination = 0.0;
  std::string dir = "bench/data";
  if (args.size() % 2) {
    std::fprintf(stderr, "caldem bench: %s needs a value\n", args.back().c_str());
    return 2;
  }
  for (size_t k = 0; k + 1 < args.size(); k += 2) try {
      if (args[k] == "--n") sizes = parse_list(args[k + 1]);
      else if (args[k] == "--threads") {
        thread_counts = parse_list(args[k + 1]);
        threads_given = true;
        for (int t : thread_counts)
          if (t > kMaxThreads) throw std::invalid_argument("--threads: at most " + std::to_string(kMaxThreads));
      } else if (args[k] == "--reps") reps = static_cast<int>(parse_whole("--reps", args[k + 1], 1, 1000000));
      else if (args[k] == "--data") dir = args[k + 1];
      else if (args[k] == "--dense-steps")
        dense_override = parse_whole("--dense-steps", args[k + 1], 1, int64_t{1} << 50);
      else if (args[k] == "--profile") profile = args[k + 1] == "on";
      else if (args[k] == "--memory") memory = args[k + 1] == "on";
      else if (args[k] == "--bonds") bond_coordination = parse_number("--bonds", args[k + 1], 0.0, 12.0);
      else if (args[k] == "--law" && (args[k + 1] == "hertz" || args[k + 1] == "eepa")) eepa = args[k + 1] == "eepa";
      else if (args[k] == "--law") {
        std::fprintf(stderr, "caldem bench: --law is hertz or eepa, not '%s'\n", args[k + 1].c_str());
        return 2;
      } else {
        std::fprintf(stderr, "caldem bench: unknown option '%s'\n", args[k].c_str());
        return 2;
      }
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "caldem bench: %s\n", e.what());
      return 2;
    }
  const bool under_mpi = launched_by_mpi();
  if (under_mpi && !threads_given) thread_counts = {1};
  if (under_mpi && (profile || memory || bond_coordination > 0.0 || thread_counts != std::vector<int>{1})) {
    std::fprintf(stderr, "caldem bench: under mpirun each rank steps on one thread (--threads 1), without --profile, "
                         "--memory or --bonds\n");
    return 2;
  }
  if (under_mpi) return bench_under_mpi(sizes, dir, reps, dense_override, eepa);
  print_header();
  for (int n : sizes) {
    const std::string file = (std::filesystem::path(dir) / ("data.n" + std::to_string(n))).string();
    if (!std::filesystem::exists(file)) {
      std::fprintf(stderr, "caldem bench: %s is missing; run bench/make_packings.sh first\n", file.c_str());
      return 1;
    }
    const int64_t dense_steps = dense_override > 0 ? dense_override : static_cast<int64_t>(1.2e8 / n);
    for (int rep = 0; rep < reps; ++rep)
      for (int threads : thread_counts) {
        int pipe_fd[2];
        if (pipe(pipe_fd) != 0) return 1;
        std::fflush(stdout);
        const pid_t child = fork();
        if (child == 0) {
          close(pipe_fd[0]);
          try {
            run_one(file, dense_steps, threads, profile, bond_coordination, memory, eepa, pipe_fd[1]);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "caldem bench: %s\n", e.what());
            _exit(1);
          }
          _exit(0);
        }
        close(pipe_fd[1]);
        char buf[512] = {0};
        const ssize_t got = read(pipe_fd[0], buf, sizeof buf - 1);
        close(pipe_fd[0]);
        int status = 0;
        struct rusage usage {};
        wait4(child, &status, 0, &usage);
        if (got <= 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          std::fprintf(stderr, "caldem bench: the run for N = %d failed\n", n);
          return 1;
        }
        double s1, r1, z1, f1, h1, s2, r2, z2, f2, h2;
        long long rebuilds = 0;
        double pairs_per_particle = 0;
        long phases_peak_kb = 0;
        std::sscanf(buf, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lld %lf %ld", &s1, &r1, &z1, &f1, &h1, &s2, &r2, &z2,
                    &f2, &h2, &rebuilds, &pairs_per_particle, &phases_peak_kb);
        const long peak_kb = std::max<long>(usage.ru_maxrss, phases_peak_kb);
        const double peak_mb = peak_kb / 1024.0;
        std::printf("%-8d %-7d %-4d | %-8.2f %-10.3g %-5.2f %-8.4f | %-8.2f %-10.3g %-5.2f %-8.4f | %-8.1f %-11.0f "
                    "%-8.2f %lld\n",
                    n, threads, rep, s1, r1, z1, f1, s2, r2, z2, f2, peak_mb, peak_kb * 1024.0 / n, pairs_per_particle,
                    rebuilds);
        std::fflush(stdout);
      }
  }
  return 0;
}

}  // namespace caldem::app
