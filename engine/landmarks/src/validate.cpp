// Landmark validation: conflicts, duplicates, a landmark on every component, at
// least three non-collinear landmarks per constrained component, and the
// distance-correlation warning.

#include "lsmap/landmarks/validate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "detail.h"
#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"
#include "lsmap/mesh/unit_frame.h"

namespace lsmap {

using landmarks_detail::format_double;
using landmarks_detail::format_vec;
using landmarks_detail::mesh_label;

namespace {

constexpr Scalar weight_tolerance = 1e-9;

// A point as its weighted vertices: (vertex, weight) with weight > tolerance,
// sorted by vertex, so equal points given on different faces compare equal.
struct PointKey {
  std::vector<Index> vertices;
  std::vector<Scalar> weights;
};

PointKey key_of(const MeshPoint& p) {
  std::vector<std::pair<Index, Scalar>> terms;
  if (p.is_vertex()) {
    terms.emplace_back(p.vertices[0], 1.0);
  } else {
    for (int c = 0; c < 3; ++c) {
      if (p.weights[c] <= weight_tolerance) continue;
      auto it = std::find_if(terms.begin(), terms.end(),
                             [&](const auto& t) { return t.first == p.vertices[c]; });
      if (it == terms.end()) {
        terms.emplace_back(p.vertices[c], p.weights[c]);
      } else {
        it->second += p.weights[c];
      }
    }
    std::sort(terms.begin(), terms.end());
  }
  PointKey key;
  for (const auto& [v, w] : terms) {
    key.vertices.push_back(v);
    key.weights.push_back(w);
  }
  return key;
}

bool same_point(const PointKey& a, const PointKey& b) {
  if (a.vertices != b.vertices) return false;
  for (std::size_t i = 0; i < a.weights.size(); ++i) {
    if (std::abs(a.weights[i] - b.weights[i]) > weight_tolerance) return false;
  }
  return true;
}

std::string describe(const MeshPoint& p) {
  if (p.is_vertex()) return "vertex " + std::to_string(p.vertices[0]);
  return "the point with weights " + format_vec(p.weights) + " on face " + std::to_string(p.face);
}

// Points with the same vertex set, by index of their landmark (kept landmarks only).
class PointTable {
 public:
  // The kept landmark whose point equals `key`, or -1.
  long find(const PointKey& key) const {
    const auto it = buckets_.find(key.vertices);
    if (it == buckets_.end()) return -1;
    for (const auto& [other, index] : it->second) {
      if (same_point(key, other)) return static_cast<long>(index);
    }
    return -1;
  }
  void add(PointKey key, std::size_t index) {
    std::vector<Index> vertices = key.vertices;
    buckets_[std::move(vertices)].emplace_back(std::move(key), index);
  }

