#include "shotpaint/geometry/paint/painted_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/merge_back.h"
#include "shotpaint/geometry/paint/subdivision.h"

namespace shotpaint {
namespace {

// A corner normal this far from its facet's (30 degrees) marks a sharp edge.
constexpr double kSharpCosine = 0.8660254037844387;

std::vector<Vec3> area_weighted_vertex_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (const Tri& t : mesh.triangles) {
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]])
                       .cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (std::uint32_t v : t) normals[v] += n;
  }
  for (Vec3& n : normals) {
    const double len = n.norm();
    if (len > 0.0) n /= len;
  }
  return normals;
}

void check_options(const BrushOptions& o) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(o.influence_factor) || o.influence_factor < 1.0) {
    throw InvalidInputError("the influence factor must be at least 1 (R_inf >= R_tool)");
  }
  if (!positive(o.edge_factor) || o.edge_factor >= 1.0) {
    throw InvalidInputError("the edge factor must be between 0 and 1 (d' < R_tool)");
  }
  if (!positive(o.contact_factor)) throw InvalidInputError("the contact factor must be positive");
}

}  // namespace

PaintedMesh::PaintedMesh(TriangleMesh base, const BrushOptions& options)
    : base_(std::make_unique<TriangleMesh>(std::move(base))),
      options_(options),
      diagonal_(bounding_box(*base_).diagonal()),
      vertex_normals_(area_weighted_vertex_normals(*base_)),
      bvh_(*base_),
      forest_(*base_),
      history_(options.undo_steps) {
  check_options(options_);
}

SubdivisionForest& PaintedMesh::forest_for_loading() {
  if (stroke_open_) throw InvalidInputError("cannot load a painting while a stroke is open");
  history_ = PaintHistory(options_.undo_steps);
  clear_pending();
  resettle_.clear();
  return forest_;
}

void PaintedMesh::validate(const StrokeSample& s) const {
  std::ostringstream what;
  if (!s.position.allFinite()) {
    what << "sample position is not finite";
  } else if (!std::isfinite(s.radius) || s.radius <= 0.0) {
    what << "brush radius must be a positive number, got " << s.radius;
  } else if (s.radius > 10.0 * diagonal_) {
    what << "brush radius " << s.radius << " is more than 10 times the part's size (" << diagonal_
         << ")";
  } else if (s.radius < 1e-6 * diagonal_) {
    what << "brush radius " << s.radius << " is below a millionth of the part's size (" << diagonal_
         << ")";
  } else if (s.material >= kMaterialCount) {
    what << "material " << int(s.material) << " does not exist (0.." << kMaterialCount - 1 << ")";
  } else if (s.force_direction &&
             !(s.force_direction->allFinite() && s.force_direction->norm() > 0.0)) {
    what << "force direction must be a non-zero finite vector";
  } else {
    return;
  }
  throw InvalidInputError(what.str());
}

Vec3 PaintedMesh::surface_normal(const SurfaceHit& hit) const {
  const Tri& t = base_->triangles[hit.triangle];
  // A facet whose corners' normals lean far from its own lies against sharp
  // edges (a CAD part's flat end, meshed as a fan of slivers from its rim):
  // its own normal is the surface's there. Blending its corners' would tilt
  // the force by tens of degrees, and the sphere tool's facing test would
  // then leave one side of the end unpainted.
  const Vec3 facet = forest_.normal(hit.triangle);
  if (std::any_of(t.begin(), t.end(),
                  [&](std::uint32_t v) { return vertex_normals_[v].dot(facet) < kSharpCosine; })) {
    return facet;
  }
  Vec3 n = hit.barycentric[0] * vertex_normals_[t[0]] + hit.barycentric[1] * vertex_normals_[t[1]] +
           hit.barycentric[2] * vertex_normals_[t[2]];
  if (n.norm() == 0.0) n = facet;
  return n.normalized();
}

void PaintedMesh::begin_stroke() {
  if (stroke_open_) end_stroke();
  stroke_log_ = &history_.begin_step();
  forest_.attach_log(stroke_log_);
  log_scanned_ = 0;
  stroke_length_ = 0.0;
  merge_bucket_width_ = 0.0;
  stroke_open_ = true;
  previous_.reset();
  previous_influence_.reset();
  // Any merge this stroke makes is recorded in its step, and recording a
  // step discards the redo side, so families split again by an undo can go.
  for (NodeId id : resettle_) enqueue(id);
  resettle_.clear();
}

bool PaintedMesh::mark_queued(NodeId id) {
  if (id >= queued_.size()) queued_.resize(forest_.node_capacity() + 1024, 0);
  if (queued_[id]) return false;
  queued_[id] = 1;
  return true;
}

bool PaintedMesh::enqueue(NodeId id) {
  if (!mark_queued(id)) return false;
  merge_candidates_.push_back(id);
  return true;
}

void PaintedMesh::clear_pending() {
  for (NodeId id : merge_candidates_) queued_[id] = 0;
  for (const auto& [due, bucket] : merge_wait_) {
    for (NodeId id : bucket) queued_[id] = 0;
  }
  merge_candidates_.clear();
  merge_wait_.clear();
}

