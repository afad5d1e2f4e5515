#include "scenario/knob_reader.hpp"

#include <cmath>
#include <sstream>

#include "math/inertia.hpp"
#include "scenario/input_error.hpp"

namespace ofc::scenario::knobs {

std::string shown(double x) {
  if (std::isnan(x)) return "NaN (a computed value)";
  if (std::isinf(x)) return x > 0 ? "+infinity (a computed value)" : "-infinity (a computed value)";
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

std::string shown(const KnobValue& v) {
  std::ostringstream os;
  auto list = [&](const std::vector<double>& x) {
    os << '[';
    for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << shown(x[i]);
    os << ']';
  };
  switch (v.kind) {
    case KnobValue::Kind::number:
      os << shown(v.number);
      break;
    case KnobValue::Kind::numbers:
      list(v.numbers);
      break;
    case KnobValue::Kind::rows:
      os << '[';
      for (std::size_t i = 0; i < v.rows.size(); ++i) {
        if (i) os << ", ";
        list(v.rows[i]);
      }
      os << ']';
      break;
    case KnobValue::Kind::word:
      os << '"' << v.word << '"';
      break;
  }
  return os.str();
}

// The words are io::JsonNode's (io/json_reader.cpp): "expected <what>, got <value>".
void Reader::fail(const std::string& expected) const {
  throw InputError(s_.file, path_, "expected " + expected + ", got " + shown(v_));
}

double Reader::number() const {
  if (v_.kind != KnobValue::Kind::number) fail("a number");
  if (!std::isfinite(v_.number)) fail("a finite number");
  return v_.number;
}

double Reader::positive() const {
  const double x = v_.kind == KnobValue::Kind::number ? v_.number : NAN;
  if (!(x > 0.0) || !std::isfinite(x)) fail("a positive number");
  return x;
}

double Reader::non_negative() const {
  const double x = v_.kind == KnobValue::Kind::number ? v_.number : NAN;
  if (!(x >= 0.0) || !std::isfinite(x)) fail("a non-negative number");
  return x;
}

long Reader::integer(long lo, long hi, const std::string& expected) const {
  const double x = v_.kind == KnobValue::Kind::number ? v_.number : NAN;
  if (!(std::floor(x) == x) || x < static_cast<double>(lo) || x > static_cast<double>(hi)) fail(expected);
  return static_cast<long>(x);
}

std::vector<double> Reader::numbers(std::size_t n) const {
  if (v_.kind != KnobValue::Kind::numbers || (n > 0 && v_.numbers.size() != n) || v_.numbers.empty())
    fail(n > 0 ? "an array of " + std::to_string(n) + " numbers" : "an array of numbers");
  for (double x : v_.numbers)
    if (!std::isfinite(x)) fail("an array of finite numbers");
  return v_.numbers;
}

std::vector<double> Reader::number_or_numbers(const std::function<bool(double)>& ok, const std::string& expected) const {
  std::vector<double> v = v_.kind == KnobValue::Kind::number ? std::vector<double>{v_.number} : v_.numbers;
  if ((v_.kind != KnobValue::Kind::number && v_.kind != KnobValue::Kind::numbers) || v.empty()) fail(expected);
  for (double x : v)
    if (!std::isfinite(x) || !ok(x)) fail(expected);
  return v;
}

const std::string& Reader::word(std::initializer_list<const char*> allowed) const {
  std::string list;
  for (const char* a : allowed) {
    if (v_.kind == KnobValue::Kind::word && v_.word == a) return v_.word;
    list += (list.empty() ? "" : ", ") + std::string("\"") + a + "\"";
  }
  fail("one of " + list);
}

Matrix3d Reader::inertia() const {
  Matrix3d I;
  if (v_.kind == KnobValue::Kind::numbers && v_.numbers.size() == 3) {
    I = Vector3d(v_.numbers[0], v_.numbers[1], v_.numbers[2]).asDiagonal();
  } else if (v_.kind == KnobValue::Kind::rows && v_.rows.size() == 3 && v_.rows[0].size() == 3 && v_.rows[1].size() == 3 &&
             v_.rows[2].size() == 3) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = v_.rows[r][c];
  } else {
    fail("a diagonal [Ixx, Iyy, Izz] or a 3x3 array");
  }
  if (!symmetric_positive_definite(I)) fail("a symmetric positive-definite inertia");
  return I;
}

Quaternion Reader::quaternion() const {
  const auto v = numbers(4);
  const Quaternion q(v[0], Vector3d(v[1], v[2], v[3]));
  if (std::abs(q.norm() - 1.0) > 1e-3) fail("a unit quaternion [eta, e1, e2, e3] (norm within 1e-3 of 1)");
  return q.normalized();
}

Vector3d Reader::vector3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

void not_a_knob(const Match& m, const std::string& why) {
  throw InputError(m.base.file, m.path, why + " (docs/reference/sweep.md lists what a sweep or a tuning may vary)");
}

void index_beyond(const Match& m, long index, long count, const std::string& what) {
  throw InputError(m.base.file, m.path,
                   "expected an index below " + std::to_string(count) + " (" + what + "), got " + std::to_string(index));
}

void check_index(const Match& m, long index, long count, const std::string& what) {
  if (index >= count) index_beyond(m, index, count, what);
}

}  // namespace ofc::scenario::knobs
