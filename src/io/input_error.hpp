#pragma once
/// io/'s name for the input error of scenario/input_error.hpp.
#include "scenario/input_error.hpp"

namespace ofc::io {

using ofc::InputError;

}  // namespace ofc::io