 private:
  std::map<std::vector<Index>, std::vector<std::pair<PointKey, std::size_t>>> buckets_;
};

void check_range(const MeshPoint& p, const Mesh& mesh, const char* which, const std::string& source,
                 const std::string& element) {
  const auto bad_vertex = [&](Index v) { return v < 0 || v >= mesh.num_vertices(); };
  if (p.is_vertex()) {
    if (bad_vertex(p.vertices[0])) {
      throw_input_error(source, element,
                        "vertex " + std::to_string(p.vertices[0]) + " is out of range for " +
                            mesh_label(which, mesh) + " with " +
                            std::to_string(mesh.num_vertices()) + " vertices");
    }
    return;
  }
  if (p.face >= mesh.num_faces()) {
    throw_input_error(source, element,
                      "face " + std::to_string(p.face) + " is out of range for " +
                          mesh_label(which, mesh) + " with " + std::to_string(mesh.num_faces()) +
                          " faces");
  }
  for (int c = 0; c < 3; ++c) {
    if (p.vertices[c] != mesh.faces()(p.face, c)) {
      throw_input_error(source, element,
                        "the point on face " + std::to_string(p.face) + " of " +
                            mesh_label(which, mesh) +
                            " does not list that face's corners (use MeshPoint::on_face)");
    }
  }
  if (!p.weights.allFinite()) {
    throw_input_error(source, element,
                      "the point on face " + std::to_string(p.face) + " of " +
                          mesh_label(which, mesh) + " has non-finite weights");
  }
}

// Component of a landmark point (-1 for an unreferenced vertex).
Index component_of(const MeshPoint& p, const Components& components) {
  if (p.is_vertex()) return components.vertex_component[p.vertices[0]];
  return components.face_component[p.face];
}

// "line 1, line 2 and line 3" (the first few labels of `held`).
std::string label_list(const std::vector<std::string>& labels,
                       const std::vector<std::size_t>& held) {
  constexpr std::size_t shown = 4;
  std::string out;
  for (std::size_t k = 0; k < held.size() && k < shown; ++k) {
    if (k > 0) out += (k + 1 == held.size()) ? " and " : ", ";
    out += labels[held[k]];
  }
  if (held.size() > shown) out += " and " + std::to_string(held.size() - shown) + " more";
  return out;
}

// A component that holds landmarks needs at least 3 of them not on one line:
// otherwise the least-squares system fixes it only up to a point, a segment or
// a line, and the mapped component collapses onto it (exit 3, not a silent
// degenerate result). `part` is "component 3", or empty for a one-component mesh.
void check_spread(const Landmarks& kept, const std::vector<std::string>& labels,
                  const std::vector<std::size_t>& held, const Mesh& mesh, const char* which,
                  bool src_side, const std::string& source, const std::string& part) {
  if (held.empty()) return;
  const std::string where = mesh_label(which, mesh) + (part.empty() ? "" : " " + part);
  const std::string need =
      "; a mapped surface needs at least 3 landmarks that are not on one line on each "
      "connected component that holds any (with fewer it collapses onto them)";
  if (held.size() < 3) {
    throw_input_error(source, "",
                      where + " holds only " + std::to_string(held.size()) + " landmark" +
                          (held.size() == 1 ? "" : "s") + " (" + label_list(labels, held) + ")" +
                          need);
  }
  // In the mesh's unit frame: squared lengths of 1e-200 or 1e307 units would
  // underflow or overflow (issue 15).
  bool framed = false;
  const UnitFrame frame = unit_frame_of(mesh.vertices(), framed);
  if (!framed && std::isinf(stable_bbox_diagonal(mesh.vertices()))) unit_frame(mesh);  // throws
  std::vector<Vec3> p;
  p.reserve(held.size());
  for (std::size_t i : held) {
    p.push_back(frame.to_unit((src_side ? kept[i].src : kept[i].dst).position(mesh.vertices())));
  }
  // Farthest point a from p[0], farthest b from a: |ab| is at least half the
  // set's diameter, and the set is on one line iff every point is on line ab.
  const auto farthest = [&](const Vec3& from) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < p.size(); ++k) {
      if ((p[k] - from).squaredNorm() > (p[best] - from).squaredNorm()) best = k;
    }
    return best;
  };
  const Vec3 a = p[farthest(p[0])];
  const Vec3 b = p[farthest(a)];
  const Scalar length = (b - a).norm();
  Scalar off_line = 0;
  if (length > 0) {
    const Vec3 u = (b - a) / length;
    for (const Vec3& q : p) {
      const Vec3 d = q - a;
      off_line = std::max(off_line, (d - d.dot(u) * u).norm());
    }
  }
  constexpr Scalar collinear_tolerance = 1e-6;  // relative to |ab|
  if (off_line <= collinear_tolerance * length) {
    throw_input_error(source, "",
                      where + ": its " + std::to_string(held.size()) + " landmarks (" +
                          label_list(labels, held) + ") lie on one line" + need);
  }
}

