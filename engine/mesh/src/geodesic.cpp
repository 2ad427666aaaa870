#include "lsmap/mesh/geodesic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <queue>
#include <string>
#include <utility>

#include "lsmap/core/error.h"
#include "lsmap/mesh/topology.h"

namespace lsmap {

namespace {

constexpr Scalar kInfinity = std::numeric_limits<Scalar>::infinity();

// The corners of a surface point with their straight-line distances to it.
struct Anchors {
  std::array<Index, 3> vertex{-1, -1, -1};
  std::array<Scalar, 3> offset{0, 0, 0};
  int count = 0;
  Vec3 position = Vec3::Zero();
};

Anchors anchors_of(const Mesh& mesh, const MeshPoint& p, const char* which) {
  Anchors a;
  if (p.is_vertex()) {
    const Index v = p.vertices[0];
    if (v < 0 || v >= mesh.num_vertices()) {
      throw_input_error(mesh.source(), std::string(which) + " point",
                        "vertex " + std::to_string(v) + " is out of range (the mesh has " +
                            std::to_string(mesh.num_vertices()) + " vertices)");
    }
    a.vertex[0] = v;
    a.count = 1;
    a.position = mesh.vertex(v);
    return a;
  }
  if (p.face >= mesh.num_faces()) {
    throw_input_error(mesh.source(), std::string(which) + " point",
                      "face " + std::to_string(p.face) + " is out of range (the mesh has " +
                          std::to_string(mesh.num_faces()) + " faces)");
  }
  if (!p.weights.allFinite()) {
    throw_input_error(
        mesh.source(), std::string(which) + " point",
        "the barycentric weights on face " + std::to_string(p.face) + " are not finite");
  }
  for (int c = 0; c < 3; ++c) {
    a.position += p.weights[c] * mesh.vertex(mesh.faces()(p.face, c));
  }
  for (int c = 0; c < 3; ++c) {
    const Index v = mesh.faces()(p.face, c);
    const Scalar d = (mesh.vertex(v) - a.position).norm();
    const auto end = a.vertex.begin() + a.count;
    const auto it = std::find(a.vertex.begin(), end, v);
    if (it == end) {
      a.vertex[static_cast<std::size_t>(a.count)] = v;
      a.offset[static_cast<std::size_t>(a.count)] = d;
      ++a.count;
    }
  }
  return a;
}

}  // namespace

struct EdgeGraphGeodesics::Workspace::Impl {
  std::vector<Scalar> distance;
  std::vector<char> settled;
  std::vector<Index> touched;
  std::vector<std::pair<Scalar, Index>> heap;

  void prepare(Index n) {
    if (distance.size() != static_cast<std::size_t>(n)) {
      distance.assign(static_cast<std::size_t>(n), kInfinity);
      settled.assign(static_cast<std::size_t>(n), 0);
      touched.clear();
    }
  }
  void reset() {
    for (const Index v : touched) {
      distance[static_cast<std::size_t>(v)] = kInfinity;
      settled[static_cast<std::size_t>(v)] = 0;
    }
    touched.clear();
    heap.clear();
  }
  void relax(Index v, Scalar d) {
    Scalar& current = distance[static_cast<std::size_t>(v)];
    if (d < current) {
      if (current == kInfinity) {
        touched.push_back(v);
      }
      current = d;
      heap.emplace_back(d, v);
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }
  // Pops the next unsettled vertex; false when the queue is empty.
  bool pop(Scalar& d, Index& v) {
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>());
      const auto top = heap.back();
      heap.pop_back();
      if (settled[static_cast<std::size_t>(top.second)] ||
          top.first > distance[static_cast<std::size_t>(top.second)]) {
        continue;
      }
      d = top.first;
      v = top.second;
      return true;
    }
    return false;
  }
  // Smallest key in the queue (possibly stale, which only makes it a lower bound).
  Scalar front() const { return heap.empty() ? kInfinity : heap.front().first; }
};

EdgeGraphGeodesics::Workspace::Workspace() : impl_(std::make_unique<Impl>()) {}
EdgeGraphGeodesics::Workspace::~Workspace() = default;
EdgeGraphGeodesics::Workspace::Workspace(Workspace&&) noexcept = default;
EdgeGraphGeodesics::Workspace& EdgeGraphGeodesics::Workspace::operator=(Workspace&&) noexcept =
    default;

