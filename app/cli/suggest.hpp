// "Did you mean …" for a mistyped subcommand or option: the known name closest to the first
// word of the command line the parser cannot place.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace afford::cli {

/// The optimal-string-alignment distance of two words (insertions, deletions, substitutions
/// and swaps of neighbours, each 1).
std::size_t editDistance(const std::string& a, const std::string& b);

/// Walks `argv` through `app`'s subcommands and options and returns, for the first word that is
/// neither, "did you mean 'X'?" naming the closest known subcommand or option at that place
/// (within an edit distance of max(2, a third of its length)); "" when there is none.
std::string suggestionFor(const CLI::App& app, int argc, const char* const* argv);

}  // namespace afford::cli
