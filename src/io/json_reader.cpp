#include "io/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace ofc::io {

json parse_json_text(const std::string& text, const std::string& file) {
  try {
    return json::parse(text, nullptr, true, /*ignore_comments=*/false);
  } catch (const json::exception& e) {
    throw InputError(file, "", std::string("not valid JSON (") + e.what() + ")");
  }
}

json read_json_file(const std::string& path) { return parse_json_text(read_text_file(path), path); }

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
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
      throw InputError(file_, path_.empty() ? item.key() : path_ + "." + item.key(),
                       "unknown key (known here: " + list + ")");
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
  if (!j_->is_number_integer() && !(j_->is_number_float() && std::floor(j_->get<double>()) == j_->get<double>()))
    fail("an integer");
  return j_->get<long>();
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
