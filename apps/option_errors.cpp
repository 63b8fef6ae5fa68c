#include "option_errors.hpp"

#include <regex>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"

namespace shakedem::cli {
namespace {

// The subcommands given on the command line, innermost last.
std::vector<const CLI::App*> chosen(const CLI::App& app) {
  std::vector<const CLI::App*> out;
  for (const CLI::App* a = &app;;) {
    const auto subs = a->get_subcommands();
    if (subs.empty()) break;
    a = subs.front();
    out.push_back(a);
  }
  return out;
}

// The option called `name` in the command that was given, or nullptr.
const CLI::Option* find_option(const CLI::App& app, const std::string& name) {
  auto subs = chosen(app);
  subs.insert(subs.begin(), &app);
  for (auto it = subs.rbegin(); it != subs.rend(); ++it) {
    for (const CLI::Option* o : (*it)->get_options()) {
      if (o->check_name(name) || o->get_name() == name) return o;
    }
  }
  return nullptr;
}

// " (plate amplitude A [m])": what the option is, from its help text.
std::string what_it_is(const CLI::Option* o) {
  if (!o || o->get_description().empty()) return {};
  return fmt::format(" ({})", escaped(o->get_description()));
}

bool is_list(const CLI::Option* o) { return o && o->get_expected_max() > 1; }

// What a value of the option must look like.
std::string allowed_form(const CLI::Option* o, std::string_view value) {
  const std::string type = o ? o->get_type_name() : std::string{};
  const bool list = is_list(o);
  if (type == "INT" || type == "UINT") {
    static const std::regex digits{R"(\s*[+-]?[0-9]+\s*)"};
    if (!list && std::regex_match(value.begin(), value.end(), digits)) return "too large";
    return list ? "must be whole numbers separated by commas" : "must be a whole number";
  }
  if (type == "FLOAT") {
    return list ? "must be numbers separated by commas, e.g. 1e-3,2e-3" : "must be a number, e.g. 2e-3";
  }
  return "is not allowed";
}

// "sweep: " or "" for the program itself.
std::string command_prefix(const CLI::App& app) {
  const auto subs = chosen(app);
  return subs.empty() ? std::string{} : subs.back()->get_name() + ": ";
}

std::string command_list(const CLI::App& app) {
  std::string names;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + s->get_name();
  }
  return names;
}

}  // namespace

std::string explain_parse_error(const CLI::App& app, const CLI::ParseError& e, std::string_view first_word) {
  const std::string what = e.what();
  const std::string cmd = command_prefix(app);
  std::smatch m;
  static const std::regex convert{R"(Could not convert: (\S+) = ([\s\S]*))"};
  static const std::regex missing_value{R"((\S+): \d+ required \S+ missing)"};
  static const std::regex too_many{R"((\S+): At Most (\d+) required but received (\d+))"};
  static const std::regex required{R"((\S+) is required)"};
  static const std::regex extras{R"(The following arguments? (?:was|were) not expected: ([\s\S]*))"};

  if (std::regex_match(what, m, convert)) {
    const CLI::Option* o = find_option(app, m[1]);
    return fmt::format("{}{} = {}: {}{}", cmd, escaped(m[1].str()), escaped(m[2].str()), allowed_form(o, m[2].str()),
                       what_it_is(o));
  }
  if (std::regex_match(what, m, missing_value)) {
    const CLI::Option* o = find_option(app, m[1]);
    return fmt::format("{}{}: the value is missing{}", cmd, escaped(m[1].str()), what_it_is(o));
  }
  if (std::regex_match(what, m, too_many)) {
    const CLI::Option* o = find_option(app, m[1]);
    return fmt::format("{}{}: given {} times, allowed {}{}", cmd, escaped(m[1].str()), m[3].str(),
                       m[2].str() == "1" ? std::string("once") : m[2].str() + " times", what_it_is(o));
  }
  if (what == "A subcommand is required") {
    if (!first_word.empty() && first_word.front() != '-') {
      return fmt::format("{}: not a command; the commands are {} (shakedem --help)", escaped(first_word),
                         command_list(app));
    }
    return fmt::format("a command is required: {} (shakedem --help describes them)", command_list(app));
  }
  if (std::regex_match(what, m, required)) {
    const CLI::Option* o = find_option(app, m[1]);
    return fmt::format("{}{}: required{}", cmd, escaped(m[1].str()), what_it_is(o));
  }
  if (std::regex_match(what, m, extras)) {
    const std::string words = m[1].str();
    if (cmd.empty()) {
      return fmt::format("{}: not a command; the commands are {} (shakedem --help)", escaped(words),
                         command_list(app));
    }
    const std::string name = chosen(app).back()->get_name();
    return fmt::format("{}{}: not {} of {} (shakedem {} --help lists them)", cmd, escaped(words),
                       words.find(' ') == std::string::npos ? "an option or argument" : "options or arguments", name,
                       name);
  }
  return cmd + escaped(what);
}

}  // namespace shakedem::cli
