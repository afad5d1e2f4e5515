#pragma once
/// What `main` says about a command line CLI11 rejected because of a name it does not know: the
/// unknown subcommand or option, and the known name it is closest to when one is close (a typo).
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ofc::cli {

/// Optimal-string-alignment distance: insertions, deletions, substitutions and transpositions of
/// adjacent characters, each 1 ("simualte" is 1 from "simulate").
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate `name` is a typo of: within max(1, length / 3) edits (fewer than its length), or the only candidate it
/// is a prefix of (3 characters at least); nullopt when none is that close.
std::optional<std::string> nearest(const std::string& name, const std::vector<std::string>& candidates);

/// After app.parse threw: "unknown command 'export' (ofc --help lists them)" or "unknown option
/// '--cvs' of 'ofc simulate' (did you mean '--csv'? ofc simulate --help lists them)" for the first
/// argument CLI11 could not place; nullopt when the error is of another kind.
std::optional<std::string> unknown_name_message(CLI::App& app);

}  // namespace ofc::cli
