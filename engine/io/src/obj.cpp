// Wavefront OBJ reader. The file is parsed here rather than with tinyobjloader:
// tinyobjloader's number parser is not correctly rounded (about 60% of shortest
// round-trip doubles come back changed), it reports no line for bad indices and it
// drops faces with fewer than three vertices silently.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "detail.h"

namespace lsmap {
namespace {

using io_detail::line_label;

struct Corner {
  std::int64_t v, t, n;  // zero-based, -1 = absent
};

struct Polygon {
  std::size_t first_corner, size, line;
};

/// Resolves an OBJ index (1-based, or negative = relative to `count` so far).
std::int64_t resolve(std::string_view token, std::int64_t count, const std::string& path,
                     std::size_t line, const char* what) {
  std::int64_t value = 0;
  if (!io_detail::parse_int(token, value)) {
    throw_input_error(path, line_label(line),
                      std::string("'") + std::string(token) + "' is not a " + what +
                          " index; expected an integer");
  }
  if (value == 0) {
    throw_input_error(path, line_label(line),
                      std::string(what) + " index 0 is invalid; expected 1-based indices");
  }
  const std::int64_t resolved = value > 0 ? value - 1 : count + value;
  if (resolved < 0) {
    throw_input_error(path, line_label(line),
                      std::string("relative ") + what + " index " + std::to_string(value) +
                          " points before the first " + what + " (only " + std::to_string(count) +
                          " defined so far)");
  }
  return resolved;
}

void parse_reals(const std::vector<std::string_view>& tokens, std::size_t first, std::size_t count,
                 std::vector<double>& out, const std::string& path, std::size_t line,
                 const char* what) {
  for (std::size_t k = first; k < first + count; ++k) {
    double x = 0;
    if (!io_detail::parse_double(tokens[k], x)) {
      if (io_detail::overflows_double(tokens[k])) {
        throw_input_error(path, line_label(line),
                          std::string(what) + " value " +
                              io_detail::out_of_range_message(tokens[k]) +
                              "; expected a finite number");
      }
      throw_input_error(path, line_label(line),
                        std::string("'") + std::string(tokens[k]) + "' in " + what +
                            " is not a number; expected a decimal number");
    }
    if (!std::isfinite(x)) {
      throw_input_error(path, line_label(line),
                        std::string(what) + " value '" + std::string(tokens[k]) +
                            "' is not finite; expected a finite number");
    }
    out.push_back(x);
  }
}

}  // namespace

Mesh read_obj(const std::string& path, MeshReadInfo* info_out) {
  const std::string data = io_detail::read_whole_file(path);
  io_detail::reject_nul(data, path, "OBJ");
  MeshReadInfo info;
  info.format = "obj";

  std::vector<double> positions, colors, normals, texcoords;
  std::vector<Corner> corners;
  std::vector<Polygon> polygons;
  std::size_t colored = 0, ignored_elements = 0;
  std::vector<std::size_t> material_polygons;  // per usemtl: the polygons before it
  std::int64_t nv = 0, nn = 0, nt = 0;

  io_detail::LineReader lines(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (lines.next(line)) {
    const std::size_t ln = lines.line_number();
    io_detail::split_tokens(line, tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      if (tokens.size() < 4) {
        throw_input_error(
            path, line_label(ln),
            "vertex has " + std::to_string(tokens.size() - 1) + " coordinates; expected 'v x y z'");
      }
      parse_reals(tokens, 1, 3, positions, path, ln, "vertex coordinate");
      if (tokens.size() >= 7) {
        parse_reals(tokens, 4, 3, colors, path, ln, "vertex colour");
        ++colored;
      }
      ++nv;
    } else if (key == "vn") {
      if (tokens.size() < 4) {
        throw_input_error(path, line_label(ln), "normal needs 3 components; expected 'vn x y z'");
      }
      parse_reals(tokens, 1, 3, normals, path, ln, "normal");
      ++nn;
    } else if (key == "vt") {
      if (tokens.size() < 2) {
        throw_input_error(path, line_label(ln), "texture coordinate needs 'vt u [v [w]]'");
      }
      parse_reals(tokens, 1, 1, texcoords, path, ln, "texture coordinate");
      if (tokens.size() >= 3) {
        parse_reals(tokens, 2, 1, texcoords, path, ln, "texture coordinate");
      } else {
        texcoords.push_back(0.0);
      }
      ++nt;
    } else if (key == "f") {
      const std::size_t n = tokens.size() - 1;
      if (n < 3) {
        throw_input_error(path, line_label(ln),
                          "face " + std::to_string(polygons.size()) + " has " + std::to_string(n) +
                              " vertices; expected at least 3");
      }
      polygons.push_back({corners.size(), n, ln});
      for (std::size_t k = 1; k <= n; ++k) {
        const std::string_view token = tokens[k];
        Corner c{-1, -1, -1};
        const std::size_t s1 = token.find('/');
        c.v = resolve(token.substr(0, s1), nv, path, ln, "vertex");
        if (s1 != std::string_view::npos) {
          const std::string_view rest = token.substr(s1 + 1);
          const std::size_t s2 = rest.find('/');
          const std::string_view vt = rest.substr(0, s2);
          if (!vt.empty()) c.t = resolve(vt, nt, path, ln, "texture coordinate");
          if (s2 != std::string_view::npos) {
            const std::string_view vn = rest.substr(s2 + 1);
            if (!vn.empty()) c.n = resolve(vn, nn, path, ln, "normal");
          }
        }
        corners.push_back(c);
      }
    } else if (key == "l" || key == "p") {
      ++ignored_elements;
    } else if (key == "mtllib") {
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        info.obj_materials.libraries.emplace_back(tokens[k]);
      }
    } else if (key == "usemtl" && tokens.size() >= 2) {
      // The name is the rest of the line (it may hold blanks); the polygon
      // index becomes a triangle index after the fan triangulation below.
      const auto at = static_cast<std::size_t>(tokens[1].data() - line.data());
      std::string_view name = line.substr(at);
      while (!name.empty() && (name.back() == ' ' || name.back() == '\t' || name.back() == '\r')) {
        name.remove_suffix(1);
      }
      material_polygons.push_back(polygons.size());
      info.obj_materials.uses.emplace_back(0, std::string(name));
    }
  }

  // Indices may refer forward; check them against the final counts.
  const std::int64_t counts[3] = {nv, nt, nn};
  const char* names[3] = {"vertex", "texture coordinate", "normal"};
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const Polygon& p = polygons[f];
    for (std::size_t k = 0; k < p.size; ++k) {
      const Corner& c = corners[p.first_corner + k];
      const std::int64_t idx[3] = {c.v, c.t, c.n};
      for (int a = 0; a < 3; ++a) {
        if (idx[a] >= counts[a]) {
          throw_input_error(path, line_label(p.line),
                            "face " + std::to_string(f) + ": " + names[a] + " index " +
                                std::to_string(idx[a] + 1) + " out of range; expected 1.." +
                                std::to_string(counts[a]) + " (or a negative relative index)");
        }
      }
    }
  }
  if (nv > INT32_MAX) throw_input_error(path, "", "too many vertices for 32-bit indices");

