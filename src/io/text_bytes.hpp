#pragma once
/// The bytes of a text file as ofc's readers check and quote them: strict UTF-8 validation (so
/// that no parser downstream sees a lead byte whose continuation is missing), and raw bytes
/// turned into `\xHH` before they go into a message.
#include <cstddef>
#include <string>
#include <string_view>

namespace ofc::io {

/// The offset of the first byte of `text` that does not start a well-formed UTF-8 sequence
/// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF, no truncated sequence),
/// or std::string_view::npos when all of it is UTF-8. Written here rather than taken from a
/// library: the readers' libraries (nlohmann's checks its own strings; tinyxml2 and urdfdom's
/// tinyxml do not check) offer no validator, and glibc's mbrtowc depends on the locale.
std::size_t first_invalid_utf8(std::string_view text);

/// "line L, column C" (1-based, columns in bytes) of byte `offset` of `text`.
std::string line_and_column(std::string_view text, std::size_t offset);

/// `s` with every byte outside printable ASCII as \xHH, so that a message never carries raw
/// file bytes.
std::string printable(std::string_view s);

}  // namespace ofc::io
