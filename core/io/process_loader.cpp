#include "core/io/process_loader.h"

#include <stdexcept>

#include "core/process/process.h"

namespace caldem {

namespace {

void read_compaction(const YamlField& f, Scenario& s) {
  f.allow_only({"plate", "speed", "stages", "release_speed"});
  CompactionSpec& c = s.process.compaction;
  c.plate = f.text_or("plate", "plate");
  c.speed = f.at("speed").quantity(dim::velocity, 0.0);
  if (auto r = f.find("release_speed")) c.release_speed = r->quantity(dim::velocity, 0.0);
  for (const YamlField& st : f.at("stages").items()) {
    st.allow_only({"pressure", "gap", "strain", "hold"});
    CompactionStage stage;
    if (auto p = st.find("pressure")) {
      stage.kind = CompactionStage::Kind::pressure;
      stage.value = p->quantity(dim::pressure, 0.0);
    } else if (auto g = st.find("gap")) {
      stage.kind = CompactionStage::Kind::gap;
      stage.value = g->quantity(dim::length, 0.0);
    } else if (auto e = st.find("strain")) {
      stage.kind = CompactionStage::Kind::strain;
      stage.value = e->quantity(dim::none, 0.0);
      if (stage.value >= 1.0) e->fail("a strain must be below 1");
    } else if (auto h = st.find("hold")) {
      stage.kind = CompactionStage::Kind::hold;
      stage.value = h->quantity(dim::time, 0.0);
    } else {
      st.fail("a stage needs one of pressure, gap, strain or hold");
    }
    c.stages.push_back(stage);
  }
  if (c.stages.empty()) f.at("stages").fail("give at least one stage");
}

void read_indentation(const YamlField& f, Scenario& s) {
  f.allow_only({"diameter", "max_depth", "depth_fraction", "speed", "material"});
  IndentationSpec& in = s.process.indentation;
  in.diameter = f.at("diameter").quantity(dim::length, 0.0);
  if (auto d = f.find("max_depth")) in.max_depth = d->quantity(dim::length, 0.0);
  else in.depth_fraction = f.at("depth_fraction").quantity(dim::none, 0.0);
  in.speed = f.at("speed").quantity(dim::velocity, 0.0);
  in.material = f.at("material").text();
}

void read_roll(const YamlField& f, Scenario& s) {
  f.allow_only({"radius", "gap", "line_speed", "angular_velocity", "travel", "material", "buckets"});
  RollSpec& r = s.process.roll;
  r.radius = f.at("radius").quantity(dim::length, 0.0);
  r.gap = f.at("gap").quantity(dim::length, 0.0);
  r.line_speed = f.at("line_speed").quantity(dim::velocity, 0.0);
  if (auto w = f.find("angular_velocity")) r.angular_velocity = w->quantity(dim::angular_velocity);
  if (auto t = f.find("travel")) r.travel = t->quantity(dim::length, 0.0);
  r.material = f.at("material").text();
  if (auto b = f.find("buckets")) {
    r.buckets = static_cast<int>(b->integer());
    if (r.buckets < 1) b->fail("must be >= 1");
  }
}

}  // namespace

void read_process(const YamlField& root, Scenario& s) {
  auto f = root.find("process");
  if (!f) return;
  f->allow_only({"compaction", "indentation", "roll", "quasi_static_limit"});
  if (auto q = f->find("quasi_static_limit")) s.process.quasi_static_limit = q->quantity(dim::none, 0.0);
  int given = 0;
  if (auto c = f->find("compaction")) {
    s.process.kind = ProcessSpec::Kind::compaction;
    read_compaction(*c, s);
    ++given;
  }
  if (auto i = f->find("indentation")) {
    s.process.kind = ProcessSpec::Kind::indentation;
    read_indentation(*i, s);
    ++given;
  }
  if (auto r = f->find("roll")) {
    s.process.kind = ProcessSpec::Kind::roll;
    read_roll(*r, s);
    ++given;
  }
  if (given != 1) f->fail("give exactly one of compaction, indentation or roll");
  // A recipe-only scenario gets its process once its structure is built (run/prepare.h).
  if (s.particles.empty() && s.electrode) return;
  try {
    set_up_process(s.process, s);
  } catch (const std::invalid_argument& e) {
    f->fail(e.what());
  }
}

}  // namespace caldem
