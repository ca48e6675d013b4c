#include "widgets/engine_worker.h"

#include <omp.h>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "core/geometry/tools.h"
#include "core/process/analysis.h"

namespace caldem::widgets {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

EngineWorker::EngineWorker(QObject* parent) : QObject(parent) {}
EngineWorker::~EngineWorker() = default;

void EngineWorker::queue_contact(const ContactSpec& spec) {
  std::lock_guard lock(edits_mutex_);
  // A newer edit of the same pair replaces an older one not yet applied.
  for (ContactSpec& e : edits_)
    if (e.material_a == spec.material_a && e.material_b == spec.material_b) {
      e = spec;
      return;
    }
  edits_.push_back(spec);
}

Publication EngineWorker::take() {
  std::lock_guard lock(mailbox_mutex_);
  Publication p = std::move(mailbox_);
  mailbox_ = Publication{};
  mailbox_.status = p.status;
  mailbox_.snapshot = p.snapshot;  // keep the latest for the next take
  mailbox_full_ = false;
  return p;
}

WorkerStatus EngineWorker::status(bool running, double rate) const {
  WorkerStatus s;
  s.ready = engine_ != nullptr;
  s.running = running;
  s.edits_applied = edits_applied_;
  s.publish_ms = last_publish_ms_;
  s.epoch = epoch_;
  s.steps_per_second = rate;
  if (!engine_) return s;
  s.step = engine_->state().step;
  s.total_steps = engine_->total_steps();
  s.time = engine_->state().time;
  s.particles = engine_->state().particles.size();
  s.inertial_number = inertial_number();
  s.quasi_static_limit = engine_->scenario().process.quasi_static_limit;
  const double seconds = driver_->stepping_seconds();
  s.particle_steps_per_second = seconds > 0 ? static_cast<double>(stepped_since_reset_) * s.particles / seconds : 0.0;
  return s;
}

// The first plate (a wall facing down) that moves and pushes on the bed.
double EngineWorker::inertial_number() const {
  const Scenario& sc = engine_->scenario();
  const State& st = engine_->state();
  const double area = sc.box_x * sc.box_y;
  for (size_t w = 0; w < sc.walls.size() && w < st.walls.size(); ++w) {
    if (sc.walls[w].normal_sign > 0) continue;
    const double pressure = std::abs(st.walls[w].force.z) / area;
    if (pressure <= 0.0 || st.walls[w].velocity == 0.0 || mean_diameter_ <= 0.0) return -1.0;
    return caldem::inertial_number(std::abs(st.walls[w].velocity), st.walls[w].z, mean_diameter_, mean_density_,
                                   pressure);
  }
  return -1.0;
}

// The live curves' point now: diagnostics and the process curve, from the
// first tool (punch face height or roll axis x, and its vertical force) or
// else the plate.
LiveSample EngineWorker::live_sample() const {
  const Diagnostics d = engine_->diagnostics();
  const Scenario& sc = engine_->scenario();
  const State& st = engine_->state();
  LiveSample sample;
  sample.time = st.time;
  sample.step = st.step;
  sample.kinetic_energy = d.kinetic_energy;
  sample.contacts = static_cast<double>(d.contact_count);
  sample.bonds_intact = static_cast<double>(d.bonds_intact);
  sample.bonds_broken = static_cast<double>(d.bonds_broken);
  sample.max_overlap = d.max_overlap;
  if (!sc.tools.empty() && !st.tools.empty()) {
    // The engine moves a tool along one axis: the punch's face z, the roll's axis x.
    sample.has_plate = true;
    sample.curve = sc.tools.front().kind == ToolSpec::Kind::roll ? ProcessCurve::roll : ProcessCurve::punch;
    sample.plate_z = st.tools.front().z;
    sample.plate_force = std::abs(st.tools.front().force.z);
  } else {
    for (size_t w = 0; w < sc.walls.size() && w < st.walls.size(); ++w)
      if (sc.walls[w].normal_sign < 0) {
        sample.has_plate = true;
        sample.plate_z = st.walls[w].z;
        sample.plate_force = std::abs(st.walls[w].force.z);
        // A nip's plate: against the element's position along the nip (geometry/nip.h).
        if (!sc.walls[w].stages.empty() && sc.walls[w].stages.front().kind == WallStage::Kind::nip) {
          const WallStage& nip = sc.walls[w].stages.front();
          sample.curve = ProcessCurve::nip;
          sample.plate_z = nip.x_start + nip.speed * st.time;
        }
        break;
      }
  }
  return sample;
}

void EngineWorker::publish(bool running, double rate, bool with_snapshot) {
  if (!engine_) return;
  const auto t0 = Clock::now();
  std::shared_ptr<const scenes::SceneSnapshot> snapshot;
  if (with_snapshot) {
    snapshot = std::make_shared<const scenes::SceneSnapshot>(scenes::make_snapshot(*engine_));
    ++snapshots_taken_;
  }
  const LiveSample sample = live_sample();
  last_publish_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  bool notify = false;
  {
    std::lock_guard lock(mailbox_mutex_);
    if (snapshot) mailbox_.snapshot = std::move(snapshot);
    mailbox_.samples.push_back(sample);
    mailbox_.status = status(running, rate);
    notify = !mailbox_full_;
    mailbox_full_ = true;
  }
  if (notify) emit published();
}

void EngineWorker::apply_edits() {
  std::vector<ContactSpec> edits;
  {
    std::lock_guard lock(edits_mutex_);
    edits.swap(edits_);
  }
  for (const ContactSpec& e : edits) {
    try {
      driver_->set_contact(e);
      ++edits_applied_;
    } catch (const std::exception& ex) {
      emit failed(QString("parameter change not applied: %1").arg(ex.what()));
    }
  }
}

void EngineWorker::reset(const Scenario& scenario, const std::string& out_dir, uint64_t epoch, bool pictures,
                         const std::string& resume_from) {
  epoch_ = epoch;
  pictures_ = pictures ? std::make_unique<PictureSchedule>(scenario.render) : nullptr;
  first_picture_.reset();
  snapshot_wanted_ = true;
  {
    std::lock_guard lock(mailbox_mutex_);
    mailbox_ = Publication{};
  }
  driver_.reset();
  engine_ = nullptr;
  stepped_since_reset_ = 0;
  edits_applied_ = 0;
  {
    std::lock_guard lock(edits_mutex_);
    edits_.clear();
  }
  try {
    RunDriver::Options options;
    options.out_dir = out_dir;
    options.resume_from = resume_from;
    options.on_output = [this](const Engine& engine) { on_output_row(engine); };
    options.keep_all_pair_results = true;   // the view's force chains, at any step
    options.make_out_dir_at_start = false;  // opening a file writes nothing
    driver_ = std::make_unique<RunDriver>(scenario, std::move(options));
    engine_ = &driver_->engine();
    double d = 0.0, rho = 0.0;
    for (const ParticleInit& p : scenario.particles) {
      d += 2.0 * p.radius;
      rho += scenario.materials[p.material].density;
    }
    const size_t n = scenario.particles.size();
    mean_diameter_ = n ? d / n : 0.0;
    mean_density_ = n ? rho / n : 0.0;
  } catch (const std::exception& e) {
    driver_.reset();
    engine_ = nullptr;
    emit failed(QString("cannot start the engine: %1").arg(e.what()));
    return;
  }
  publish(false, 0.0);
}

void EngineWorker::set_output_dir(const std::string& dir) {
  if (driver_) driver_->set_out_dir(dir);
}

// After each step: the queued edits, the step rate, and at the publication
// rate the mailbox. A snapshot only when the view asked for one, and the next
// one waits at least nine times as long as the last one took: copying out
// never costs the engine more than a tenth.
bool EngineWorker::between_steps(double& rate) {
  ++stepped_since_reset_;
  ++loop_.rate_steps;
  apply_edits();
  const auto now = Clock::now();
  const double since = std::chrono::duration<double, std::milli>(now - loop_.rate_start).count();
  if (since >= 1000.0) {
    rate = loop_.rate_steps * 1000.0 / since;
    loop_.rate_start = now;
    loop_.rate_steps = 0;
  } else if (rate == 0.0 && since > 100.0) {
    rate = loop_.rate_steps * 1000.0 / since;
  }
  const double since_publish = std::chrono::duration<double, std::milli>(now - loop_.last_publish).count();
  if (since_publish >= publish_interval_ms_) {
    const bool snapshot =
        snapshot_wanted_ &&
        std::chrono::duration<double, std::milli>(now - loop_.last_snapshot).count() >= 9.0 * loop_.last_snapshot_ms;
    if (snapshot) snapshot_wanted_ = false;
    const auto t0 = Clock::now();
    publish(true, rate, snapshot);
    loop_.last_publish = Clock::now();
    if (snapshot) {
      loop_.last_snapshot = loop_.last_publish;
      loop_.last_snapshot_ms = std::chrono::duration<double, std::milli>(loop_.last_publish - t0).count();
    }
  }
  return paused_through_ >= ticket_;
}

void EngineWorker::run(int64_t steps, uint64_t ticket) {
  ticket_ = ticket;
  if (!driver_ || paused_through_ >= ticket) {
    emit stopped();
    return;
  }
  const auto start = Clock::now();
  loop_ = LoopClock{start, start, 0, 0.0, start};
  double rate = 0.0;
  std::string error;
  publish(true, 0.0, false);
  if (first_picture_) emit picture_due(std::move(first_picture_), first_due_, epoch_);
  first_picture_.reset();
  try {
    apply_edits();
    driver_->advance(steps, [this, &rate] { return between_steps(rate); });
  } catch (const SimulationError& e) {
    error = e.what();  // the driver recorded the row and wrote the outputs of the last state
    emit failed(QString("the run stopped: %1 (outputs of the last state written to %2)")
                    .arg(e.what(), QString::fromStdString(driver_->out_dir())));
  } catch (const std::exception& e) {
    error = e.what();
    emit failed(QString("the run stopped: %1").arg(e.what()));
  }
  publish(false, rate);
  if (error.empty() && driver_->at_end() && !driver_->finished()) write_outputs();
  // A run that stopped or reached its end lets go of its folder (the driver
  // lives on for Reset): no .caldem.lock left behind, whether or not the writes succeeded.
  if (!error.empty() || driver_->at_end()) driver_->release_out_dir();
  emit stopped();
}

void EngineWorker::on_output_row(const Engine& engine) {
  if (!pictures_) return;
  const PictureSchedule::Due due = pictures_->due(engine);
  if (!due.any()) return;
  auto snapshot = std::make_shared<const scenes::SceneSnapshot>(scenes::make_snapshot(engine));
  if (engine.state().step == 0 && stepped_since_reset_ == 0) {
    first_picture_ = std::move(snapshot);
    first_due_ = due;
  } else {
    emit picture_due(std::move(snapshot), due, epoch_);
  }
}

void EngineWorker::write_outputs() {
  QStringList files;
  try {
    for (const std::string& f : driver_->finish()) files << QString::fromStdString(f);
  } catch (const std::exception& e) {
    emit failed(QString("cannot write the outputs: %1").arg(e.what()));
    return;
  }
  emit run_finished(QString::fromStdString(driver_->out_dir()), files);
  for (const std::string& w : driver_->warnings()) emit failed(QString("warning: %1").arg(QString::fromStdString(w)));
}

}  // namespace caldem::widgets