EdgeGraphGeodesics::EdgeGraphGeodesics(const Mesh& mesh) : mesh_(&mesh) {
  const EdgeTopology topology = edges(mesh);
  const Adjacency adjacency = vertex_vertices(topology, mesh.num_vertices());
  offsets_ = adjacency.offsets;
  neighbours_ = adjacency.indices;
  lengths_.resize(neighbours_.size());
  for (Index v = 0; v < adjacency.rows(); ++v) {
    const Vec3 p = mesh.vertex(v);
    for (Index k = offsets_[static_cast<std::size_t>(v)];
         k < offsets_[static_cast<std::size_t>(v) + 1]; ++k) {
      lengths_[static_cast<std::size_t>(k)] =
          (mesh.vertex(neighbours_[static_cast<std::size_t>(k)]) - p).norm();
    }
  }
}

Scalar EdgeGraphGeodesics::distance(const MeshPoint& from, const MeshPoint& to) const {
  Workspace workspace;
  return distance(from, to, workspace);
}

Scalar EdgeGraphGeodesics::distance(const MeshPoint& from, const MeshPoint& to,
                                    Workspace& workspace, Scalar max_distance) const {
  const Anchors source = anchors_of(*mesh_, from, "source");
  const Anchors target = anchors_of(*mesh_, to, "target");

  Scalar best = kInfinity;
  if (!from.is_vertex() && !to.is_vertex() && from.face == to.face) {
    best = (source.position - target.position).norm();  // straight line inside one triangle
  }

  Workspace::Impl& ws = *workspace.impl_;
  ws.prepare(mesh_->num_vertices());
  for (int i = 0; i < source.count; ++i) {
    ws.relax(source.vertex[static_cast<std::size_t>(i)],
             source.offset[static_cast<std::size_t>(i)]);
  }
  int targets_left = target.count;
  Scalar d = 0;
  Index u = -1;
  while (targets_left > 0 && ws.front() < best && ws.front() <= max_distance && ws.pop(d, u)) {
    if (d >= best || d > max_distance) {
      break;
    }
    ws.settled[static_cast<std::size_t>(u)] = 1;
    for (int i = 0; i < target.count; ++i) {
      if (target.vertex[static_cast<std::size_t>(i)] == u) {
        best = std::min(best, d + target.offset[static_cast<std::size_t>(i)]);
        --targets_left;
      }
    }
    for (Index k = offsets_[static_cast<std::size_t>(u)];
         k < offsets_[static_cast<std::size_t>(u) + 1]; ++k) {
      const Index w = neighbours_[static_cast<std::size_t>(k)];
      if (!ws.settled[static_cast<std::size_t>(w)]) {
        ws.relax(w, d + lengths_[static_cast<std::size_t>(k)]);
      }
    }
  }
  ws.reset();
  return best <= max_distance ? best : kInfinity;
}

Vector EdgeGraphGeodesics::distances_from(Index source) const {
  if (source < 0 || source >= mesh_->num_vertices()) {
    throw_input_error(mesh_->source(), "source vertex",
                      std::to_string(source) + " is out of range (the mesh has " +
                          std::to_string(mesh_->num_vertices()) + " vertices)");
  }
  Workspace workspace;
  return distances_from(MeshPoint::at_vertex(source), workspace);
}

Vector EdgeGraphGeodesics::distances_from(const MeshPoint& source, Workspace& workspace) const {
  const Anchors start = anchors_of(*mesh_, source, "source");
  Workspace::Impl& ws = *workspace.impl_;
  ws.prepare(mesh_->num_vertices());
  for (int i = 0; i < start.count; ++i) {
    ws.relax(start.vertex[static_cast<std::size_t>(i)], start.offset[static_cast<std::size_t>(i)]);
  }
  Scalar d = 0;
  Index u = -1;
  while (ws.pop(d, u)) {
    ws.settled[static_cast<std::size_t>(u)] = 1;
    for (Index k = offsets_[static_cast<std::size_t>(u)];
         k < offsets_[static_cast<std::size_t>(u) + 1]; ++k) {
      const Index w = neighbours_[static_cast<std::size_t>(k)];
      if (!ws.settled[static_cast<std::size_t>(w)]) {
        ws.relax(w, d + lengths_[static_cast<std::size_t>(k)]);
      }
    }
  }
  Vector result(mesh_->num_vertices());
  for (Index v = 0; v < mesh_->num_vertices(); ++v) {
    result[v] = ws.distance[static_cast<std::size_t>(v)];
  }
  ws.reset();
  return result;
}

}  // namespace lsmap
