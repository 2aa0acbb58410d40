// Suggestions for mistyped options (see suggest.h).
#include "tools/common/suggest.h"

#include <algorithm>
#include <cctype>

namespace anim::tools {
namespace {

// Whether a command-line word is meant as an option: "-x", "--name", "--name=value"; "-" is stdin,
// "--" ends the options and "-0.5" is a number.
bool looks_like_option(const std::string& word) {
  if (word.size() < 2 || word[0] != '-' || word == "--") return false;
  const char next = word[1] == '-' ? (word.size() > 2 ? word[2] : '\0') : word[1];
  return !std::isdigit(static_cast<unsigned char>(next)) && next != '.' && next != '=';
}

}  // namespace

std::optional<std::string> unknown_option_message(const CLI::App& app, const std::vector<std::string>& extras) {
  const auto word = std::find_if(extras.begin(), extras.end(), looks_like_option);
  if (word == extras.end()) return std::nullopt;
  // "--scael=2" is the option --scael with a value.
  const std::string typed = word->substr(0, word->find('='));
  // The names to compare, with their dashes, in the order the tool added them (ties: the first).
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  // The distance counts the option's letters only: "-x" for "--x" is one edit, not a new name.
  const std::size_t length = typed.size() - (typed.rfind("--", 0) == 0 ? 2 : 1);
  const std::size_t allowed = std::max<std::size_t>(2, length / 3);
  const std::string* best = nullptr;
  std::size_t best_distance = allowed + 1;
  for (const std::string& name : names) {
    const std::size_t d = edit_distance(typed, name);
    if (d < best_distance) {
      best = &name;
      best_distance = d;
    }
  }
  // The typed name is one of the tool's own: CLI11 refused it for another reason, which its message says.
  if (best_distance == 0) return std::nullopt;
  std::string message = "unknown option " + typed;
  // A one-letter option is too short to guess from: "-x" is two edits from every other short name.
  if (best != nullptr && length > 1) message += " (did you mean " + *best + "?)";
  return message;
}

}  // namespace anim::tools
