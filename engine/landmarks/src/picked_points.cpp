// MeshLab picked points (.pp): a small purpose-written reader for this one XML
// vocabulary (elements, attributes, comments, DOCTYPE, processing instructions,
// the five predefined entities and character references), and a writer.

#include <charconv>
#include <cmath>
#include <cstring>
#include <istream>
#include <iterator>
#include <map>
#include <ostream>
#include <utility>

#include "detail.h"
#include "lsmap/core/error.h"
#include "lsmap/landmarks/landmark_file.h"

namespace lsmap {

using landmarks_detail::quote;
using landmarks_detail::trim;

namespace {

struct Element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  Index line = 0;
  bool self_closing = false;

  const std::string* find(const std::string& key) const {
    for (const auto& a : attributes) {
      if (a.first == key) return &a.second;
    }
    return nullptr;
  }
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool is_name_char(char c) {
  return !is_space(c) && c != '/' && c != '>' && c != '=' && c != '<' && c != '"' && c != '\'';
}

// Appends code point cp as UTF-8.
void append_utf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

class Scanner {
 public:
  Scanner(std::string text, const std::string& source) : text_(std::move(text)), source_(source) {}

  [[noreturn]] void fail(Index line, const std::string& message) const {
    throw_input_error(source_, "line " + std::to_string(line), message);
  }

  // Parses the whole document and calls on_element(element, depth) for every
  // start (or self-closing) tag; depth 0 is the root.
  template <class F>
  void run(F&& on_element) {
    std::vector<Element> open;
    bool had_root = false;
    while (true) {
      const std::size_t lt = text_.find('<', pos_);
      advance_to(lt == std::string::npos ? text_.size() : lt);
      if (lt == std::string::npos) break;
      const Index start_line = line_;
      if (starts_with("<?")) {
        skip_past("?>", start_line, "processing instruction");
      } else if (starts_with("<!--")) {
        skip_past("-->", start_line, "comment");
      } else if (starts_with("<![CDATA[")) {
        skip_past("]]>", start_line, "CDATA section");
      } else if (starts_with("<!")) {
        skip_declaration(start_line);
      } else if (starts_with("</")) {
        advance_to(pos_ + 2);
        const std::string name = read_name(start_line);
        skip_spaces();
        expect('>', start_line, "</" + name);
        if (open.empty() || open.back().name != name) {
          fail(start_line, open.empty()
                               ? "closing tag </" + name + "> without an opening tag"
                               : "closing tag </" + name + "> does not match <" + open.back().name +
                                     "> opened on line " + std::to_string(open.back().line));
        }
        open.pop_back();
      } else {
        Element e = read_start_tag(start_line);
        if (open.empty()) {
          if (had_root) fail(start_line, "a second root element <" + e.name + ">");
          if (e.name != "PickedPoints") {
            fail(start_line, "root element is <" + e.name +
                                 ">; expected <PickedPoints> (a MeshLab picked points file)");
          }
          had_root = true;
        }
        on_element(e, static_cast<Index>(open.size()));
        if (!e.self_closing) open.push_back(std::move(e));
      }
    }
    if (!open.empty()) {
      fail(open.back().line, "element <" + open.back().name + "> is never closed");
    }
    if (!had_root) {
      throw_input_error(source_, "",
                        "no <PickedPoints> element (not a MeshLab picked points file)");
    }
  }

 private:
  bool starts_with(const char* s) const { return text_.compare(pos_, std::strlen(s), s) == 0; }

  void advance_to(std::size_t target) {
    for (; pos_ < target; ++pos_) {
      if (text_[pos_] == '\n') ++line_;
    }
  }

  void skip_past(const char* end, Index start_line, const char* what) {
    const std::size_t at = text_.find(end, pos_);
    if (at == std::string::npos) fail(start_line, std::string("unterminated ") + what);
    advance_to(at + std::strlen(end));
  }

  // <!DOCTYPE ...>, possibly with an internal subset in [...].
  void skip_declaration(Index start_line) {
    int depth = 0;
    for (std::size_t i = pos_ + 2; i < text_.size(); ++i) {
      if (text_[i] == '[') ++depth;
      if (text_[i] == ']') --depth;
      if (text_[i] == '>' && depth <= 0) {
        advance_to(i + 1);
        return;
      }
    }
    fail(start_line, "unterminated <! declaration");
  }

