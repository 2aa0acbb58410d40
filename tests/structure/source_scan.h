// Reading the project's own sources for the structure tests: the files of a folder, C++ text with
// comments, strings and preprocessor lines blanked, the includes of a file and the functions it defines
// (brace counting on clang-format'ed code: good enough to measure, not a C++ parser).
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

namespace anim::test {

namespace fs = std::filesystem;

inline std::string read_source(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The .h and .cpp files under `root/folder` (recursive), as paths relative to `root`, sorted.
inline std::vector<std::string> sources_under(const fs::path& root, const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
    const auto ext = e.path().extension();
    if (e.is_regular_file() && (ext == ".h" || ext == ".cpp")) files.push_back(fs::relative(e.path(), root).string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// `text` with comments, string and character literals (raw strings too) and preprocessor lines
// replaced by spaces; newlines are kept, so line numbers stay those of the file.
inline std::string code_only(const std::string& text) {
  std::string out = text;
  const std::size_t n = text.size();
  std::size_t i = 0;
  bool line_start = true;
  auto blank = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to && k < n; ++k)
      if (out[k] != '\n') out[k] = ' ';
  };
  while (i < n) {
    const char c = text[i];
    if (line_start && c == '#') {  // a preprocessor line, with its continuations
      std::size_t end = i;
      while (end < n && !(text[end] == '\n' && text[end - 1] != '\\')) ++end;
      blank(i, end);
      i = end;
      continue;
    }
    if (c == '\n') {
      line_start = true;
      ++i;
      continue;
    }
    if (c != ' ' && c != '\t') line_start = false;
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      const std::size_t end = std::min(text.find('\n', i), n);
      blank(i, end);
      i = end;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const std::size_t close = text.find("*/", i + 2);
      const std::size_t end = close == std::string::npos ? n : close + 2;
      blank(i, end);
      i = end;
    } else if (c == 'R' && i + 1 < n && text[i + 1] == '"' &&
               (i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_'))) {
      const std::size_t open = text.find('(', i + 2);
      const std::string delim = ")" + text.substr(i + 2, open - (i + 2)) + "\"";
      const std::size_t close = text.find(delim, open);
      const std::size_t end = close == std::string::npos ? n : close + delim.size();
      blank(i, end);
      i = end;
    } else if (c == '"' || (c == '\'' && !(i > 0 && std::isxdigit(static_cast<unsigned char>(text[i - 1]))))) {
      // A string or character literal (a ' after a digit is a digit separator: 1'000).
      std::size_t end = i + 1;
      while (end < n && text[end] != c && text[end] != '\n') end += text[end] == '\\' ? 2 : 1;
      blank(i, end + 1);
      i = end + 1;
    } else {
      ++i;
    }
  }
  return out;
}

// The paths of a file's `#include "..."` and `#include <...>` lines, in order.
inline std::vector<std::string> includes_of(const std::string& text) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> paths;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::smatch m;
    const std::string line = text.substr(start, end - start);
    if (std::regex_search(line, m, kInclude)) paths.push_back(m[1]);
    start = end + 1;
  }
  return paths;
}

// One function body in a file: its name (with the class it is defined in, or as qualified in its
// definition), the line of its signature's start (1-based) and its length in lines, signature to
// closing brace.
struct FunctionSpan {
  std::string name;
  int first_line = 0;
  int lines = 0;
};

