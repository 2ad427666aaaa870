// JSON landmark files (DESIGN §5): {"format": "landmark-pairs", "version": 1, ...}.

#include <cstdint>
#include <istream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>

#include "detail.h"
#include "lsmap/core/error.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {

namespace {

using nlohmann::json;

constexpr const char* format_name = "landmark-pairs";
constexpr int format_version = 1;

// A JSON value as it appears in the file, shortened, for messages. Large
// containers are not dumped at all (the parse bounds their depth, not their size).
std::string shown(const json& value) {
  if (value.is_structured() && value.size() > 8) {
    return value.is_array() ? "an array of " + std::to_string(value.size()) + " values"
                            : "an object of " + std::to_string(value.size()) + " keys";
  }
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return text;
}

std::string type_name(const json& value) {
  if (value.is_number_float()) return "a number with a fraction";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_null()) return "null";
  if (value.is_array()) return "an array";
  return "an object";
}

// Reads the pairs of one file; `source` and the element of the current pair go into messages.
class Reader {
 public:
  Reader(const std::string& source, Index index_base) : source_(source), base_(index_base) {}

  [[noreturn]] void fail(const std::string& element, const std::string& message) const {
    throw_input_error(source_, element, message);
  }

  // An integer index >= the index base, returned 0-based.
  Index index(const json& value, const std::string& element, const std::string& key) const {
    if (!value.is_number_integer()) {
      fail(element,
           key + ": expected an integer index, found " + type_name(value) + " " + shown(value));
    }
    // "-0" parses as a signed zero integer; it is 0, not a negative index.
    if (value.is_number_unsigned() || value.get<std::int64_t>() == 0) {
      const auto v = value.is_number_unsigned() ? value.get<std::uint64_t>() : 0;
      if (v < static_cast<std::uint64_t>(base_)) {
        fail(element,
             key + ": index " + shown(value) + " is below the index base " + std::to_string(base_));
      }
      if (v - static_cast<std::uint64_t>(base_) >
          static_cast<std::uint64_t>(std::numeric_limits<Index>::max())) {
        fail(element, key + ": index " + shown(value) + " is too large");
      }
      return static_cast<Index>(v - static_cast<std::uint64_t>(base_));
    }
    fail(element, key + ": index " + shown(value) +
                      " is negative (expected >= " + std::to_string(base_) + ")");
  }

  Vec3 triple(const json& value, const std::string& element, const std::string& key) const {
    if (!value.is_array() || value.size() != 3) {
      fail(element, key + ": expected an array of 3 numbers, found " + shown(value));
    }
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
      if (!value[c].is_number()) {
        fail(element, key + ": expected an array of 3 numbers, found " + shown(value));
      }
      out[c] = value[c].get<double>();
    }
    return out;
  }

  RawPoint point(const json& pair, const std::string& element, const char* side) const {
    const std::string key = std::string("\"") + side + "\"";
    const auto it = pair.find(side);
    if (it == pair.end()) fail(element, "missing key " + key);
    const json& p = *it;
    if (!p.is_object()) {
      fail(element, key +
                        ": expected an object {\"vertex\": i}, {\"face\": f, \"w\": [a, b, c]}"
                        " or {\"position\": [x, y, z]}, found " +
                        shown(p));
    }
    const int given = static_cast<int>(p.contains("vertex")) +
                      static_cast<int>(p.contains("face")) +
                      static_cast<int>(p.contains("position"));
    if (given != 1) {
      fail(element, key +
                        ": expected exactly one of the keys \"vertex\", \"face\" or "
                        "\"position\", found " +
                        shown(p));
    }
    if (p.contains("vertex"))
      return RawPoint::at_vertex(index(p["vertex"], element, key + ".\"vertex\""));
    if (p.contains("face")) {
      const Index f = index(p["face"], element, key + ".\"face\"");
      if (!p.contains("w")) fail(element, key + ": missing key \"w\" (the face's 3 weights)");
      return RawPoint::on_face(f, triple(p["w"], element, key + ".\"w\""));
    }
    return RawPoint::at_position(triple(p["position"], element, key + ".\"position\""));
  }

 private:
  const std::string& source_;
  Index base_;
};

// Drops nlohmann's "[json.exception.parse_error.101] " prefix.
std::string parse_error_text(const char* what) {
  std::string text = what;
  const std::size_t bracket = text.find("] ");
  if (text.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
    text = text.substr(bracket + 2);
  }
  return text;
}

/// Thrown by the parse callback when the nesting gets too deep.
struct TooDeep {};

}  // namespace

