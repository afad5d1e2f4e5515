#include "io/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/text_bytes.hpp"

namespace ofc::io {

namespace {

/// nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error
/// while parsing value - invalid literal; last read: 'tru,'" without its internal prefix.
std::string reason_of(const std::string& what) {
  std::string s = what;
  if (!s.empty() && s.front() == '[') {
    const std::size_t close = s.find("] ");
    if (close != std::string::npos) s = s.substr(close + 2);
  }
  const std::size_t column = s.find("column ");
  if (s.rfind("parse error", 0) == 0 && column != std::string::npos) {
    const std::size_t colon = s.find(": ", column);
    if (colon != std::string::npos) s = s.substr(colon + 2);
  }
  return printable(s);
}

/// The DOM builder of nlohmann-json behind a SAX handler that refuses nesting deeper than
/// kMaxJsonDepth and keeps the key path of the value being read, so that a parse error becomes
/// an InputError naming the file, line:column and (for an out-of-range number) the key.
template <class BasicJson>
class CheckedSax {
 public:
  using number_integer_t = typename BasicJson::number_integer_t;
  using number_unsigned_t = typename BasicJson::number_unsigned_t;
  using number_float_t = typename BasicJson::number_float_t;
  using string_t = typename BasicJson::string_t;
  using binary_t = typename BasicJson::binary_t;

  CheckedSax(BasicJson& result, const std::string& text, const std::string& file)
      : dom_(result, true), text_(text), file_(file) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) { return value() && dom_.number_float(v, s); }
  bool string(string_t& v) { return value() && dom_.string(v); }
  bool binary(binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool key(string_t& k) {
    frames_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) {
    if (ex.id == 406) {  // out_of_range.406: a number beyond double's range, `position` is just after it
      const std::size_t start = position >= last_token.size() ? position - last_token.size() : 0;
      throw InputError(file_, path(true),
                       "expected a number within double's range (about 1.8e308), got " + printable(last_token) + " at " +
                           line_and_column(text_, start));
    }
    if (text_.find_first_not_of(" \t\r\n") == std::string::npos)
      throw InputError(file_, "", "the file is empty (expected a JSON document)");
    throw InputError(file_, "", "not valid JSON at " + line_and_column(text_, position) + ": " + reason_of(ex.what()));
  }

 private:
  struct Frame {
    bool array = false;
    long index = -1;  ///< the element being read (arrays)
    std::string key;  ///< the key being read (objects)
  };

  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool open(bool array) {
    value();
    if (frames_.size() >= kMaxJsonDepth)
      throw InputError(file_, named_path(),
                       "nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays/objects (the limit for an input file)");
    frames_.push_back({array, -1, {}});
    return true;
  }
  /// The dotted key path of the current value; `pending`: the value has not been announced yet.
  std::string path(bool pending) const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array) {
        const long i = pending && &f == &frames_.back() ? f.index + 1 : f.index;
        p += "[" + std::to_string(std::max(0L, i)) + "]";
      } else if (!f.key.empty()) {
        p += (p.empty() ? "" : ".") + f.key;
      }
    }
    return printable(p);
  }

  /// The path to the innermost object key, without the array indices after it (a depth error's
  /// full path would be kMaxJsonDepth indices long).
  std::string named_path() const {
    std::string p;
    std::string last;
    for (const Frame& f : frames_) {
      if (f.array) {
        p += "[" + std::to_string(std::max(0L, f.index)) + "]";
      } else if (!f.key.empty()) {
        p += (p.empty() ? "" : ".") + f.key;
        last = p;
      }
    }
    return printable(last);
  }

  nlohmann::detail::json_sax_dom_parser<BasicJson> dom_;
  const std::string& text_;
  const std::string& file_;
  std::vector<Frame> frames_;
};

template <class BasicJson>
BasicJson parse_checked(const std::string& text, const std::string& file) {
  if (text.size() > kMaxInputBytes)
    throw InputError(file, "", "larger than " + std::to_string(kMaxInputBytes >> 20) + " MiB (the limit for an input file)");
  BasicJson result;
  CheckedSax<BasicJson> sax(result, text, file);
  try {
    BasicJson::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, /*strict=*/true, /*ignore_comments=*/false);
  } catch (const InputError&) {
    throw;
  } catch (const nlohmann::json::exception& e) {  // not expected from the parser: reported in ofc's form all the same
    throw InputError(file, "", "not valid JSON: " + reason_of(e.what()));
  }
  return result;
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& file) { return parse_checked<json>(text, file); }