  void skip_spaces() {
    std::size_t i = pos_;
    while (i < text_.size() && is_space(text_[i])) ++i;
    advance_to(i);
  }

  void expect(char c, Index start_line, const std::string& context) {
    if (pos_ >= text_.size() || text_[pos_] != c) {
      fail(start_line, std::string("malformed tag ") + quote(context) + ": expected '" + c + "'" +
                           (pos_ >= text_.size() ? " before the end of the file" : ""));
    }
    advance_to(pos_ + 1);
  }

  std::string read_name(Index start_line) {
    std::size_t i = pos_;
    while (i < text_.size() && is_name_char(text_[i])) ++i;
    if (i == pos_) fail(start_line, "malformed tag: expected a name after '<'");
    std::string name = text_.substr(pos_, i - pos_);
    advance_to(i);
    return name;
  }

  std::string decode(const std::string& raw, Index start_line) const {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string::npos) fail(start_line, "unterminated entity in " + quote(raw));
      const std::string entity = raw.substr(i + 1, semi - i - 1);
      if (entity == "amp")
        out += '&';
      else if (entity == "lt")
        out += '<';
      else if (entity == "gt")
        out += '>';
      else if (entity == "quot")
        out += '"';
      else if (entity == "apos")
        out += '\'';
      else if (entity.size() > 1 && entity[0] == '#') {
        const bool hex = entity[1] == 'x' || entity[1] == 'X';
        const char* first = entity.data() + (hex ? 2 : 1);
        const char* last = entity.data() + entity.size();
        unsigned long cp = 0;
        const auto r = std::from_chars(first, last, cp, hex ? 16 : 10);
        if (r.ec != std::errc() || r.ptr != last || first == last || cp > 0x10FFFF) {
          fail(start_line, "bad character reference &" + entity + ";");
        }
        append_utf8(out, cp);
      } else {
        fail(start_line, "unknown entity &" + entity + ";");
      }
      i = semi;
    }
    return out;
  }

  Element read_start_tag(Index start_line) {
    advance_to(pos_ + 1);
    Element e;
    e.line = start_line;
    e.name = read_name(start_line);
    while (true) {
      skip_spaces();
      if (pos_ >= text_.size()) fail(start_line, "tag <" + e.name + " is never closed with '>'");
      if (starts_with("/>")) {
        advance_to(pos_ + 2);
        e.self_closing = true;
        return e;
      }
      if (text_[pos_] == '>') {
        advance_to(pos_ + 1);
        return e;
      }
      const std::string key = read_name(start_line);
      skip_spaces();
      expect('=', start_line, "<" + e.name + " " + key);
      skip_spaces();
      if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\'')) {
        fail(start_line, "attribute " + key + " of <" + e.name + ">: expected a quoted value");
      }
      const char q = text_[pos_];
      const std::size_t end = text_.find(q, pos_ + 1);
      if (end == std::string::npos) {
        fail(start_line, "attribute " + key + " of <" + e.name + ">: unterminated value");
      }
      const std::string raw = text_.substr(pos_ + 1, end - pos_ - 1);
      if (raw.find('<') != std::string::npos) {
        fail(start_line, "attribute " + key + " of <" + e.name + ">: '<' inside a value");
      }
      advance_to(end + 1);
      if (e.find(key)) fail(start_line, "attribute " + key + " of <" + e.name + "> given twice");
      e.attributes.emplace_back(key, decode(raw, start_line));
    }
  }

  std::string text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  Index line_ = 1;
};

double coordinate(const Element& e, const char* key, const Scanner& scanner) {
  const std::string* value = e.find(key);
  if (!value) scanner.fail(e.line, std::string("<point> without attribute ") + key);
  const std::string_view text = trim(*value);
  double out = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || text.empty() ||
      !std::isfinite(out)) {
    scanner.fail(e.line, std::string("<point> attribute ") + key + "=" + quote(*value) +
                             " is not a finite number");
  }
  return out;
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '\n':
        out += "&#10;";
        break;
      case '\r':
        out += "&#13;";
        break;
      case '\t':
        out += "&#9;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

using PointsByName = std::map<std::string, const PickedPoint*>;

