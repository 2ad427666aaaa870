// Diagnosis of the two-sided consistency step (see consistency_eval.h).
#include "consistency_eval.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>

#include "gt_landmarks.h"
#include "lsmap/core/error.h"
#include "lsmap/io/mesh_io.h"
#include "lsmap/mesh/geodesic.h"
#include "lsmap/register/consistency.h"
#include "lsmap/register/correspondences.h"
#include "lsmap/register/untangle.h"

namespace lsmap::experiments {
namespace {

struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(Index n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), Index{0});
  }
  Index find(Index v) {
    while (parent[static_cast<std::size_t>(v)] != v)
      v = parent[static_cast<std::size_t>(v)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  }
  void join(Index a, Index b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

// One side: source S (its connectivity), target T; forward = S' (on T), reverse = T' (on S);
// truth[k] = (source vertex, its true target vertex).
// Per landmark k, edge-graph distances from its vertex on S (dS[k]) and on T (dT[k]).
struct LandmarkFields {
  std::vector<Vector> dS, dT;
};

LandmarkFields landmark_fields(const Mesh& S, const Mesh& T,
                               const std::vector<std::pair<Index, Index>>& landmarks) {
  LandmarkFields L;
  const EdgeGraphGeodesics gs(S), gt(T);
  for (const auto& [a, b] : landmarks) {
    L.dS.push_back(gs.distances_from(a));
    L.dT.push_back(gt.distances_from(b));
  }
  return L;
}

// Per source vertex v, the mean over its `nearest` nearest landmarks (on S) of
// |dS(v) * scale - dT(x)|, x = the image of v located on T (face + weights), over sqrt(area(T)):
// how far the image breaks the landmark distances (0 for an isometry that keeps them).
Vector signature_error(const Mesh& T, const LandmarkFields& L, const std::vector<SurfacePoint>& at,
                       Scalar scale, int nearest) {
  const Index n = static_cast<Index>(at.size());
  const Index K = static_cast<Index>(L.dS.size());
  const Triangles& F = T.faces();
  const Scalar norm = 1 / std::sqrt(T.area());
  Vector e = Vector::Zero(n);
  std::vector<std::pair<Scalar, Index>> order(static_cast<std::size_t>(K));
  for (Index v = 0; v < n; ++v) {
    const SurfacePoint& h = at[static_cast<std::size_t>(v)];
    if (!h.found() || K == 0) continue;
    for (Index k = 0; k < K; ++k)
      order[static_cast<std::size_t>(k)] = {L.dS[static_cast<std::size_t>(k)][v], k};
    const Index m = std::min<Index>(nearest, K);
    std::partial_sort(order.begin(), order.begin() + m, order.end());
    Scalar sum = 0;
    for (Index j = 0; j < m; ++j) {
      const Index k = order[static_cast<std::size_t>(j)].second;
      const Vector& d = L.dT[static_cast<std::size_t>(k)];
      const Scalar dt = h.weights[0] * d[F(h.face, 0)] + h.weights[1] * d[F(h.face, 1)] +
                        h.weights[2] * d[F(h.face, 2)];
      sum += std::abs(order[static_cast<std::size_t>(j)].first * scale - dt);
    }
    e[v] = sum / m * norm;
  }
  return e;
}

void evaluate_side(const char* name, const Mesh& S, const Mesh& T, const Points& forward,
                   const Points& reverse, const std::vector<std::pair<Index, Index>>& truth,
                   const std::vector<std::pair<Index, Index>>& landmarks,
                   const std::vector<Scalar>& tolerances) {
  const Mesh rev = T.with_vertices(reverse);
  const SurfaceIndex rev_index(rev);
  const std::vector<SurfacePoint> inv = inverse_estimate(S, T, rev, rev_index);
  const Vector d = disagreement(forward, inv, T);
  Points B = forward;
  for (Index v = 0; v < B.rows(); ++v)
    if (inv[static_cast<std::size_t>(v)].found()) B.row(v) = inv[static_cast<std::size_t>(v)].point;
  const Scalar scale = 1 / std::sqrt(T.area());
  const Index n = S.num_vertices();
  Vector errA = Vector::Constant(n, -1), errB = Vector::Constant(n, -1);
  std::vector<Index> truth_of(static_cast<std::size_t>(n), -1);
  for (const auto& [v, u] : truth) truth_of[static_cast<std::size_t>(v)] = u;
  for (const auto& [v, u] : truth) {
    errA[v] = (forward.row(v) - T.vertices().row(u)).norm() * scale;
    errB[v] = (B.row(v) - T.vertices().row(u)).norm() * scale;
  }
  const SurfaceIndex t_index(T);
  const TargetSurface target(T, t_index, false);
  const std::vector<std::uint8_t> flipA = flipped_faces(S.faces(), forward, target);
  const std::vector<std::uint8_t> flipB = flipped_faces(S.faces(), B, target);
  const Triangles& F = S.faces();
  const Scalar rest = std::sqrt(T.area() / S.area());
  // Landmark signatures of both candidates (zero without landmarks).
  Vector sigA = Vector::Zero(S.num_vertices()), sigB = sigA;
  if (!landmarks.empty()) {
    const LandmarkFields L = landmark_fields(S, T, landmarks);
    sigA = signature_error(T, L, t_index.closest_points(forward), rest, 5);
    sigB = signature_error(T, L, inv, rest, 5);
  }
  Scalar meanA = 0, meanB = 0;
  Index counted = 0;
  for (Index v = 0; v < n; ++v)
    if (errA[v] >= 0) meanA += errA[v], meanB += errB[v], ++counted;
  std::printf(
      "%s: %lld vertices, GT err (Euclidean) forward %.5f, inverse %.5f; flipped %.2f / %.2f %%\n",
      name, static_cast<long long>(n), meanA / counted, meanB / counted,
      100.0 * std::count(flipA.begin(), flipA.end(), 1) / F.rows(),
      100.0 * std::count(flipB.begin(), flipB.end(), 1) / F.rows());
  for (Scalar tol : tolerances) {
    std::vector<std::uint8_t> dis(static_cast<std::size_t>(n), 0);
    for (Index v = 0; v < n; ++v) dis[static_cast<std::size_t>(v)] = d[v] > tol;
    UnionFind uf(n);
    for (Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const Index a = F(f, c), b = F(f, (c + 1) % 3);
        if (dis[static_cast<std::size_t>(a)] && dis[static_cast<std::size_t>(b)]) uf.join(a, b);
      }
    struct Region {
      Index vertices = 0, gt = 0, facesA = 0, facesB = 0, faces = 0;
      Scalar errA = 0, errB = 0, strainA = 0, strainB = 0, dsum = 0, sigA = 0, sigB = 0;
    };
    std::vector<Index> id(static_cast<std::size_t>(n), -1);
    std::vector<Region> regions;
    for (Index v = 0; v < n; ++v) {
      if (!dis[static_cast<std::size_t>(v)]) continue;
      const Index r = uf.find(v);
      if (id[static_cast<std::size_t>(r)] < 0) {
        id[static_cast<std::size_t>(r)] = static_cast<Index>(regions.size());
        regions.emplace_back();
      }
      Region& g = regions[static_cast<std::size_t>(id[static_cast<std::size_t>(r)])];
      id[static_cast<std::size_t>(v)] = id[static_cast<std::size_t>(r)];
      ++g.vertices;
      g.dsum += d[v];
      g.sigA += sigA[v];
      g.sigB += sigB[v];
      if (errA[v] >= 0) ++g.gt, g.errA += errA[v], g.errB += errB[v];
    }
    // Faces with a corner in a region: flipped counts and edge strain of both candidates.
    for (Index f = 0; f < F.rows(); ++f) {
      Index r = -1;
      for (int c = 0; c < 3; ++c)
        if (dis[static_cast<std::size_t>(F(f, c))]) r = id[static_cast<std::size_t>(F(f, c))];
      if (r < 0) continue;
      Region& g = regions[static_cast<std::size_t>(r)];
      ++g.faces;
      g.facesA += flipA[static_cast<std::size_t>(f)];
      g.facesB += flipB[static_cast<std::size_t>(f)];
      for (int c = 0; c < 3; ++c) {
        const Index a = F(f, c), b = F(f, (c + 1) % 3);
        const Scalar l0 = rest * (S.vertices().row(a) - S.vertices().row(b)).norm();
        if (!(l0 > 0)) continue;
        const Scalar la = (forward.row(a) - forward.row(b)).norm() / l0;
        const Scalar lb = (B.row(a) - B.row(b)).norm() / l0;
        g.strainA += (la - 1) * (la - 1);
        g.strainB += (lb - 1) * (lb - 1);
      }
    }
    Index nd = 0, gtd = 0, bbetter = 0;
    Scalar ea = 0, eb = 0;
    for (Index v = 0; v < n; ++v)
      if (dis[static_cast<std::size_t>(v)]) {
        ++nd;
        if (errA[v] >= 0) ++gtd, ea += errA[v], eb += errB[v], bbetter += errB[v] < errA[v];
      }
    // Whole-map GT error if B replaces A in the chosen regions.
    auto replaced = [&](auto choose) {
      Scalar sum = 0;
      for (Index v = 0; v < n; ++v) {
        if (errA[v] < 0) continue;
        const bool b = dis[static_cast<std::size_t>(v)] &&
                       choose(regions[static_cast<std::size_t>(id[static_cast<std::size_t>(v)])]);
        sum += b ? errB[v] : errA[v];
      }
      return sum / counted;
    };
    // Blends of both candidates (not projected onto T): the midpoint in every region and at
    // every vertex, and a quarter of the way towards the inverse in every region.
    auto blended = [&](Index v, Scalar t) {
      const Index u = truth_of[static_cast<std::size_t>(v)];
      return ((1 - t) * forward.row(v) + t * B.row(v) - T.vertices().row(u)).norm() * scale;
    };
    Scalar mid = 0, mid_all = 0, w25 = 0;
    for (Index v = 0; v < n; ++v) {
      if (errA[v] < 0) continue;
      const bool in_region = dis[static_cast<std::size_t>(v)];
      mid += in_region ? blended(v, 0.5) : errA[v];
      mid_all += blended(v, 0.5);
      w25 += in_region ? blended(v, 0.25) : errA[v];
    }
    std::printf(
        "    midpoint in every region: whole-map err %.5f; at every vertex %.5f; 1/4 towards the "
        "inverse in every region %.5f\n",
        mid / counted, mid_all / counted, w25 / counted);
    auto oracle = [](const Region& g) { return g.gt > 0 && g.errB < g.errA; };
    auto by_flips = [](const Region& g) { return g.facesB < g.facesA; };
    auto by_strain = [](const Region& g) { return g.strainB < g.strainA; };
    auto by_both = [](const Region& g) {
      return g.facesB < g.facesA || (g.facesB == g.facesA && g.strainB < g.strainA);
    };
    auto flips_and_strain = [](const Region& g) {
      return g.facesB <= g.facesA && g.strainB < g.strainA;
    };
    auto by_sig = [](const Region& g) { return g.sigB < g.sigA; };
    auto flips_or_sig = [](const Region& g) {
      return g.facesB <= g.facesA && (g.facesB < g.facesA || g.sigB < g.sigA);
    };
    auto sig_unless_flips = [](const Region& g) {
      return g.sigB < g.sigA && g.facesB <= g.facesA + g.faces / 20;
    };
    auto agree = [&](auto rule) {
      Index right = 0, total = 0;
      for (const Region& g : regions)
        if (g.gt > 0) ++total, right += rule(g) == oracle(g);
      return 100.0 * right / std::max<Index>(1, total);
    };
    Index big = 0;
    for (const Region& g : regions) big += g.vertices >= 10;
    std::printf(
        "  tol %.3f: disagree %.2f %% of vertices (%zu regions, %lld of >= 10 v); there GT err "
        "forward %.4f inverse %.4f, inverse better at %.1f %%\n",
        tol, 100.0 * nd / n, regions.size(), static_cast<long long>(big), gtd ? ea / gtd : 0.0,
        gtd ? eb / gtd : 0.0, gtd ? 100.0 * bbetter / gtd : 0.0);
    std::printf(
        "    whole-map err: forward %.5f | inverse in regions: all %.5f oracle %.5f flips %.5f "
        "strain %.5f flips-then-strain %.5f flips<=&strain %.5f | rule = oracle: flips %.0f "
        "strain %.0f f-t-s %.0f f<=&s %.0f %%\n",
        meanA / counted, replaced([](const Region&) { return true; }), replaced(oracle),
        replaced(by_flips), replaced(by_strain), replaced(by_both), replaced(flips_and_strain),
        agree(by_flips), agree(by_strain), agree(by_both), agree(flips_and_strain));
    if (!landmarks.empty())
      std::printf(
          "    landmark signature: whole-map err sig %.5f flips-or-sig %.5f sig-unless-flips %.5f "
          "| rule = oracle: sig %.0f flips-or-sig %.0f sig-unless-flips %.0f %%\n",
          replaced(by_sig), replaced(flips_or_sig), replaced(sig_unless_flips), agree(by_sig),
          agree(flips_or_sig), agree(sig_unless_flips));
    // The largest regions.
    std::vector<std::size_t> order(regions.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return regions[a].vertices > regions[b].vertices;
    });
    for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k) {
      const Region& g = regions[order[k]];
      std::printf(
          "    region %lld v: d %.4f, GT err fwd %.4f inv %.4f; flipped faces fwd %lld inv %lld of "
          "%lld; strain fwd %.3f inv %.3f; signature fwd %.4f inv %.4f\n",
          static_cast<long long>(g.vertices), g.dsum / g.vertices, g.gt ? g.errA / g.gt : 0.0,
          g.gt ? g.errB / g.gt : 0.0, static_cast<long long>(g.facesA),
          static_cast<long long>(g.facesB), static_cast<long long>(g.faces),
          g.strainA / std::max<Index>(1, g.faces), g.strainB / std::max<Index>(1, g.faces),
          g.sigA / g.vertices, g.sigB / g.vertices);
    }
  }
}

}  // namespace

