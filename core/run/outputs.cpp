#include "core/run/outputs.h"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/io/csv.h"

namespace caldem {

namespace {
const auto& number = csv_number;

// What summary.json's "overlaps" holds: the policy, the limit, the steps that
// exceeded it (Engine::overlap_excess), the census with the deepest overlap of
// the output rows and the census of the last one; a JSON object as text.
std::string overlap_summary_json(const Engine& engine, const OverlapCensus& worst, const OverlapCensus& last) {
  const CheckSpec& checks = engine.scenario().checks;
  const Engine::OverlapExcess& ex = engine.overlap_excess();
  auto census = [](const OverlapCensus& c) {
    nlohmann::ordered_json j;
    j["step"] = c.step;
    j["largest_pair_ratio"] = c.largest_pair_ratio;
    j["largest_surface_ratio"] = c.largest_surface_ratio;
    j["pairs_over"] = c.pairs_over;
    j["surface_contacts_over"] = c.surface_over;
    return j;
  };
  nlohmann::ordered_json j;
  j["on_overlap"] = checks.on_overlap == CheckSpec::OnOverlap::warn ? "warn" : "stop";
  j["max_overlap_fraction"] = checks.max_overlap_fraction;
  j["steps_over_limit"] = ex.steps;
  j["first_step_over_limit"] = ex.first_step;
  j["largest_surface_ratio_over_limit"] = ex.largest_surface_ratio;
  j["fractions"] = overlap_census_fractions();
  j["deepest_output_row"] = census(worst);
  j["last_output_row"] = census(last);
  return j.dump();
}

// A line for the run's warnings when some step exceeded the limit, else empty.
std::string overlap_warning_line(const Engine& engine, const OverlapCensus& worst) {
  const Engine::OverlapExcess& ex = engine.overlap_excess();
  if (ex.steps == 0) return {};
  const std::vector<double>& f = overlap_census_fractions();
  std::string beyond;
  for (size_t i = 0; i < f.size(); ++i) {
    char part[64];
    std::snprintf(part, sizeof part, "%s%lld pairs and %lld wall or tool contacts beyond %g", i ? ", " : "",
                  static_cast<long long>(worst.pairs_over[i]), static_cast<long long>(worst.surface_over[i]), f[i]);
    beyond += part;
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "checks.on_overlap is warn: in %lld steps from step %lld some overlap exceeded %g of the smaller "
                "radius; the deepest output row (step %lld) had an overlap of %.3g of it and ",
                static_cast<long long>(ex.steps), static_cast<long long>(ex.first_step),
                engine.scenario().checks.max_overlap_fraction, static_cast<long long>(worst.step),
                worst.largest_ratio());
  return line + beyond;
}

}  // namespace

TimeSeries::TimeSeries(const Engine& engine) : TimeSeries(engine.scenario(), engine.state().bonds.size() > 0) {}

TimeSeries::TimeSeries(const Scenario& s, bool with_bonds) {
  columns_ = {
      "time [s]", "step", "kinetic_energy [J]", "contacts", "wall_contacts", "max_overlap [m]", "max_normal_force [N]"};
  for (const WallSpec& w : s.walls) {
    columns_.push_back(w.name + "_z [m]");
    columns_.push_back(w.name + "_force_z [N]");
  }
  with_bonds_ = with_bonds;  // the engine's scenario has no bond list (engine.h)
  with_heat_ = s.thermal.enabled;
  if (with_bonds_) {
    columns_.push_back("bonds_intact");
    columns_.push_back("bonds_broken");
  }
  if (with_heat_) {
    columns_.push_back("temperature_mean [K]");
    columns_.push_back("temperature_std [K]");
  }
  with_overlaps_ = s.checks.on_overlap == CheckSpec::OnOverlap::warn;
  if (with_overlaps_) {
    columns_.push_back("largest_overlap_ratio");
    for (double f : overlap_census_fractions()) columns_.push_back("pairs_over_" + number(f));
    for (double f : overlap_census_fractions()) columns_.push_back("surface_contacts_over_" + number(f));
  }
}

void TimeSeries::record(const Engine& engine) {
  std::vector<double> row = row_of(engine.diagnostics(), engine.state());
  if (with_overlaps_) {
    last_ = overlap_census(engine.scenario(), engine.state());
    if (rows_.empty() || last_.largest_ratio() > deepest_.largest_ratio()) deepest_ = last_;
    row.push_back(last_.largest_ratio());
    for (int64_t n : last_.pairs_over) row.push_back(static_cast<double>(n));
    for (int64_t n : last_.surface_over) row.push_back(static_cast<double>(n));
  }
  rows_.push_back(std::move(row));
}

void TimeSeries::record(const Diagnostics& d, const State& st) {
  if (with_overlaps_) throw std::logic_error("TimeSeries: the overlap census needs the engine");
  rows_.push_back(row_of(d, st));
}

std::vector<double> TimeSeries::row_of(const Diagnostics& d, const State& st) const {
  std::vector<double> row = {st.time,
                             static_cast<double>(st.step),
                             d.kinetic_energy,
                             static_cast<double>(d.contact_count),
                             static_cast<double>(d.wall_contact_count),
                             d.max_overlap,
                             d.max_normal_force};
  for (const WallState& w : st.walls) {
    row.push_back(w.z);
    row.push_back(w.force.z);
  }
  if (with_bonds_) {
    row.push_back(static_cast<double>(d.bonds_intact));
    row.push_back(static_cast<double>(d.bonds_broken));
  }
  if (with_heat_) {
    row.push_back(d.temperature_mean);
    row.push_back(d.temperature_std);
  }
  return row;
}

std::string TimeSeries::overlaps_json(const Engine& engine) const {
  return with_overlaps_ ? overlap_summary_json(engine, deepest_, last_) : std::string();
}

std::string TimeSeries::overlap_warning(const Engine& engine) const { return overlap_warning_line(engine, deepest_); }

std::string TimeSeries::csv() const { return csv_table(columns_, rows_); }

std::string particles_csv(const Engine& engine) { return particles_csv(engine.scenario(), engine.state().particles); }

std::string particles_csv(const Scenario& s, const ParticleArrays& p) {
  // Rows by id, so the file does not depend on the internal cell order; all
  // digits, so that a run restarted from it (or compared with it) is exact.
  const auto& number = csv_exact_number;
  std::vector<size_t> by_id(p.size());
  for (size_t k = 0; k < p.size(); ++k) by_id[p.id[k]] = k;
  std::ostringstream out;
  const bool heat = s.thermal.enabled;
  out << "id,phase,x [m],y [m],z [m],radius [m],vx [m/s],vy [m/s],vz [m/s],wx [rad/s],wy [rad/s],wz [rad/s]"
      << (heat ? ",temperature [K]\n" : "\n");
  for (size_t k : by_id) {
    out << p.id[k] << ',' << s.materials[p.material[k]].name << ',' << number(p.position[k].x) << ','
        << number(p.position[k].y) << ',' << number(p.position[k].z) << ',' << number(p.radius[k]) << ','
        << number(p.velocity[k].x) << ',' << number(p.velocity[k].y) << ',' << number(p.velocity[k].z) << ','
        << number(p.angular_velocity[k].x) << ',' << number(p.angular_velocity[k].y) << ','
        << number(p.angular_velocity[k].z);
    if (heat) out << ',' << number(p.temperature[k]);
    out << '\n';
  }
  return out.str();
}

std::string broken_bonds_csv(const Engine& engine) { return broken_bonds_csv(engine.state().broken_bonds); }

std::string broken_bonds_csv(const std::vector<BrokenBond>& broken) {
  std::ostringstream out;
  out << "time [s],step,id_a,id_b,mode,x [m],y [m],z [m],sigma_n [Pa],sigma_t [Pa]\n";
  for (const BrokenBond& b : broken)
    out << number(b.time) << ',' << b.step << ',' << b.id_a << ',' << b.id_b << ','
        << (b.mode == BondBreak::tensile ? "tensile" : "shear") << ',' << number(b.position.x) << ','
        << number(b.position.y) << ',' << number(b.position.z) << ',' << number(b.sigma_n) << ',' << number(b.sigma_t)
        << '\n';
  return out.str();
}

std::string summary_json(const Engine& engine, const RunStats& stats) {
  return summary_json(engine.scenario(), engine.state(), engine.diagnostics(), engine.time_step(),
                      engine.neighbor_rebuilds(), stats);
}

std::string summary_json(const Scenario& s, const State& st, const Diagnostics& d, double time_step,
                         int64_t neighbor_rebuilds, const RunStats& stats) {
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  // Absolute, so that `caldem analyze` and `render` find it from any folder.
  j["source_file"] = s.source_file.empty() || s.source_file[0] == '<'
                         ? s.source_file
                         : std::filesystem::absolute(s.source_file).string();
  j["caldem_version"] = CALDEM_VERSION;
  j["status"] = stats.interrupted ? "interrupted" : stats.error.empty() ? "finished" : "failed";
  if (!stats.error.empty()) j["error"] = stats.error;
  j["particles"] = st.particles.size();
  j["contacts"] = d.contact_count;
  j["wall_contacts"] = d.wall_contact_count;
  j["steps"] = stats.steps;
  if (!stats.resumed_from.empty()) {
    j["resumed_from"] = stats.resumed_from;
    j["resumed_at_step"] = stats.first_step;
  }
  j["time_step_s"] = time_step;
  j["simulated_time_s"] = st.time;
  j["wall_time_s"] = stats.wall_seconds;
  j["threads"] = stats.threads;
  j["particle_steps_per_second"] = stats.wall_seconds > 0 ? static_cast<double>(st.particles.size()) *
                                                                (stats.steps - stats.first_step) / stats.wall_seconds
                                                          : 0.0;
  j["neighbor_rebuilds"] = neighbor_rebuilds;
  if (stats.ranks > 1)
    j["decomposition"] = {{"ranks", stats.ranks},
                          {"migrations", stats.migrations},
                          {"most_ghosts_on_a_rank", stats.most_ghosts},
                          {"recuts", stats.recuts},
                          {"most_imbalance", stats.most_imbalance},
                          {"seconds_in_mpi_per_rank", stats.mpi_seconds},
                          {"bytes_sent_per_rank", stats.mpi_bytes}};
  nlohmann::ordered_json fin;
  fin["kinetic_energy_J"] = d.kinetic_energy;
  fin["elastic_energy_J"] = d.elastic_energy;
  fin["max_overlap_m"] = d.max_overlap;
  fin["max_normal_force_N"] = d.max_normal_force;
  fin["mean_coordination"] = st.particles.size() ? 2.0 * d.contact_count / st.particles.size() : 0.0;
  if (st.bonds.size() > 0) {
    fin["bonds_intact"] = d.bonds_intact;
    fin["bonds_broken"] = d.bonds_broken;
  }
  if (s.thermal.enabled) {
    fin["temperature_mean_K"] = d.temperature_mean;
    fin["temperature_std_K"] = d.temperature_std;
  }
  for (size_t w = 0; w < s.walls.size(); ++w) {
    fin["walls"][s.walls[w].name] = {{"z_m", st.walls[w].z}, {"force_z_N", st.walls[w].force.z}};
  }
  // A tool moves along one axis (state.h): the punch's face z, the roll's axis x.
  for (size_t t = 0; t < s.tools.size() && t < st.tools.size(); ++t) {
    const char* axis = s.tools[t].kind == ToolSpec::Kind::roll ? "x_m" : "z_m";
    fin["tools"][s.tools[t].name] = {{axis, st.tools[t].z},
                                     {"force_x_N", st.tools[t].force.x},
                                     {"force_z_N", st.tools[t].force.z}};
  }
  j["final"] = fin;
  if (!stats.overlaps_json.empty()) j["overlaps"] = nlohmann::ordered_json::parse(stats.overlaps_json);
  if (!stats.process_json.empty()) j["process"] = nlohmann::ordered_json::parse(stats.process_json);
  if (!stats.warnings.empty()) j["warnings"] = stats.warnings;
  return j.dump(2) + "\n";
}

}  // namespace caldem
