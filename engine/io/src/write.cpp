// OBJ, OFF and PLY writers. Text formats use the shortest decimal that reads back to
// the same double; binary PLY stores doubles.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include "detail.h"
#include "lsmap/core/error.h"
#include "lsmap/io/atomic_file.h"

namespace lsmap {
namespace {

using io_detail::append_double;
using io_detail::append_int;
using io_detail::append_real;

/// Accumulates output and hands it to the stream in large chunks.
class Buffer {
 public:
  explicit Buffer(std::ostream& os) : os_(os) { text.reserve(kChunk + 4096); }
  ~Buffer() = default;
  void maybe_flush() {
    if (text.size() >= kChunk) flush();
  }
  void flush() {
    os_.write(text.data(), static_cast<std::streamsize>(text.size()));
    text.clear();
  }
  std::string text;

 private:
  static constexpr std::size_t kChunk = 1 << 20;
  std::ostream& os_;
};

void write_obj_stream(std::ostream& os, const Mesh& mesh, const ObjMaterials& materials) {
  Buffer out(os);
  const auto& attr = mesh.attributes();
  const bool colors = attr.colors.size() > 0;
  const bool normals = attr.normals.size() > 0;
  const bool corner_uvs = !mesh.corner_uvs().empty();
  const bool vertex_uvs = !corner_uvs && attr.uvs.size() > 0;
  out.text += "# lsmap OBJ\n";
  for (const std::string& library : materials.libraries) out.text += "mtllib " + library + "\n";
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    out.text += 'v';
    for (int a = 0; a < 3; ++a) {
      out.text += ' ';
      append_double(out.text, mesh.vertices()(i, a));
    }
    if (colors) {
      for (int a = 0; a < 3; ++a) {
        out.text += ' ';
        append_double(out.text, attr.colors(i, a));
      }
    }
    out.text += '\n';
    out.maybe_flush();
  }
  if (normals) {
    for (Index i = 0; i < mesh.num_vertices(); ++i) {
      out.text += "vn";
      for (int a = 0; a < 3; ++a) {
        out.text += ' ';
        append_double(out.text, attr.normals(i, a));
      }
      out.text += '\n';
      out.maybe_flush();
    }
  }
  const auto& uv = corner_uvs ? mesh.corner_uvs().uv : attr.uvs;
  if (corner_uvs || vertex_uvs) {
    for (Eigen::Index i = 0; i < uv.rows(); ++i) {
      out.text += "vt ";
      append_double(out.text, uv(i, 0));
      out.text += ' ';
      append_double(out.text, uv(i, 1));
      out.text += '\n';
      out.maybe_flush();
    }
  }
  std::size_t next_use = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    for (; next_use < materials.uses.size() && materials.uses[next_use].first <= f; ++next_use) {
      out.text += "usemtl " + materials.uses[next_use].second + "\n";
    }
    out.text += 'f';
    for (int c = 0; c < 3; ++c) {
      const Index v = mesh.faces()(f, c) + 1;
      out.text += ' ';
      append_int(out.text, v);
      if (corner_uvs || vertex_uvs) {
        out.text += '/';
        append_int(out.text, corner_uvs ? mesh.corner_uvs().faces(f, c) + 1 : v);
      }
      if (normals) {
        out.text += (corner_uvs || vertex_uvs) ? "/" : "//";
        append_int(out.text, v);
      }
    }
    out.text += '\n';
    out.maybe_flush();
  }
  for (; next_use < materials.uses.size(); ++next_use) {  // uses after the last face
    out.text += "usemtl " + materials.uses[next_use].second + "\n";
  }
  out.flush();
}

void write_off_stream(std::ostream& os, const Mesh& mesh) {
  Buffer out(os);
  const auto& attr = mesh.attributes();
  const bool colors = attr.colors.size() > 0;
  const bool normals = attr.normals.size() > 0;
  const bool uvs = attr.uvs.size() > 0;
  out.text += std::string(uvs ? "ST" : "") + (colors ? "C" : "") + (normals ? "N" : "") + "OFF\n";
  append_int(out.text, mesh.num_vertices());
  out.text += ' ';
  append_int(out.text, mesh.num_faces());
  out.text += " 0\n";
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (a) out.text += ' ';
      append_double(out.text, mesh.vertices()(i, a));
    }
    if (normals) {
      for (int a = 0; a < 3; ++a) {
        out.text += ' ';
        append_double(out.text, attr.normals(i, a));
      }
    }
    if (colors) {
      for (Eigen::Index a = 0; a < attr.colors.cols(); ++a) {
        out.text += ' ';
        append_real(out.text, attr.colors(i, a));  // a '.' marks 0-1 (not 0-255) values
      }
    }
    if (uvs) {
      for (int a = 0; a < 2; ++a) {
        out.text += ' ';
        append_double(out.text, attr.uvs(i, a));
      }
    }
    out.text += '\n';
    out.maybe_flush();
  }
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    out.text += '3';
    for (int c = 0; c < 3; ++c) {
      out.text += ' ';
      append_int(out.text, mesh.faces()(f, c));
    }
    out.text += '\n';
    out.maybe_flush();
  }
  out.flush();
}

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

