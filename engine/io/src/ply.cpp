// PLY reader: ascii, binary_little_endian and binary_big_endian, any scalar type.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "detail.h"

namespace lsmap {
namespace {

using io_detail::line_label;

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };
enum class Format { ascii, binary_le, binary_be };

bool parse_type(std::string_view name, Type& t) {
  if (name == "char" || name == "int8")
    t = Type::i8;
  else if (name == "uchar" || name == "uint8")
    t = Type::u8;
  else if (name == "short" || name == "int16")
    t = Type::i16;
  else if (name == "ushort" || name == "uint16")
    t = Type::u16;
  else if (name == "int" || name == "int32")
    t = Type::i32;
  else if (name == "uint" || name == "uint32")
    t = Type::u32;
  else if (name == "float" || name == "float32")
    t = Type::f32;
  else if (name == "double" || name == "float64")
    t = Type::f64;
  else
    return false;
  return true;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 8;
}

const char* type_name(Type t) {
  static const char* names[] = {"char", "uchar", "short", "ushort",
                                "int",  "uint",  "float", "double"};
  return names[static_cast<int>(t)];
}

bool is_integral(Type t) { return t != Type::f32 && t != Type::f64; }

/// Divisor that maps an integer colour type onto [0, 1].
double color_scale(Type t) {
  if (t == Type::i16 || t == Type::u16) return 65535.0;
  return is_integral(t) ? 255.0 : 1.0;
}

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::u8;
  Type type = Type::f32;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;
};

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Sequential reader of the body, ascii tokens or binary scalars.
class Body {
 public:
  Body(const std::string& data, std::size_t offset, Format format, const std::string& path,
       std::size_t line)
      : data_(data),
        pos_(offset),
        format_(format),
        path_(path),
        line_(line),
        swap_(format != Format::ascii && ((format == Format::binary_le) != host_little_endian())) {}

