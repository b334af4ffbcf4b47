#include "suggest.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

namespace afford::cli {
namespace {

/// The closest of `known` to `word` when close enough to be a typo, else "".
std::string closest(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& k : known) {
    const std::size_t d = editDistance(word, k);
    if (d < bestDistance) bestDistance = d, best = k;
  }
  return best;
}

const CLI::Option* findOption(const CLI::App& app, const std::string& token) {
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames())
      if (token == "--" + l) return o;
    for (const std::string& s : o->get_snames())
      if (token == "-" + s) return o;
  }
  return nullptr;
}

std::vector<std::string> optionNames(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* o : app.get_options())
    for (const std::string& l : o->get_lnames()) out.push_back("--" + l);
  return out;
}

std::vector<std::string> subcommandNames(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
    out.push_back(s->get_name());
  return out;
}

std::size_t positionalCount(const CLI::App& app) {
  std::size_t n = 0;
  for (const CLI::Option* o : app.get_options())
    if (o->get_lnames().empty() && o->get_snames().empty()) ++n;
  return n;
}

}  // namespace

std::size_t editDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string suggestionFor(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* current = &app;
  std::size_t positionals = 0;
  for (int k = 1; k < argc; ++k) {
    std::string token = argv[k];
    if (token == "--") return "";
    if (token.size() > 1 && token[0] == '-') {
      if (token.size() > 1 &&
          (std::isdigit(static_cast<unsigned char>(token[1])) || token[1] == '.'))
        continue;  // a negative number is a value
      const std::string name = token.substr(0, token.find('='));
      if (const CLI::Option* o = findOption(*current, name)) {
        const bool takesValue = o->get_items_expected_max() > 0 && o->get_type_size_max() > 0;
        if (takesValue && name == token) k += std::max(1, o->get_items_expected_min());
        continue;
      }
      const std::string near = closest(name, optionNames(*current));
      return near.empty() ? "" : "did you mean '" + near + "'?";
    }
    const auto subcommands = subcommandNames(*current);
    if (std::find(subcommands.begin(), subcommands.end(), token) != subcommands.end()) {
      current = current->get_subcommand(token);
      positionals = 0;
      continue;
    }
    if (positionals < positionalCount(*current)) {
      ++positionals;
      continue;
    }
    if (subcommands.empty()) continue;  // a value of a list option or an extra argument
    const std::string near = closest(token, subcommands);
    return near.empty() ? "" : "did you mean '" + near + "'?";
  }
  return "";
}

}  // namespace afford::cli