void PaintedMesh::queue_merge_candidates() {
  const EditLog& log = *stroke_log_;
  for (; log_scanned_ < log.size(); ++log_scanned_) {
    const ForestEdit& e = log[log_scanned_];
    if (e.kind == ForestEdit::Kind::kBisect) {
      enqueue(e.first);
      if (e.second != kNone) enqueue(e.second);
    } else if (e.kind == ForestEdit::Kind::kSetMaterial) {
      const NodeId parent = forest_.node(e.first).parent;
      if (parent != kNone) enqueue(parent);
    }
  }
}

std::size_t PaintedMesh::merge_outside(const std::optional<Capsule>& keep) {
  const std::size_t backlog = merge_candidates_.size();
  queue_merge_candidates();
  // Waiting families whose time has come, or all of them once the brush is off.
  while (!merge_wait_.empty() &&
         (!keep || static_cast<double>(merge_wait_.begin()->first + 1) * merge_bucket_width_ <=
                       stroke_length_)) {
    auto& bucket = merge_wait_.begin()->second;  // still flagged as queued
    merge_candidates_.insert(merge_candidates_.end(), bucket.begin(), bucket.end());
    merge_wait_.erase(merge_wait_.begin());
  }
  // This sample's own candidates sit last and are looked at first (twice
  // their number leaves room for the parents of what merges); the backlog of
  // earlier strokes gets a fixed share, so no single sample pays for it all.
  const std::size_t fresh = merge_candidates_.size() - backlog;
  MergeOptions merge;
  merge.keep = keep ? &*keep : nullptr;
  merge.max_visits = 2 * fresh + options_.settle_visits_per_sample;
  for (NodeId id : merge_candidates_) queued_[id] = 0;
  std::vector<NodeId> deferred;
  const std::size_t merges = merge_uniform(forest_, merge_candidates_, merge, &deferred);
  // What the budget left stays queued (and is flagged again without repeats).
  std::vector<NodeId> rest = std::move(merge_candidates_);
  merge_candidates_.clear();
  for (NodeId id : rest) enqueue(id);
  for (NodeId id : deferred) {
    if (!mark_queued(id)) continue;
    // The brush moves from keep->end; the family's bounding sphere can leave
    // the next region only after the brush has gone the rest of the way.
    const auto c = forest_.corners(id);
    const Vec3 g = (c[0] + c[1] + c[2]) / 3.0;
    const double spread = std::max({(c[0] - g).norm(), (c[1] - g).norm(), (c[2] - g).norm()});
    // The bound is weak for families ahead of the brush (it walks towards
    // them), so wait at least half the region's radius between looks.
    const double slack = keep->radius + spread - (g - keep->end).norm();
    if (merge_bucket_width_ <= 0.0) merge_bucket_width_ = 0.25 * keep->radius;
    const double due = stroke_length_ + std::max(slack, 0.5 * keep->radius);
    merge_wait_[static_cast<std::int64_t>(due / merge_bucket_width_)].push_back(id);
  }
  log_scanned_ = stroke_log_->size();  // merges are not candidates themselves
  return merges;
}

SampleResult PaintedMesh::add_sample(const StrokeSample& s) {
  if (!stroke_open_) throw InvalidInputError("a sample was given outside a stroke");
  validate(s);
  SampleResult result;
  const double radius = s.radius;
  const SurfaceHit hit = bvh_.closest_point(s.position, options_.contact_factor * radius);
  if (!hit.found()) {
    // The brush lifted off: the next contact starts a new swept segment.
    previous_.reset();
    previous_influence_.reset();
    result.merges = merge_outside(std::nullopt);
    return result;
  }
  result.contact = true;
  const Vec3 force =
      s.force_direction ? Vec3(s.force_direction->normalized()) : surface_normal(hit);
  const bool joined =
      previous_ && previous_->sample.radius == radius && previous_->sample.material == s.material;
  const Vec3 start = joined ? previous_->sample.position : s.position;

  const Capsule influence{start, s.position, options_.influence_factor * radius};
  roots_scratch_.clear();
  RefineOptions refine;
  refine.max_edge_length = options_.edge_factor * radius;
  if (joined) refine.already_refined = previous_influence_;
  // Base triangles wholly inside the previous region were refined then.
  bvh_.meeting(influence, roots_scratch_, joined ? &*previous_influence_ : nullptr);
  result.leaves_added = refine_region(forest_, influence, roots_scratch_, refine).leaves_added;

  const Capsule tool{start, s.position, radius};
  NodeId seeds[2];
  std::size_t seed_count = 0;
  seeds[seed_count++] = forest_.locate_leaf(hit.triangle, hit.point);
  if (joined)
    seeds[seed_count++] = forest_.locate_leaf(previous_->hit.triangle, previous_->hit.point);
  const ToolSweep sweep{tool, joined ? previous_->force : force, force, s.material};
  result.leaves_changed =
      paint_sweep(forest_, sweep, std::span<const NodeId>(seeds, seed_count), paint_scratch_)
          .changed_leaves;

  if (previous_) stroke_length_ += (s.position - previous_->sample.position).norm();
  result.merges = merge_outside(influence);
  previous_ = Contact{s, hit, force};
  previous_influence_ = influence;
  return result;
}