CLI::App* add_consistency_eval(CLI::App& app, ConsistencyEvalOptions& o, std::string& which) {
  CLI::App* sub = app.add_subcommand(
      "consistency-eval",
      "Two-sided consistency diagnosis of a map folder (M1' against M2' as an inverse estimate)");
  sub->add_option("--m1", o.m1, "Mesh M1")->required();
  sub->add_option("--m2", o.m2, "Mesh M2")->required();
  sub->add_option("--map", o.map_dir, "Folder of `lsmap map` (m1_as_m2.obj, m2_as_m1.obj)")
      ->required();
  sub->add_option("--gt", o.gt, "identity, or a dense map file")->capture_default_str();
  sub->add_option("--gt-base", o.gt_base, "Index base of the dense map")->capture_default_str();
  sub->add_option("--tolerances", o.tolerances, "Disagreement tolerances (/ sqrt(area))");
  sub->add_option("--landmarks", o.landmarks,
                  "Landmark CSV (0-based m1,m2 vertex indices, # comments): adds the landmark "
                  "signature rules");
  sub->callback([&which] { which = "consistency-eval"; });
  return sub;
}

void run_consistency_eval(const ConsistencyEvalOptions& o) {
  const Mesh m1 = read_mesh(o.m1), m2 = read_mesh(o.m2);
  const Mesh p1 = read_mesh(o.map_dir + "/m1_as_m2.obj"),
             p2 = read_mesh(o.map_dir + "/m2_as_m1.obj");
  if (p1.num_vertices() != m1.num_vertices() || p2.num_vertices() != m2.num_vertices())
    throw InputError("consistency-eval: the map folder's meshes do not match M1 / M2");
  GtLandmarkOptions g;
  g.m1 = o.m1;
  g.m2 = o.m2;
  g.gt = o.gt;
  g.gt_base = o.gt_base;
  const std::vector<Index> target_of = read_ground_truth(g, m1, m2);
  std::vector<std::pair<Index, Index>> fwd, bwd;
  for (std::size_t v = 0; v < target_of.size(); ++v)
    if (target_of[v] >= 0) {
      fwd.emplace_back(static_cast<Index>(v), target_of[v]);
      bwd.emplace_back(target_of[v], static_cast<Index>(v));
    }
  std::vector<std::pair<Index, Index>> lm12, lm21;
  if (!o.landmarks.empty()) {
    std::ifstream in(o.landmarks);
    if (!in) throw InputError(o.landmarks + ": cannot open the landmark file");
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      long long a = -1, b = -1;
      char comma = 0;
      if (!(row >> a >> comma >> b) || a < 0 || b < 0 || a >= m1.num_vertices() ||
          b >= m2.num_vertices())
        throw InputError(o.landmarks + ": expected 'm1,m2' vertex indices, got '" + line + "'");
      lm12.emplace_back(static_cast<Index>(a), static_cast<Index>(b));
      lm21.emplace_back(static_cast<Index>(b), static_cast<Index>(a));
    }
  }
  evaluate_side("M1 -> M2 (M1' vs M2'^-1)", m1, m2, p1.vertices(), p2.vertices(), fwd, lm12,
                o.tolerances);
  evaluate_side("M2 -> M1 (M2' vs M1'^-1)", m2, m1, p2.vertices(), p1.vertices(), bwd, lm21,
                o.tolerances);
}

}  // namespace lsmap::experiments