// Checks mesh `which` (M1: src sides, M2: dst sides); fills the report's lists.
void check_components(const Landmarks& kept, const std::vector<std::string>& labels,
                      const Mesh& mesh, const char* which, bool src_side, const std::string& source,
                      ComponentPolicy policy, Index& count,
                      std::vector<UnconstrainedComponent>& unconstrained,
                      std::vector<Index>& unreferenced, std::vector<std::string>& notes) {
  const Components components = connected_components(mesh);
  count = components.count;
  unreferenced = components.isolated_vertices;
  std::vector<bool> has_landmark(static_cast<std::size_t>(components.count), false);
  std::vector<std::vector<std::size_t>> held(static_cast<std::size_t>(components.count));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const MeshPoint& p = src_side ? kept[i].src : kept[i].dst;
    const Index c = component_of(p, components);
    if (c < 0) {
      notes.push_back(source + ": " + labels[i] + ": " + mesh_label(which, mesh) + " " +
                      describe(p) + " is on no face; this landmark constrains no surface");
      continue;
    }
    has_landmark[static_cast<std::size_t>(c)] = true;
    held[static_cast<std::size_t>(c)].push_back(i);
  }
  for (Index c = 0; c < components.count; ++c) {
    check_spread(kept, labels, held[static_cast<std::size_t>(c)], mesh, which, src_side, source,
                 components.count > 1 ? "component " + std::to_string(c) : std::string());
  }

  std::vector<UnconstrainedComponent> missing;
  for (Index c = 0; c < components.count; ++c) {
    if (has_landmark[static_cast<std::size_t>(c)]) continue;
    UnconstrainedComponent u;
    u.component = c;
    missing.push_back(std::move(u));
  }
  if (!missing.empty()) {
    // One pass over vertices and faces fills all missing components.
    std::vector<long> slot(static_cast<std::size_t>(components.count), -1);
    for (std::size_t k = 0; k < missing.size(); ++k) {
      slot[static_cast<std::size_t>(missing[k].component)] = static_cast<long>(k);
    }
    for (Index v = 0; v < mesh.num_vertices(); ++v) {
      const Index c = components.vertex_component[v];
      if (c < 0 || slot[static_cast<std::size_t>(c)] < 0) continue;
      missing[static_cast<std::size_t>(slot[static_cast<std::size_t>(c)])].vertex_list.push_back(v);
    }
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const long k = slot[static_cast<std::size_t>(components.face_component[f])];
      if (k >= 0) ++missing[static_cast<std::size_t>(k)].faces;
    }
    for (UnconstrainedComponent& u : missing) {
      u.vertices = static_cast<Index>(u.vertex_list.size());
      u.example_vertex = u.vertex_list.empty() ? -1 : u.vertex_list.front();
    }
  }

  const auto component_text = [&](const UnconstrainedComponent& u) {
    return "component " + std::to_string(u.component) + " (" + std::to_string(u.vertices) +
           " vertices, " + std::to_string(u.faces) + " faces, e.g. vertex " +
           std::to_string(u.example_vertex) + ")";
  };
  if (!missing.empty() && policy == ComponentPolicy::require) {
    std::string message = mesh_label(which, mesh) + ": " + component_text(missing.front()) +
                          " of its " + std::to_string(components.count) +
                          " connected components has no landmark";
    if (missing.size() > 1) {
      message += " (nor do " + std::to_string(missing.size() - 1) + " more components)";
    }
    message +=
        "; every component needs at least one, or use the pin policy to keep unconstrained "
        "components in place";
    throw_input_error(source, "", message);
  }
  for (const UnconstrainedComponent& u : missing) {
    notes.push_back(mesh_label(which, mesh) + ": " + component_text(u) +
                    " has no landmark; it will be pinned in place");
  }
  unconstrained = std::move(missing);
  if (!unreferenced.empty()) {
    notes.push_back(mesh_label(which, mesh) + ": " + std::to_string(unreferenced.size()) +
                    " vertices are on no face (e.g. vertex " +
                    std::to_string(unreferenced.front()) + "); they will be pinned in place");
  }
}

}  // namespace