template <class T>
void append_le(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!host_little_endian()) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

void write_ply_stream(std::ostream& os, const Mesh& mesh, const WriteOptions& options) {
  Buffer out(os);
  const auto& attr = mesh.attributes();
  const bool colors = attr.colors.size() > 0;
  const bool normals = attr.normals.size() > 0;
  const bool uvs = attr.uvs.size() > 0;
  const bool corner_uvs = !mesh.corner_uvs().empty();
  const bool binary = options.binary;
  const char* color_type = options.ply_color == WriteOptions::PlyColor::uchar8    ? "uchar"
                           : options.ply_color == WriteOptions::PlyColor::float32 ? "float"
                                                                                  : "double";
  std::string& h = out.text;
  h += "ply\nformat ";
  h += binary ? "binary_little_endian" : "ascii";
  h += " 1.0\ncomment lsmap\nelement vertex ";
  append_int(h, mesh.num_vertices());
  h += "\nproperty double x\nproperty double y\nproperty double z\n";
  if (normals) h += "property double nx\nproperty double ny\nproperty double nz\n";
  if (colors) {
    const char* names[] = {"red", "green", "blue", "alpha"};
    for (Eigen::Index a = 0; a < attr.colors.cols(); ++a) {
      h += std::string("property ") + color_type + " " + names[a] + "\n";
    }
  }
  if (uvs) h += "property double u\nproperty double v\n";
  for (const auto& [name, values] : options.ply_vertex_properties) {
    h += "property double " + name + "\n";
  }
  h += "element face ";
  append_int(h, mesh.num_faces());
  h += "\nproperty list uchar int vertex_indices\n";
  if (corner_uvs) h += "property list uchar double texcoord\n";
  h += "end_header\n";

  auto scalar = [&](double x) {
    if (binary) {
      append_le(out.text, x);
    } else {
      out.text += ' ';
      append_double(out.text, x);
    }
  };
  auto color = [&](double c) {
    if (options.ply_color == WriteOptions::PlyColor::uchar8) {
      const double scaled = std::round(std::clamp(c, 0.0, 1.0) * 255.0);
      const auto byte = static_cast<std::uint8_t>(scaled);
      if (binary) {
        out.text += static_cast<char>(byte);
      } else {
        out.text += ' ';
        append_int(out.text, byte);
      }
    } else if (options.ply_color == WriteOptions::PlyColor::float32) {
      const float f = static_cast<float>(c);
      if (binary) {
        append_le(out.text, f);
      } else {
        char buffer[32];
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, f);
        out.text += ' ';
        out.text.append(buffer, r.ptr);
      }
    } else {
      scalar(c);
    }
  };
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    for (int a = 0; a < 3; ++a) scalar(mesh.vertices()(i, a));
    if (normals) {
      for (int a = 0; a < 3; ++a) scalar(attr.normals(i, a));
    }
    if (colors) {
      for (Eigen::Index a = 0; a < attr.colors.cols(); ++a) color(attr.colors(i, a));
    }
    if (uvs) {
      for (int a = 0; a < 2; ++a) scalar(attr.uvs(i, a));
    }
    for (const auto& property : options.ply_vertex_properties) scalar(property.second[i]);
    if (!binary) out.text += '\n';
    out.maybe_flush();
  }
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    if (binary) {
      out.text += static_cast<char>(3);
      for (int c = 0; c < 3; ++c) append_le<std::int32_t>(out.text, mesh.faces()(f, c));
    } else {
      out.text += '3';
      for (int c = 0; c < 3; ++c) {
        out.text += ' ';
        append_int(out.text, mesh.faces()(f, c));
      }
    }
    if (corner_uvs) {
      if (binary) {
        out.text += static_cast<char>(6);
      } else {
        out.text += " 6";
      }
      for (int c = 0; c < 3; ++c) {
        const Index t = mesh.corner_uvs().faces(f, c);
        scalar(mesh.corner_uvs().uv(t, 0));
        scalar(mesh.corner_uvs().uv(t, 1));
      }
    }
    if (!binary) out.text += '\n';
    out.maybe_flush();
  }
  out.flush();
}

}  // namespace

void write_obj(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  write_file_atomically(
      path, [&](std::ostream& os) { write_obj_stream(os, mesh, options.obj_materials); });
}

void write_off(const std::string& path, const Mesh& mesh, const WriteOptions&) {
  write_file_atomically(path, [&](std::ostream& os) { write_off_stream(os, mesh); });
}

void write_ply(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  std::vector<std::string> names;
  for (const auto& [name, values] : options.ply_vertex_properties) {
    if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos) {
      throw UsageError("PLY vertex property name '" + name + "': expected a name without blanks");
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw UsageError("PLY vertex property '" + name + "' given twice");
    }
    names.push_back(name);
    if (values.size() != mesh.num_vertices()) {
      throw UsageError("PLY vertex property '" + name + "' has " + std::to_string(values.size()) +
                       " values; expected one per vertex (" + std::to_string(mesh.num_vertices()) +
                       ")");
    }
  }
  write_file_atomically(path, [&](std::ostream& os) { write_ply_stream(os, mesh, options); });
}

}  // namespace lsmap