  // Fan-triangulate, carrying texture and normal indices along.
  std::vector<Index> tri_v, tri_t, tri_n;
  info.file_faces = static_cast<Index>(polygons.size());
  std::vector<Index> pv, pt, pn;
  bool all_t = true, any_t = false, all_n = true, any_n = false;
  MeshReadInfo scratch;
  std::size_t next_use = 0;
  for (std::size_t pi = 0; pi < polygons.size() || next_use < material_polygons.size(); ++pi) {
    while (next_use < material_polygons.size() && material_polygons[next_use] <= pi) {
      info.obj_materials.uses[next_use++].first = static_cast<Index>(tri_v.size() / 3);
    }
    if (pi >= polygons.size()) break;
    const Polygon& p = polygons[pi];
    pv.clear();
    pt.clear();
    pn.clear();
    for (std::size_t k = 0; k < p.size; ++k) {
      const Corner& c = corners[p.first_corner + k];
      pv.push_back(static_cast<Index>(c.v));
      pt.push_back(static_cast<Index>(c.t));
      pn.push_back(static_cast<Index>(c.n));
      if (c.t >= 0)
        any_t = true;
      else
        all_t = false;
      if (c.n >= 0)
        any_n = true;
      else
        all_n = false;
    }
    io_detail::fan_triangulate(pv.data(), p.size, tri_v, info);
    io_detail::fan_triangulate(pt.data(), p.size, tri_t, scratch);
    io_detail::fan_triangulate(pn.data(), p.size, tri_n, scratch);
  }

  Points vertices = io_detail::to_points(positions);
  Triangles faces = io_detail::to_triangles(tri_v);
  VertexAttributes attributes;
  CornerUVs corner_uvs;

  if (colored == static_cast<std::size_t>(nv) && nv > 0) {
    attributes.colors = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        colors.data(), nv, 3);
    if (attributes.colors.maxCoeff() > 1.0) {
      attributes.colors /= 255.0;
      info.notes.push_back("vertex colours above 1 were read as 0-255 and scaled to [0, 1]");
    }
  } else if (colored > 0) {
    info.notes.push_back("vertex colours ignored: only " + std::to_string(colored) + " of " +
                         std::to_string(nv) + " vertices have them");
  }

  if (any_t && all_t) {
    corner_uvs.uv = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
        texcoords.data(), nt, 2);
    corner_uvs.faces = io_detail::to_triangles(tri_t);
  } else if (any_t) {
    info.notes.push_back("texture coordinates ignored: some face corners have none");
  }

  if (any_n && all_n) {
    Points per_vertex = Points::Zero(nv, 3);
    std::vector<Index> source(static_cast<std::size_t>(nv), -1);
    bool consistent = true;
    Index conflict = -1;
    for (std::size_t k = 0; k < tri_v.size() && consistent; ++k) {
      const Index v = tri_v[k], n = tri_n[k];
      Index& s = source[static_cast<std::size_t>(v)];
      if (s < 0) {
        s = n;
        for (int a = 0; a < 3; ++a) per_vertex(v, a) = normals[3 * static_cast<std::size_t>(n) + a];
      } else if (s != n) {
        for (int a = 0; a < 3; ++a) {
          if (normals[3 * static_cast<std::size_t>(n) + a] !=
              normals[3 * static_cast<std::size_t>(s) + a]) {
            consistent = false;
            conflict = v;
          }
        }
      }
    }
    if (consistent) {
      attributes.normals = std::move(per_vertex);
      std::size_t missing = 0;
      for (const Index s : source) missing += s < 0 ? 1 : 0;
      if (missing > 0) {
        info.notes.push_back("normals of " + std::to_string(missing) +
                             " unreferenced vertices set to zero");
      }
    } else {
      info.notes.push_back("normals ignored: vertex " + std::to_string(conflict) +
                           " has different normals on different corners (per-corner normals "
                           "are not kept)");
    }
  } else if (any_n) {
    info.notes.push_back("normals ignored: some face corners have none");
  }
  if (ignored_elements > 0) {
    info.notes.push_back(std::to_string(ignored_elements) + " line/point elements ignored");
  }

  return io_detail::finish_mesh(std::move(vertices), std::move(faces), std::move(attributes),
                                std::move(corner_uvs), path, info, info_out);
}

}  // namespace lsmap