// Throws for point p of `here` that has no active point of the same name in `there`.
[[noreturn]] void unmatched(const PickedPoints& here, const PickedPoint& p,
                            const PickedPoints& there, const PointsByName& there_inactive) {
  const std::string where = there.source.empty() ? "the other file" : there.source;
  throw_input_error(
      here.source, "line " + std::to_string(p.line),
      "point " + quote(p.name) + " has no point of that name in " + where +
          (there_inactive.count(p.name) ? " (it is there, but not placed: active=0)" : "") +
          "; points are paired by name");
}

}  // namespace

PickedPoints read_picked_points(std::istream& in, const std::string& source) {
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw_input_error(source, "", "read error");
  PickedPoints out;
  out.source = source;
  Scanner scanner(std::move(text), source);
  std::map<std::string, Index> active_lines;
  scanner.run([&](const Element& e, Index /*depth*/) {
    if (e.name == "DataFileName") {
      if (const std::string* name = e.find("name")) out.mesh_file = *name;
      return;
    }
    if (e.name != "point") return;
    PickedPoint p;
    p.line = e.line;
    p.position =
        Vec3(coordinate(e, "x", scanner), coordinate(e, "y", scanner), coordinate(e, "z", scanner));
    const std::string* name = e.find("name");
    if (!name) scanner.fail(e.line, "<point> without attribute name");
    p.name = *name;
    if (const std::string* active = e.find("active")) {
      const std::string_view a = trim(*active);
      if (a != "0" && a != "1") {
        scanner.fail(e.line, "<point> attribute active=" + quote(*active) + ": expected 0 or 1");
      }
      p.active = a == "1";
    }
    if (p.active) {
      const auto [it, inserted] = active_lines.emplace(p.name, p.line);
      if (!inserted) {
        scanner.fail(e.line, "point name " + quote(p.name) + " used twice (also on line " +
                                 std::to_string(it->second) + ")");
      }
    }
    out.points.push_back(std::move(p));
  });
  return out;
}

RawLandmarks pair_picked_points(const PickedPoints& m1_points, const PickedPoints& m2_points) {
  // name -> point, active points only; inactive names remembered for messages.
  auto index = [](const PickedPoints& points, PointsByName& active, PointsByName& inactive) {
    for (const PickedPoint& p : points.points) {
      auto& target = p.active ? active : inactive;
      const auto [it, inserted] = target.emplace(p.name, &p);
      if (!inserted && p.active) {
        throw_input_error(points.source, "line " + std::to_string(p.line),
                          "point name " + quote(p.name) + " used twice (also on line " +
                              std::to_string(it->second->line) + ")");
      }
    }
  };
  PointsByName active1, inactive1, active2, inactive2;
  index(m1_points, active1, inactive1);
  index(m2_points, active2, inactive2);

  RawLandmarks out;
  for (const PickedPoint& p : m1_points.points) {
    if (!p.active) continue;
    const auto it = active2.find(p.name);
    if (it == active2.end()) unmatched(m1_points, p, m2_points, inactive2);
    RawLandmark r;
    r.name = p.name;
    r.src = RawPoint::at_position(p.position);
    r.dst = RawPoint::at_position(it->second->position);
    r.element = "point " + quote(p.name);
    out.push_back(std::move(r));
  }
  for (const PickedPoint& p : m2_points.points) {
    if (p.active && !active1.count(p.name)) unmatched(m2_points, p, m1_points, inactive1);
  }
  return out;
}

void write_picked_points(std::ostream& out, const PickedPoints& points) {
  using landmarks_detail::format_double;
  out << "<!DOCTYPE PickedPoints>\n<PickedPoints>\n";
  if (!points.mesh_file.empty()) {
    out << " <DocumentData>\n  <DataFileName name=\"" << escape(points.mesh_file)
        << "\"/>\n </DocumentData>\n";
  }
  for (const PickedPoint& p : points.points) {
    out << " <point x=\"" << format_double(p.position[0]) << "\" y=\""
        << format_double(p.position[1]) << "\" z=\"" << format_double(p.position[2])
        << "\" active=\"" << (p.active ? 1 : 0) << "\" name=\"" << escape(p.name) << "\"/>\n";
  }
  out << "</PickedPoints>\n";
}

}  // namespace lsmap