  /// Reads one scalar of type `t`; the context names element, index and property on error.
  double read(Type t, const Element& e, std::int64_t index, const std::string& property) {
    if (format_ == Format::ascii) return read_ascii(e, index, property, t);
    const std::size_t n = size_of(t);
    if (data_.size() - pos_ < n) fail(e, index, property, t, "unexpected end of file");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, n);
    pos_ += n;
    if (swap_) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(bytes[i], bytes[n - 1 - i]);
    }
    switch (t) {
      case Type::i8:
        return static_cast<double>(static_cast<std::int8_t>(bytes[0]));
      case Type::u8:
        return static_cast<double>(bytes[0]);
      case Type::i16:
        return load<std::int16_t>(bytes);
      case Type::u16:
        return load<std::uint16_t>(bytes);
      case Type::i32:
        return load<std::int32_t>(bytes);
      case Type::u32:
        return load<std::uint32_t>(bytes);
      case Type::f32:
        return load<float>(bytes);
      case Type::f64:
        return load<double>(bytes);
    }
    return 0;
  }

  /// Reads a list count and checks that that many items of `item` can still be in the file.
  std::size_t read_count(const Property& p, const Element& e, std::int64_t index) {
    const double c = read(p.count_type, e, index, p.name);
    if (!(c >= 0) || c != std::floor(c)) {
      throw_input_error(
          path_, where(e, index),
          "list '" + p.name + "' has length " + number(c) + "; expected a non-negative integer");
    }
    const std::size_t per_item = format_ == Format::ascii ? 2 : size_of(p.type);
    if (c > static_cast<double>(remaining() / per_item + 1)) {
      throw_input_error(path_, where(e, index),
                        "unexpected end of file: list '" + p.name + "' has length " + number(c) +
                            " but only " + std::to_string(remaining()) + " bytes remain");
    }
    return static_cast<std::size_t>(c);
  }

  std::size_t remaining() const { return data_.size() - pos_; }

  /// Ascii: the line number of the next byte that is not whitespace, 0 if there is none.
  std::size_t next_data_line() const {
    std::size_t line = line_;
    for (std::size_t i = pos_; i < data_.size(); ++i) {
      const char c = data_[i];
      if (c == '\n') {
        ++line;
      } else if (!(c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f')) {
        return line;
      }
    }
    return 0;
  }
  std::size_t position() const { return pos_; }

  [[noreturn]] void fail(const Element& e, std::int64_t index, const std::string& property, Type t,
                         const std::string& what) const {
    throw_input_error(path_, where(e, index),
                      what + "; expected property '" + property + "' (" + type_name(t) + ") of " +
                          e.name + " " + std::to_string(index) + " of the " +
                          std::to_string(e.count) + " the header declares");
  }

  std::string where(const Element& e, std::int64_t index) const {
    std::string w = e.name + " " + std::to_string(index);
    if (format_ == Format::ascii) w = line_label(line_) + ": " + w;
    return w;
  }

 private:
  template <class T>
  static double load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }

  static std::string number(double c) {
    std::string s;
    io_detail::append_double(s, c);
    return s;
  }

  double read_ascii(const Element& e, std::int64_t index, const std::string& property, Type t) {
    const std::size_t n = data_.size();
    while (pos_ < n) {
      const char c = data_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (!(c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f')) {
        break;
      }
      ++pos_;
    }
    if (pos_ >= n) fail(e, index, property, t, "unexpected end of file");
    std::size_t end = pos_;
    while (end < n && !(data_[end] == ' ' || data_[end] == '\t' || data_[end] == '\r' ||
                        data_[end] == '\n' || data_[end] == '\v' || data_[end] == '\f')) {
      ++end;
    }
    const std::string_view token(data_.data() + pos_, end - pos_);
    double value = 0;
    if (!io_detail::parse_double(token, value)) {
      if (io_detail::overflows_double(token)) {
        fail(e, index, property, t, io_detail::out_of_range_message(token));
      }
      std::string shown(token.substr(0, 40));
      for (std::size_t k = shown.find('\0'); k != std::string::npos; k = shown.find('\0', k)) {
        shown.replace(k, 1, "\\0");  // a NUL would end the message
      }
      fail(e, index, property, t, "'" + shown + "' is not a number");
    }
    pos_ = end;
    return value;
  }

  const std::string& data_;
  std::size_t pos_;
  Format format_;
  const std::string& path_;
  std::size_t line_;
  bool swap_;
};

/// Position of each vertex property the reader keeps (-1 = absent).
struct VertexLayout {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, r = -1, g = -1, b = -1, a = -1, u = -1,
      v = -1;
};

