// The option parser's errors in the program's words: one line naming the
// option as typed, the value (escaped), what is allowed and, from the option's
// help text, what it is and its unit. CLI11's own texts ("Could not convert:
// --jobs = nan") are recognised by their form (CLI11 2.1, Debian 12) and
// passed on escaped when no form matches.
#pragma once

#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace shakedem::cli {

// first_word: the first word after the program's name ("" if none).
std::string explain_parse_error(const CLI::App& app, const CLI::ParseError& e, std::string_view first_word);

}  // namespace shakedem::cli