RawLandmarks read_landmarks_json(std::istream& in, const std::string& source) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw_input_error(source, "", "read error");
  json doc;
  // nlohmann's parser is iterative, but building, copying and dumping the
  // document recurse once per level: stop before a level beyond the limit opens.
  const json::parser_callback_t depth_limit = [](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= max_json_depth) {
      throw TooDeep{};
    }
    return true;
  };
  try {
    doc = json::parse(text, depth_limit);
  } catch (const TooDeep&) {
    throw_input_error(source, "",
                      "arrays and objects nested deeper than " + std::to_string(max_json_depth) +
                          " levels; a landmark file needs 4");
  } catch (const json::parse_error& e) {
    throw_input_error(source, "", "invalid JSON: " + parse_error_text(e.what()));
  } catch (const json::exception& e) {  // e.g. out_of_range 406: a number beyond double
    throw_input_error(source, "", "invalid JSON: " + parse_error_text(e.what()));
  }
  if (!doc.is_object()) {
    throw_input_error(
        source, "",
        "expected a JSON object with \"format\": \"landmark-pairs\", found " + type_name(doc));
  }
  const auto format = doc.find("format");
  if (format == doc.end()) {
    throw_input_error(source, "", "missing key \"format\" (expected \"landmark-pairs\")");
  }
  if (!format->is_string() || format->get<std::string>() != format_name) {
    throw_input_error(source, "\"format\"", "expected \"landmark-pairs\", found " + shown(*format));
  }
  const auto version = doc.find("version");
  if (version == doc.end()) throw_input_error(source, "", "missing key \"version\" (expected 1)");
  if (!version->is_number_integer() || version->get<long long>() != format_version) {
    throw_input_error(source, "\"version\"",
                      "unsupported version " + shown(*version) + " (expected 1)");
  }
  Index base = 0;
  if (const auto b = doc.find("index_base"); b != doc.end()) {
    if (!b->is_number_integer() || (b->get<long long>() != 0 && b->get<long long>() != 1)) {
      throw_input_error(source, "\"index_base\"", "expected 0 or 1, found " + shown(*b));
    }
    base = static_cast<Index>(b->get<long long>());
  }
  const auto pairs = doc.find("pairs");
  if (pairs == doc.end()) throw_input_error(source, "", "missing key \"pairs\" (an array)");
  if (!pairs->is_array()) {
    throw_input_error(source, "\"pairs\"", "expected an array, found " + type_name(*pairs));
  }

  const Reader reader(source, base);
  RawLandmarks out;
  out.reserve(pairs->size());
  for (std::size_t i = 0; i < pairs->size(); ++i) {
    const json& pair = (*pairs)[i];
    const std::string element = "pair " + std::to_string(i);
    if (!pair.is_object()) {
      reader.fail(element, "expected an object {\"src\": ..., \"dst\": ...}, found " + shown(pair));
    }
    RawLandmark r;
    if (const auto name = pair.find("name"); name != pair.end()) {
      if (!name->is_string())
        reader.fail(element, "\"name\": expected a string, found " + shown(*name));
      r.name = name->get<std::string>();
    }
    r.src = reader.point(pair, element, "src");
    r.dst = reader.point(pair, element, "dst");
    r.element = r.name.empty() ? element : element + " (\"" + r.name + "\")";
    r.index_base = base;
    out.push_back(std::move(r));
  }
  return out;
}

void write_landmarks_json(std::ostream& out, const RawLandmarks& landmarks, Index index_base) {
  landmarks_detail::check_index_base(index_base, "write_landmarks_json");
  using ojson = nlohmann::ordered_json;
  auto side = [index_base](const RawPoint& p) {
    ojson o = ojson::object();
    switch (p.kind) {
      case RawPoint::Kind::vertex:
        o["vertex"] = static_cast<long long>(p.vertex) + index_base;
        break;
      case RawPoint::Kind::face:
        o["face"] = static_cast<long long>(p.face) + index_base;
        o["w"] = {p.weights[0], p.weights[1], p.weights[2]};
        break;
      case RawPoint::Kind::position:
        o["position"] = {p.position[0], p.position[1], p.position[2]};
        break;
    }
    return o;
  };
  // One pair per line: readable, and diffs stay small.
  out << "{\"format\": \"" << format_name << "\", \"version\": " << format_version
      << ", \"index_base\": " << index_base << ",\n \"pairs\": [";
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    const RawLandmark& r = landmarks[i];
    ojson pair = ojson::object();
    if (!r.name.empty()) pair["name"] = r.name;
    pair["src"] = side(r.src);
    pair["dst"] = side(r.dst);
    out << (i == 0 ? "\n  " : ",\n  ")
        << pair.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  out << (landmarks.empty() ? "]}\n" : "\n ]}\n");
}

}  // namespace lsmap
