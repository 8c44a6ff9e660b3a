// report_parse_error (usage_error.hpp). CLI11 (2.1, Debian 12) reports the first failed rule
// in its own order: a required option before an unknown word, so "--view-zenit" would read as
// "--altitude requires --view-zenith". The words it could not place (App::remaining, filled
// while parsing, before any rule runs) are therefore looked at first.
#include "usage_error.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "skylut/cli/cli_commands.hpp"
#include "skylut/cli/did_you_mean.hpp"

namespace skylut::cli {
namespace {

bool is_option_word(const std::string& w) { return w.size() > 1 && w[0] == '-'; }

// "--sampels=16" -> "--sampels": the name a person typed.
std::string option_name(const std::string& word) { return word.substr(0, word.find('=')); }

std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const auto best = closest_word(word, candidates);
  return best && *best != word ? "; did you mean '" + *best + "'?" : "";
}

// What CLI11 calls a value type, as a person says it (Option::get_type_name).
std::string type_words(const std::string& type) {
  if (type == "INT") return "an integer";
  if (type == "UINT") return "a whole number (0 or more)";
  if (type == "FLOAT") return "a number";
  if (type == "TEXT") return "a non-empty value";
  return "a value of type " + type;
}

// `text` without `prefix`, or nothing when it does not start with it.
std::optional<std::string> after(const std::string& text, const std::string& prefix) {
  if (text.rfind(prefix, 0) != 0) return std::nullopt;
  return text.substr(prefix.size());
}

// CLI11's own sentence, reworded where its form is known; the fallback is the sentence as is.
std::string reworded(const CLI::App& cmd, const CLI::ParseError& e) {
  const std::string what = e.what();
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    // "Could not convert: --width = abc"
    if (const auto rest = after(what, "Could not convert: ")) {
      const auto eq = rest->find(" = ");
      if (eq != std::string::npos) {
        const std::string name = rest->substr(0, eq), value = rest->substr(eq + 3);
        const CLI::Option* o = cmd.get_option_no_throw(name);
        return name + " " + value + ": not " + (o ? type_words(o->get_type_name()) : "a valid value");
      }
    }
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    // "--out: 1 required TEXT missing" / "--preset: At Most 1 required but received 2"
    const auto colon = what.find(": ");
    if (colon != std::string::npos) {
      const std::string name = what.substr(0, colon), rest = what.substr(colon + 2);
      if (rest.find("required") != std::string::npos && rest.find("missing") != std::string::npos)
        return "option '" + name + "' needs a value";
      if (const auto n = after(rest, "At Most 1 required but received "))
        return "option '" + name + "' given " + *n + " times; give it once";
    }
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e) && what == "A subcommand is required")
    return "a command is required";
  return what;
}

// An optional sign, then decimal digits with no leading zero ("0" itself is fine): the forms
// strtoll(..., 0) reads as the number a person wrote.
bool is_decimal_integer(const std::string& v, bool allow_minus) {
  std::size_t i = 0;
  if (i < v.size() && (v[i] == '+' || (allow_minus && v[i] == '-'))) ++i;
  if (i == v.size()) return false;
  if (v[i] == '0' && i + 1 < v.size()) return false;  // "010" is octal to strtoll, "0x10" hex
  for (std::size_t k = i; k < v.size(); ++k)
    if (v[k] < '0' || v[k] > '9') return false;
  return true;
}

// A number CLI11 would convert to another value than the digits say: a leading 0 followed by
// more (octal "010", hexadecimal "0x10", binary "0b10"), or for an unsigned option a minus sign
// ("-1" wraps to 2^64 - 1). Other words ("abc") are left to CLI11's "not an integer".
bool is_misread_integer(const std::string& v, bool unsigned_type) {
  std::size_t i = 0;
  if (i < v.size() && (v[i] == '+' || v[i] == '-')) {
    if (v[i] == '-' && unsigned_type) return true;
    ++i;
  }
  return i + 1 < v.size() && v[i] == '0';
}

// After an optional sign, "0x" or "0X": strtold's hexadecimal floating form.
bool is_hexadecimal(const std::string& v) {
  const std::size_t i = (!v.empty() && (v[0] == '+' || v[0] == '-')) ? 1 : 0;
  return v.size() >= i + 2 && v[i] == '0' && (v[i + 1] == 'x' || v[i + 1] == 'X');
}

std::string value_check(const std::string& type, const std::string& value) {
  if (value.empty()) return "an empty value; expected " + type_words(type);
  if (type == "INT" && is_misread_integer(value, false))
    return value + " is not a decimal integer; write it with the digits 0-9 (no 0x, no leading 0)";
  if (type == "UINT" && is_misread_integer(value, true))
    return value + " is not a whole number (0 or more) in decimal digits (no sign, no 0x, no leading 0)";
  if (type == "FLOAT" && is_hexadecimal(value))
    return value + " is hexadecimal; write the number in decimal";
  return {};
}

void add_checks(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_size() == 0) continue;  // a flag: no value to check
    // "UINT", or "UINT:DESCRIPTION" once a validator with a description is attached.
    const std::string full = o->get_type_name();
    const std::string type = full.substr(0, full.find(':'));
    o->check([type](const std::string& value) { return value_check(type, value); });
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) add_checks(*sub);
}

}  // namespace

void add_value_checks(CLI::App& app) { add_checks(app); }

CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& value) -> std::string {
        if (!is_decimal_integer(value, true)) return {};  // worded by add_value_checks' check
        errno = 0;
        const long long v = std::strtoll(value.c_str(), nullptr, 10);
        if (errno == ERANGE || v < lo || v > hi) return value + " is outside " + range;
        return {};
      },
      "INT in " + range);
}

int report_parse_error(const CLI::App& app, const CLI::ParseError& e, int argc, const char* const* argv,
                       std::ostream& out, std::ostream& err) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))  // --help, --version
    return app.exit(e, out, err);
  // The command whose options apply: the subcommand given, else the program itself.
  const std::vector<const CLI::App*> given = app.get_subcommands([](const CLI::App* s) { return s->parsed(); });
  const CLI::App& cmd = given.empty() ? app : *given.front();
  const std::string who = given.empty() ? "skylut" : "skylut " + cmd.get_name();

  // The words CLI11 could not place, in the order typed.
  std::vector<std::string> left = app.remaining(true);
  std::vector<std::string> unknown_options, unknown_words;
  for (int i = 1; i < argc; ++i) {
    const auto at = std::find(left.begin(), left.end(), std::string(argv[i]));
    if (at == left.end()) continue;
    (is_option_word(*at) ? unknown_options : unknown_words).push_back(*at);
    left.erase(at);
  }

  std::string message;
  if (given.empty() && !unknown_words.empty()) {
    const std::string& w = unknown_words.front();
    message = "unknown command '" + w + "'" + did_you_mean(w, command_names(app));
  } else if (!unknown_options.empty()) {
    const std::string name = option_name(unknown_options.front());
    message = "unknown option '" + name + "'" + did_you_mean(name, option_names(cmd));
  } else if (!unknown_words.empty()) {
    message = "unexpected argument '" + unknown_words.front() + "'";
  } else {
    message = reworded(cmd, e);
  }
  err << who << ": " << message << "\n"
      << "Run '" << who << " --help' for " << (given.empty() ? "the commands" : "its options") << ".\n";
  return kExitInvalidInput;
}

}  // namespace skylut::cli