nlohmann::ordered_json parse_ordered_json_text(const std::string& text, const std::string& file) {
  return parse_checked<nlohmann::ordered_json>(text, file);
}

json read_json_file(const std::string& path) { return parse_json_text(read_text_file(path), path); }

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes)
      throw InputError(path, "", "larger than " + std::to_string(kMaxInputBytes >> 20) + " MiB (the limit for an input file)");
  }
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return text;
}

namespace {
std::string describe(const json& j) {
  // A value a sweep or tuner computed can be NaN or infinite, which JSON (and dump()) writes as null.
  if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    const double v = j.get<double>();
    return std::isnan(v) ? "NaN (a computed value)" : v > 0 ? "+infinity (a computed value)" : "-infinity (a computed value)";
  }
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}
}  // namespace

void JsonNode::fail(const std::string& expected) const {
  throw InputError(file_, path_, "expected " + expected + ", got " + describe(*j_));
}

JsonNode JsonNode::operator[](const std::string& key) const {
  if (!j_->is_object()) fail("an object");
  const auto it = j_->find(key);
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (it == j_->end()) throw InputError(file_, p, "missing (required)");
  return JsonNode(*it, file_, p);
}

JsonNode JsonNode::operator[](std::size_t index) const {
  if (!j_->is_array() || index >= j_->size()) fail("an array with an element " + std::to_string(index));
  return JsonNode((*j_)[index], file_, path_ + "[" + std::to_string(index) + "]");
}

std::optional<JsonNode> JsonNode::get(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return (*this)[key];
}

void JsonNode::only_keys(std::initializer_list<const char*> known) const {
  if (!j_->is_object()) fail("an object");
  for (const auto& item : j_->items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || item.key() == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      throw InputError(file_, path_.empty() ? item.key() : path_ + "." + item.key(), "unknown key (known here: " + list + ")");
    }
  }
}

std::size_t JsonNode::size() const {
  if (!j_->is_array()) fail("an array");
  return j_->size();
}

double JsonNode::number() const {
  if (!j_->is_number()) fail("a number");
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("a finite number");
  return v;
}

double JsonNode::positive() const {
  const double v = j_->is_number() ? j_->get<double>() : NAN;
  if (!(v > 0.0) || !std::isfinite(v)) fail("a positive number");
  return v;
}

double JsonNode::non_negative() const {
  const double v = j_->is_number() ? j_->get<double>() : NAN;
  if (!(v >= 0.0) || !std::isfinite(v)) fail("a non-negative number");
  return v;
}

long JsonNode::integer() const {
  constexpr double kExact = 9007199254740992.0;  // 2^53: beyond it a double is no exact integer (and may not fit a long)
  if (j_->is_number_unsigned()) {
    if (j_->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long>::max()))
      fail("an integer that fits 64 bits");
    return static_cast<long>(j_->get<std::uint64_t>());
  }
  if (j_->is_number_integer()) return j_->get<long>();
  const double v = j_->is_number_float() ? j_->get<double>() : NAN;
  if (!(std::floor(v) == v) || !(std::fabs(v) <= kExact)) fail("an integer");
  return static_cast<long>(v);
}

bool JsonNode::boolean() const {
  if (!j_->is_boolean()) fail("true or false");
  return j_->get<bool>();
}

std::string JsonNode::string() const {
  if (!j_->is_string()) fail("a string");
  return j_->get<std::string>();
}

std::string JsonNode::one_of(std::initializer_list<const char*> choices) const {
  std::string list;
  for (const char* c : choices) list += std::string(list.empty() ? "" : " | ") + "\"" + c + "\"";
  if (!j_->is_string()) fail(list);
  const std::string s = j_->get<std::string>();
  for (const char* c : choices)
    if (s == c) return s;
  fail(list);
}

std::vector<double> JsonNode::numbers() const {
  if (!j_->is_array()) fail("an array of numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < j_->size(); ++i) v.push_back((*this)[i].number());
  return v;
}

std::vector<double> JsonNode::numbers(std::size_t n) const {
  if (!j_->is_array() || j_->size() != n) fail("an array of " + std::to_string(n) + " numbers");
  return numbers();
}

Vector3d JsonNode::vector3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

Matrix3d JsonNode::matrix3() const {
  if (!j_->is_array() || j_->size() != 3) fail("a 3x3 array of arrays");
  Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = (*this)[r].vector3().transpose();
  return m;
}

}  // namespace ofc::io