int find(const Element& e, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      if (!e.properties[i].list && e.properties[i].name == name) return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace

Mesh read_ply(const std::string& path, MeshReadInfo* info_out) {
  const std::string data = io_detail::read_whole_file(path);
  MeshReadInfo info;

  // Header.
  io_detail::LineReader lines(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  if (!lines.next(line) || line != "ply") {
    throw_input_error(path, line_label(1), "not a PLY file; expected 'ply' as the first line");
  }
  Format format = Format::ascii;
  bool have_format = false, have_end = false;
  std::vector<Element> elements;
  while (lines.next(line)) {
    const std::size_t ln = lines.line_number();
    io_detail::split_tokens(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "end_header") {
      have_end = true;
      break;
    }
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tokens.size() < 2)
        throw_input_error(path, line_label(ln), "expected 'format <type> 1.0'");
      if (tokens[1] == "ascii")
        format = Format::ascii;
      else if (tokens[1] == "binary_little_endian")
        format = Format::binary_le;
      else if (tokens[1] == "binary_big_endian")
        format = Format::binary_be;
      else {
        throw_input_error(path, line_label(ln),
                          "unknown format '" + std::string(tokens[1]) +
                              "'; expected ascii, binary_little_endian or binary_big_endian");
      }
      have_format = true;
    } else if (key == "element") {
      std::int64_t count = 0;
      if (tokens.size() < 3 || !io_detail::parse_int(tokens[2], count) || count < 0) {
        throw_input_error(path, line_label(ln),
                          "expected 'element <name> <count>' with a non-negative count");
      }
      elements.push_back({std::string(tokens[1]), count, {}, ln});
    } else if (key == "property") {
      if (elements.empty()) {
        throw_input_error(path, line_label(ln), "property before any element; expected 'element'");
      }
      Property p;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() < 5 || !parse_type(tokens[2], p.count_type) ||
            !parse_type(tokens[3], p.type) || !is_integral(p.count_type)) {
          throw_input_error(path, line_label(ln),
                            "expected 'property list <integer type> <type> <name>'");
        }
        p.list = true;
        p.name = std::string(tokens[4]);
      } else {
        if (tokens.size() < 3 || !parse_type(tokens[1], p.type)) {
          throw_input_error(path, line_label(ln),
                            "expected 'property <type> <name>' with type char, uchar, short, "
                            "ushort, int, uint, float, double (or int8 ... float64)");
        }
        p.name = std::string(tokens[2]);
      }
      elements.back().properties.push_back(p);
    } else {
      throw_input_error(path, line_label(ln),
                        "unknown header keyword '" + std::string(key) +
                            "'; expected format, element, property, comment or end_header");
    }
  }
  if (!have_end)
    throw_input_error(path, "header", "no 'end_header'; expected a complete PLY header");
  if (!have_format) throw_input_error(path, "header", "no 'format' line");
  info.format = format == Format::ascii       ? "ply-ascii"
                : format == Format::binary_le ? "ply-binary-le"
                                              : "ply-binary-be";

  const Element* vertex_element = nullptr;
  const Element* face_element = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !vertex_element) vertex_element = &e;
    if (e.name == "face" && !face_element) face_element = &e;
  }
  if (!vertex_element) throw_input_error(path, "header", "no 'element vertex'; expected vertices");
  VertexLayout vl;
  const Element& ve = *vertex_element;
  vl.x = find(ve, {"x"});
  vl.y = find(ve, {"y"});
  vl.z = find(ve, {"z"});
  if (vl.x < 0 || vl.y < 0 || vl.z < 0) {
    throw_input_error(path, line_label(ve.line),
                      "element vertex lacks scalar properties x, y, z; expected positions");
  }
  vl.nx = find(ve, {"nx"});
  vl.ny = find(ve, {"ny"});
  vl.nz = find(ve, {"nz"});
  const bool has_normals = vl.nx >= 0 && vl.ny >= 0 && vl.nz >= 0;
  vl.r = find(ve, {"red", "r", "diffuse_red"});
  vl.g = find(ve, {"green", "g", "diffuse_green"});
  vl.b = find(ve, {"blue", "b", "diffuse_blue"});
  vl.a = find(ve, {"alpha", "a", "diffuse_alpha"});
  const bool has_colors = vl.r >= 0 && vl.g >= 0 && vl.b >= 0;
  for (const auto& pair : {std::pair<const char*, const char*>{"u", "v"},
                           {"s", "t"},
                           {"texture_u", "texture_v"},
                           {"texture_s", "texture_t"}}) {
    if (vl.u < 0) {
      const int u = find(ve, {pair.first}), v = find(ve, {pair.second});
      if (u >= 0 && v >= 0) {
        vl.u = u;
        vl.v = v;
      }
    }
  }
  const bool has_uvs = vl.u >= 0;
  int face_indices = -1, face_texcoord = -1;
  if (face_element) {
    for (std::size_t i = 0; i < face_element->properties.size(); ++i) {
      const Property& p = face_element->properties[i];
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index") && face_indices < 0) {
        face_indices = static_cast<int>(i);
      } else if (p.list && p.name == "texcoord" && face_texcoord < 0) {
        face_texcoord = static_cast<int>(i);
      }
    }
    if (face_indices < 0 && face_element->count > 0) {
      throw_input_error(path, line_label(face_element->line),
                        "element face has no list 'vertex_indices' or 'vertex_index'");
    }
  }
  if (ve.count > INT32_MAX || (face_element && face_element->count > INT32_MAX)) {
    throw_input_error(path, "header", "element counts exceed 32-bit indices");
  }

  // Never allocate for more records than the file can hold: reserve at most what fits
  // (a binary property takes at least its size, an ascii one at least 2 bytes) and let
  // the reader fail at the first missing record.
  const std::size_t body_offset = lines.offset();
  const std::size_t body_size = data.size() - body_offset;
  auto capacity = [&](const Element& e) {
    std::size_t min_bytes = 0;
    for (const Property& p : e.properties) {
      min_bytes += format == Format::ascii ? 2 : size_of(p.list ? p.count_type : p.type);
    }
    const std::uint64_t fits = min_bytes > 0 ? body_size / min_bytes + 1 : 0;
    return static_cast<std::size_t>(
        std::min<std::uint64_t>(fits, static_cast<std::uint64_t>(e.count)));
  };
  const std::int64_t nv = ve.count;
  std::vector<double> positions, normals, colors, uvs;
  positions.reserve(3 * capacity(ve));
  std::vector<Index> triangles;
  if (face_element) triangles.reserve(3 * capacity(*face_element));
  std::vector<double> corner_uv;
  std::vector<Index> corner_faces;
  bool corner_uvs_ok = face_texcoord >= 0;
  Index corner_count = 0;
  std::set<std::string> ignored;
  std::vector<double> values;
  std::vector<Index> polygon;
  std::vector<double> polygon_uv;

  Body body(data, body_offset, format, path, lines.line_number() + 1);
  for (const Element& e : elements) {
    const bool is_vertex = &e == vertex_element, is_face = &e == face_element;
    if (!is_vertex && !is_face) {
      ignored.insert("element '" + e.name + "'");
    }
    for (const Property& p : e.properties) {
      const int i = static_cast<int>(&p - e.properties.data());
      const bool used =
          (is_vertex && (i == vl.x || i == vl.y || i == vl.z ||
                         (has_normals && (i == vl.nx || i == vl.ny || i == vl.nz)) ||
                         (has_colors && (i == vl.r || i == vl.g || i == vl.b || i == vl.a)) ||
                         (has_uvs && (i == vl.u || i == vl.v)))) ||
          (is_face && (i == face_indices || i == face_texcoord));
      if (!used && (is_vertex || is_face)) ignored.insert(e.name + " property '" + p.name + "'");
    }
    if (e.properties.empty()) continue;
    values.assign(e.properties.size(), 0.0);
    for (std::int64_t r = 0; r < e.count; ++r) {
      polygon.clear();
      polygon_uv.clear();
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (!p.list) {
          values[i] = body.read(p.type, e, r, p.name);
          continue;
        }
        const std::size_t n = body.read_count(p, e, r);
        const bool indices = is_face && static_cast<int>(i) == face_indices;
        const bool texcoord = is_face && static_cast<int>(i) == face_texcoord;
        for (std::size_t k = 0; k < n; ++k) {
          const double x = body.read(p.type, e, r, p.name);
          if (indices) {
            if (x != std::floor(x) || x < 0 || x >= static_cast<double>(nv)) {
              std::string text;
              io_detail::append_double(text, x);
              throw_input_error(
                  path, body.where(e, r),
                  "vertex index " + text + " out of range; expected 0.." + std::to_string(nv - 1));
            }
            polygon.push_back(static_cast<Index>(x));
          } else if (texcoord) {
            if (!std::isfinite(x)) {
              throw_input_error(path, body.where(e, r),
                                "texture coordinate in '" + p.name +
                                    "' is not finite (NaN or inf); expected a finite number");
            }
            polygon_uv.push_back(x);
          }
        }
      }
      if (is_vertex) {
        const double xyz[3] = {values[static_cast<std::size_t>(vl.x)],
                               values[static_cast<std::size_t>(vl.y)],
                               values[static_cast<std::size_t>(vl.z)]};
        for (const double c : xyz) {
          if (!std::isfinite(c)) {
            throw_input_error(path, body.where(e, r),
                              "coordinates are not finite (NaN or inf); expected finite numbers");
          }
          positions.push_back(c);
        }
        // Every attribute the mesh keeps must be finite, like the coordinates.
        const auto finite = [&](int k, const char* what) {
          const double x = values[static_cast<std::size_t>(k)];
          if (!std::isfinite(x)) {
            throw_input_error(path, body.where(e, r),
                              std::string(what) + " '" +
                                  e.properties[static_cast<std::size_t>(k)].name +
                                  "' is not finite (NaN or inf); expected a finite number");
          }
          return x;
        };
        if (has_normals) {
          for (const int k : {vl.nx, vl.ny, vl.nz})
            normals.push_back(finite(k, "normal component"));
        }
        if (has_colors) {
          for (const int k : {vl.r, vl.g, vl.b, vl.a}) {
            if (k < 0) continue;
            colors.push_back(finite(k, "colour component") /
                             color_scale(e.properties[static_cast<std::size_t>(k)].type));
          }
        }
        if (has_uvs) {
          uvs.push_back(finite(vl.u, "texture coordinate"));
          uvs.push_back(finite(vl.v, "texture coordinate"));
        }
      } else if (is_face) {
        if (polygon.size() < 3) {
          throw_input_error(
              path, body.where(e, r),
              "has " + std::to_string(polygon.size()) + " vertices; expected at least 3");
        }
        io_detail::fan_triangulate(polygon.data(), polygon.size(), triangles, info);
        if (corner_uvs_ok && polygon_uv.size() == 2 * polygon.size()) {
          std::vector<Index> ids(polygon.size());
          for (std::size_t k = 0; k < polygon.size(); ++k) ids[k] = corner_count++;
          corner_uv.insert(corner_uv.end(), polygon_uv.begin(), polygon_uv.end());
          MeshReadInfo scratch;
          io_detail::fan_triangulate(ids.data(), ids.size(), corner_faces, scratch);
        } else if (corner_uvs_ok) {
          corner_uvs_ok = false;
          info.notes.push_back("face texcoord ignored: face " + std::to_string(r) + " has " +
                               std::to_string(polygon_uv.size()) + " values for " +
                               std::to_string(polygon.size()) + " corners");
        }
      }
    }
  }
  // Ascii records beyond the header's counts are an error (they would be dropped
  // silently); trailing bytes of a binary body are a note (writers pad with '\n').
  if (format == Format::ascii) {
    if (const std::size_t line = body.next_data_line(); line > 0) {
      std::string counts;
      for (const Element& e : elements) {
        counts += (counts.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
      }
      throw_input_error(path, line_label(line),
                        "data after the last element (the header declares " + counts +
                            "); expected the end of the file");
    }
  }
  if (body.remaining() > 0 && format != Format::ascii) {
    info.notes.push_back(std::to_string(body.remaining()) +
                         " bytes after the last element ignored");
  }
  for (const std::string& what : ignored) info.notes.push_back("ignored " + what);
  info.file_faces = face_element ? static_cast<Index>(face_element->count) : 0;

  VertexAttributes attributes;
  if (has_normals) attributes.normals = io_detail::to_points(normals);
  if (has_colors && nv > 0) {
    attributes.colors =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            colors.data(), nv, vl.a >= 0 ? 4 : 3);
  }
  if (has_uvs && nv > 0) {
    attributes.uvs = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
        uvs.data(), nv, 2);
  }
  CornerUVs corner_uvs;
  if (corner_uvs_ok && corner_count > 0) {
    corner_uvs.uv = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
        corner_uv.data(), corner_count, 2);
    corner_uvs.faces = io_detail::to_triangles(corner_faces);
  }
  return io_detail::finish_mesh(io_detail::to_points(positions), io_detail::to_triangles(triangles),
                                std::move(attributes), std::move(corner_uvs), path, info, info_out);
}

}  // namespace lsmap