LandmarkReport validate_landmarks(const Landmarks& landmarks, const Mesh& m1, const Mesh& m2,
                                  const std::string& source, ComponentPolicy policy,
                                  const std::vector<std::string>& elements) {
  if (!elements.empty() && elements.size() != landmarks.size()) {
    throw UsageError("validate_landmarks: " + std::to_string(elements.size()) +
                     " element labels for " + std::to_string(landmarks.size()) + " landmarks");
  }
  const auto label = [&](std::size_t i) {
    if (!elements.empty()) return elements[i];
    std::string out = "landmark " + std::to_string(i);
    if (!landmarks[i].name.empty()) out += " (\"" + landmarks[i].name + "\")";
    return out;
  };

  LandmarkReport report;
  // Before anything about landmarks: a mesh without faces cannot be mapped (the
  // pipeline's message, so both checks read the same).
  for (const Mesh* m : {&m1, &m2}) {
    if (m->num_faces() == 0) {
      throw_input_error(m->source(), "", "mesh has no faces; expected a triangle mesh");
    }
  }
  if (landmarks.empty()) {
    throw_input_error(source, "", "no landmarks; at least one landmark pair is needed");
  }

  PointTable src_points, dst_points;
  std::vector<std::string> kept_labels;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    const LandmarkPair& pair = landmarks[i];
    const std::string element = label(i);
    check_range(pair.src, m1, "M1", source, element);
    check_range(pair.dst, m2, "M2", source, element);
    PointKey src_key = key_of(pair.src);
    PointKey dst_key = key_of(pair.dst);

    if (const long j = src_points.find(src_key); j >= 0) {
      const LandmarkPair& other = report.landmarks[static_cast<std::size_t>(j)];
      const std::string& other_label = kept_labels[static_cast<std::size_t>(j)];
      if (same_point(dst_key, key_of(other.dst))) {
        report.dropped_duplicates.push_back(i);
        report.notes.push_back(source + ": " + element + " repeats " + other_label +
                               " and was dropped");
        continue;
      }
      throw_input_error(source, "",
                        mesh_label("M1", m1) + " " + describe(pair.src) +
                            " is constrained twice to different targets: " + other_label +
                            " maps it to M2 " + describe(other.dst) + ", " + element + " to M2 " +
                            describe(pair.dst));
    }
    if (const long j = dst_points.find(dst_key); j >= 0) {
      const LandmarkPair& other = report.landmarks[static_cast<std::size_t>(j)];
      const std::string& other_label = kept_labels[static_cast<std::size_t>(j)];
      throw_input_error(source, "",
                        mesh_label("M2", m2) + " " + describe(pair.dst) +
                            " is constrained twice to different targets: " + other_label +
                            " maps it to M1 " + describe(other.src) + ", " + element + " to M1 " +
                            describe(pair.src));
    }
    const std::size_t k = report.landmarks.size();
    src_points.add(std::move(src_key), k);
    dst_points.add(std::move(dst_key), k);
    report.landmarks.push_back(pair);
    report.input_index.push_back(i);
    kept_labels.push_back(element);
  }

  check_components(report.landmarks, kept_labels, m1, "M1", true, source, policy,
                   report.m1_components, report.m1_unconstrained, report.m1_unreferenced,
                   report.notes);
  check_components(report.landmarks, kept_labels, m2, "M2", false, source, policy,
                   report.m2_components, report.m2_unconstrained, report.m2_unreferenced,
                   report.notes);

  report.distance_correlation = landmark_distance_correlation(report.landmarks, m1, m2);
  if (report.distance_correlation < distance_correlation_warning) {
    report.warnings.push_back(
        source + ": the pairwise distances of the landmarks on M1 and on M2 correlate only " +
        format_double(std::round(report.distance_correlation * 1000) / 1000) +
        " (expected close to 1 for corresponding points): are M1 and M2, or the file's two "
        "columns, swapped?");
  }
  return report;
}

Scalar landmark_distance_correlation(const Landmarks& landmarks, const Mesh& m1, const Mesh& m2) {
  constexpr std::size_t max_landmarks = 2000;  // 2 million distances at most
  const std::size_t n = std::min(landmarks.size(), max_landmarks);
  if (n < 4) return std::numeric_limits<Scalar>::quiet_NaN();
  // Each mesh in its unit frame (the correlation does not change with the
  // units, and squares of 1e150 units would overflow).
  bool framed = false;
  const UnitFrame f1 = unit_frame_of(m1.vertices(), framed);
  const UnitFrame f2 = unit_frame_of(m2.vertices(), framed);
  std::vector<Vec3> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = f1.to_unit(landmarks[i].src.position(m1.vertices()));
    b[i] = f2.to_unit(landmarks[i].dst.position(m2.vertices()));
  }
  // Two passes (means, then centred sums) keep the sums well conditioned.
  const auto for_each_pair = [&](auto&& f) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) f((a[i] - a[j]).norm(), (b[i] - b[j]).norm());
    }
  };
  Scalar sum_x = 0, sum_y = 0;
  for_each_pair([&](Scalar x, Scalar y) {
    sum_x += x;
    sum_y += y;
  });
  const Scalar count = static_cast<Scalar>(n * (n - 1) / 2);
  const Scalar mean_x = sum_x / count, mean_y = sum_y / count;
  Scalar sxx = 0, syy = 0, sxy = 0;
  for_each_pair([&](Scalar x, Scalar y) {
    sxx += (x - mean_x) * (x - mean_x);
    syy += (y - mean_y) * (y - mean_y);
    sxy += (x - mean_x) * (y - mean_y);
  });
  if (!(sxx > 0) || !(syy > 0)) return std::numeric_limits<Scalar>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

std::array<std::vector<Index>, 2> pinned_vertices(const LandmarkReport& report) {
  std::array<std::vector<Index>, 2> pins;
  for (const auto& c : report.m1_unconstrained) {
    pins[0].insert(pins[0].end(), c.vertex_list.begin(), c.vertex_list.end());
  }
  for (const auto& c : report.m2_unconstrained) {
    pins[1].insert(pins[1].end(), c.vertex_list.begin(), c.vertex_list.end());
  }
  return pins;
}

}  // namespace lsmap