bool PaintedMesh::end_stroke() {
  if (!stroke_open_) return false;
  queue_merge_candidates();
  // The brush is off: every waiting family is due.
  for (auto& [due, bucket] : merge_wait_) {
    merge_candidates_.insert(merge_candidates_.end(), bucket.begin(), bucket.end());
  }
  merge_wait_.clear();
  forest_.attach_log(nullptr);
  const bool kept = history_.commit_step();
  stroke_log_ = nullptr;
  stroke_open_ = false;
  previous_.reset();
  previous_influence_.reset();
  return kept;
}

std::size_t PaintedMesh::settle() {
  if (stroke_open_ || settled()) return 0;
  if (history_.redo_count() > 0) {
    // Cannot happen through this class (undo settles first), but merging now
    // would break the steps that redo replays: leave the families split.
    clear_pending();
    return 0;
  }
  // The merges finish the newest step, so undo takes them back with it.
  forest_.attach_log(history_.newest_step());
  for (NodeId id : merge_candidates_) queued_[id] = 0;
  const std::size_t merges = merge_uniform(forest_, merge_candidates_);
  forest_.attach_log(nullptr);
  return merges;
}

SampleResult PaintedMesh::paint_stroke(const Stroke& stroke) {
  begin_stroke();
  SampleResult total;
  try {
    for (const StrokeSample& s : stroke.samples) {
      const SampleResult r = add_sample(s);
      total.contact = total.contact || r.contact;
      total.leaves_added += r.leaves_added;
      total.leaves_changed += r.leaves_changed;
      total.merges += r.merges;
    }
  } catch (...) {
    // A bad sample aborts the whole stroke: take back what it already did.
    abandon_step();
    throw;
  }
  end_stroke();
  total.merges += settle();
  return total;
}

void PaintedMesh::abandon_step() {
  if (!end_stroke()) return;
  undo();
  history_.drop_redo();
  resettle_.clear();  // the families it lists belong to the abandoned step
}

bool PaintedMesh::undo() {
  if (stroke_open_) end_stroke();
  settle();
  const EditLog* step = history_.newest_step();
  if (!history_.undo(forest_)) return false;
  for (const ForestEdit& e : *step) {
    if (e.kind != ForestEdit::Kind::kMerge) continue;
    resettle_.push_back(e.first);
    if (e.second != kNone) resettle_.push_back(e.second);
  }
  return true;
}

bool PaintedMesh::redo() {
  if (stroke_open_) end_stroke();
  settle();
  resettle_.clear();
  return history_.redo(forest_);
}

std::array<double, kMaterialCount> PaintedMesh::material_areas() const {
  std::array<double, kMaterialCount> areas{};
  for (NodeId root = 0; root < forest_.base_triangle_count(); ++root) {
    forest_.for_each_leaf(root, [&](NodeId leaf) {
      const Material m = forest_.node(leaf).material;
      if (m < kMaterialCount) areas[m] += forest_.area(leaf);
    });
  }
  return areas;
}

std::size_t PaintedMesh::memory_bytes() const {
  return forest_.memory_bytes() + bvh_.memory_bytes() + history_.memory_bytes() +
         base_->positions.capacity() * sizeof(Vec3) + base_->triangles.capacity() * sizeof(Tri) +
         vertex_normals_.capacity() * sizeof(Vec3);
}

void PaintedMesh::begin_trial_edit() {
  if (stroke_open_ || in_trial_) {
    throw InvalidInputError("a trial edit of the painting cannot start while a stroke is open");
  }
  trial_log_.clear();
  in_trial_ = true;
  forest_.attach_log(&trial_log_);
}

void PaintedMesh::merge_after_trial_edit() {
  // The families a step's edits can leave uniform, each once, in the order
  // of the edits: what end_stroke queues for settle().
  std::vector<NodeId> candidates;
  std::vector<bool> queued(forest_.node_capacity(), false);
  auto add = [&](NodeId id) {
    if (id == kNone || id >= queued.size() || queued[id]) return;
    queued[id] = true;
    candidates.push_back(id);
  };
  const std::size_t edits = trial_log_.size();
  for (std::size_t i = 0; i < edits; ++i) {
    const ForestEdit& e = trial_log_[i];
    if (e.kind == ForestEdit::Kind::kBisect) {
      add(e.first);
      add(e.second);
    } else if (e.kind == ForestEdit::Kind::kSetMaterial) {
      add(forest_.node(e.first).parent);
    }
  }
  merge_uniform(forest_, candidates);  // logged too, so taken back with the rest
}

void PaintedMesh::take_back_trial_edit() {
  forest_.attach_log(nullptr);
  for (auto it = trial_log_.rbegin(); it != trial_log_.rend(); ++it) forest_.apply_inverse(*it);
  trial_log_.clear();
  in_trial_ = false;
}

}  // namespace shotpaint