namespace detail {

inline std::string collapsed(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool space = std::isspace(static_cast<unsigned char>(c));
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// `s` without what is inside (), <> and [] (the brackets kept, empty).
inline std::string without_nested(const std::string& s) {
  std::string out;
  int depth = 0;
  for (const char c : s) {
    if (c == '(' || c == '<' || c == '[') {
      if (depth++ == 0) out += c;
    } else if (c == ')' || c == '>' || c == ']') {
      if (--depth == 0) out += c;
      depth = std::max(depth, 0);
    } else if (depth == 0) {
      out += c;
    }
  }
  return out;
}

// The name a function header defines: the (qualified) identifier before its first '(' outside <>,
// or the operator it declares.
inline std::string function_name(const std::string& h) {
  std::size_t end = std::string::npos;
  const std::size_t op = h.find("operator");
  if (op != std::string::npos) {
    std::size_t symbol = op + 8;
    while (symbol < h.size() && h[symbol] == ' ') ++symbol;
    end = h.compare(symbol, 2, "()") == 0 ? symbol + 2 : h.find('(', symbol);
  } else {
    int angle = 0;
    for (std::size_t i = 0; i < h.size() && end == std::string::npos; ++i) {
      if (h[i] == '<') ++angle;
      if (h[i] == '>' && angle > 0) --angle;
      if (h[i] == '(' && angle == 0) end = i;
    }
  }
  if (end == std::string::npos) return "?";
  std::size_t begin = op != std::string::npos ? op : end;
  while (begin > 0 && h[begin - 1] == ' ' && op == std::string::npos) --begin;
  const std::size_t name_end = op != std::string::npos ? end : begin;
  while (begin > 0) {
    const char p = h[begin - 1];
    if (!(std::isalnum(static_cast<unsigned char>(p)) || p == '_' || p == ':' || p == '~')) break;
    --begin;
  }
  return detail::collapsed(h.substr(begin, name_end - begin));
}

}  // namespace detail

// The function bodies defined in C++ `text` (free functions, member functions in or out of their
// class, constructors; a lambda or a local class is part of the function around it; initializers of
// variables at namespace scope are not functions). Nested functions are not reported on their own.
inline std::vector<FunctionSpan> functions_of(const std::string& text) {
  const std::string code = code_only(text);
  enum class Scope { kNamespace, kClass, kFunction, kBlock, kOther, kInitBrace };
  struct Open {
    Scope scope;
    std::string name;  // a class's or function's name
    int first_line;
  };
  std::vector<Open> stack;
  std::vector<FunctionSpan> found;
  std::string header;  // the text since the last ; { or } at namespace or class scope
  int header_line = 0, line = 1;
  const std::regex kNamespace(R"((^|\s)(namespace|extern)(\s|$))");
  const std::regex kClass(R"((^|[\s>])(class|struct|union)\s)");
  const std::regex kEnum(R"((^|\s)enum(\s|$))");
  const std::regex kCtorInit(R"(\)\s*(noexcept\s*)?:(?!:))");
  auto in_body = [&] {
    return std::any_of(stack.begin(), stack.end(), [](const Open& o) {
      return o.scope == Scope::kFunction || o.scope == Scope::kBlock || o.scope == Scope::kOther;
    });
  };
  auto class_prefix = [&] {
    std::string prefix;
    for (const Open& o : stack)
      if (o.scope == Scope::kClass && !o.name.empty()) prefix += o.name + "::";
    return prefix;
  };
  for (const char c : code) {
    if (c == '\n') ++line;
    if (in_body()) {
      if (c == '{') stack.push_back({Scope::kBlock, "", line});
      if (c == '}') {
        const Open o = stack.back();
        stack.pop_back();
        if (o.scope == Scope::kFunction) found.push_back({o.name, o.first_line, line - o.first_line + 1});
        if (o.scope == Scope::kFunction || o.scope == Scope::kOther) {
          header.clear();
          header_line = 0;
        }
      }
      continue;
    }
    if (c == '{') {
      const std::string h = detail::collapsed(header);
      const std::string flat = detail::without_nested(h);
      const int first = header_line ? header_line : line;
      const bool ctor_init = std::regex_search(h, kCtorInit);
      const char before = h.empty() ? ' ' : h.back();
      const bool ident_before = std::isalnum(static_cast<unsigned char>(before)) || before == '_';
      static const std::regex kQualifier(R"((\)|\bconst|\bnoexcept|\boverride|\bfinal|\bmutable)$)");
      if (std::regex_search(flat, kNamespace) && flat.find('(') == std::string::npos) {
        stack.push_back({Scope::kNamespace, "", first});
      } else if (ctor_init && ident_before && !std::regex_search(h, kQualifier)) {
        stack.push_back({Scope::kInitBrace, "", first});  // a member initialised with braces: a_{1}
        header += '{';
        continue;
      } else if (std::regex_search(flat, kEnum)) {
        stack.push_back({Scope::kBlock, "", first});
      } else if (flat.find('(') == std::string::npos && std::regex_search(" " + flat, kClass)) {
        std::smatch m;
        std::regex_search(flat, m, std::regex(R"((class|struct|union)\s+(\w+))"));
        stack.push_back({Scope::kClass, m.size() > 2 ? m[2].str() : "", first});
      } else if (flat.find('(') != std::string::npos &&
                 std::regex_replace(flat, std::regex(R"(operator\S*)"), "operator").find('=') == std::string::npos) {
        stack.push_back({Scope::kFunction, class_prefix() + detail::function_name(h), first});
      } else {
        stack.push_back({Scope::kOther, "", first});
      }
      header.clear();
      header_line = 0;
      continue;
    }
    if (c == '}') {
      if (!stack.empty()) {
        const Open o = stack.back();
        stack.pop_back();
        if (o.scope == Scope::kInitBrace) {
          header += '}';
          continue;
        }
      }
      header.clear();
      header_line = 0;
      continue;
    }
    if (c == ';') {
      header.clear();
      header_line = 0;
      continue;
    }
    if (c == ':' && !header.empty() &&
        std::regex_search(detail::collapsed(header), std::regex(R"((public|private|protected)\s*$)"))) {
      header.clear();
      header_line = 0;
      continue;
    }
    if (!std::isspace(static_cast<unsigned char>(c)) && header_line == 0) header_line = line;
    header += c;
  }
  return found;
}

}  // namespace anim::test
