// Result<T>: the error-as-value type every fallible libanim function returns (shaped like std::expected).
// Invariant: a Result holds exactly one of a value or an Error; no exception crosses the libanim API.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace anim {

// One table of exit codes for every tool; the numeric values are the process exit codes.
enum class ErrorCode {
  kBadInput = 1,     // the input data is malformed or inconsistent
  kUsage = 2,        // an option or argument is wrong
  kIo = 3,           // a file could not be read or written
  kUnsupported = 4,  // valid glTF that uses a feature this tool cannot handle
  kInternal = 5,     // a bug: an invariant of libanim itself was broken
};

// What went wrong and where. `pointer` is a JSON pointer into the glTF document ("/accessors/3"),
// empty when the error is not about one place in the document. `file` names the file the pointer is
// in when that is not the operation's main input (a --then-file animation, a joint-limits file);
// empty means the main input. Messages name option fields in backquotes (`effector`), never
// command-line flags: a tool rewrites them to its flags (tools/common/tool.h).
struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
  std::string pointer;
  std::string file;
};

// Something an operation did that may not be what the user wanted (a clamped time, a missed IK
// target): the shape of an Error without the code, reported on stderr and never fatal.
struct Warning {
  std::string message;
  std::string pointer;
  std::string file;
};

inline Error make_error(ErrorCode code, std::string message, std::string pointer = {}) {
  return Error{code, std::move(message), std::move(pointer), {}};
}

inline Warning make_warning(std::string message, std::string pointer = {}) {
  return Warning{std::move(message), std::move(pointer), {}};
}

// One constructor per exit code, so that no file needs its own `bad(...)` or `usage(...)`.
inline Error bad_input_error(std::string message, std::string pointer = {}) {
  return make_error(ErrorCode::kBadInput, std::move(message), std::move(pointer));
}
inline Error usage_error(std::string message, std::string pointer = {}) {
  return make_error(ErrorCode::kUsage, std::move(message), std::move(pointer));
}
inline Error io_error(std::string message, std::string pointer = {}) {
  return make_error(ErrorCode::kIo, std::move(message), std::move(pointer));
}
inline Error unsupported_error(std::string message, std::string pointer = {}) {
  return make_error(ErrorCode::kUnsupported, std::move(message), std::move(pointer));
}
inline Error internal_error(std::string message, std::string pointer = {}) {
  return make_error(ErrorCode::kInternal, std::move(message), std::move(pointer));
}

// The error with `file` set (when it is not set yet): for errors from reading another file.
inline Error in_file(Error error, const std::string& file) {
  if (error.file.empty()) error.file = file;
  return error;
}

// Wraps an Error so that `return Unexpected(err);` reads like std::unexpected.
struct Unexpected {
  Error error;
  explicit Unexpected(Error e) : error(std::move(e)) {}
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}         // NOLINT: implicit like std::expected
  Result(Unexpected u) : state_(std::move(u.error)) {}  // NOLINT
  Result(Error e) : state_(std::move(e)) {}             // NOLINT

  bool has_value() const { return state_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & { return std::get<0>(state_); }
  const T& value() const& { return std::get<0>(state_); }
  T&& value() && { return std::get<0>(std::move(state_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Unexpected u) : error_(std::move(u.error)), ok_(false) {}  // NOLINT
  Result(Error e) : error_(std::move(e)), ok_(false) {}             // NOLINT

  bool has_value() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace anim

// Propagates an error from an expression returning Result<...>; the usual early-return idiom.
#define ANIM_TRY(expr)                                      \
  do {                                                      \
    auto anim_try_result_ = (expr);                         \
    if (!anim_try_result_) return anim_try_result_.error(); \
  } while (0)

#define ANIM_TRY_CONCAT_INNER_(a, b) a##b
#define ANIM_TRY_CONCAT_(a, b) ANIM_TRY_CONCAT_INNER_(a, b)
// Declares `decl` from the value of an expression returning Result<T>, or returns its error:
//   ANIM_TRY_ASSIGN(Document doc, read(...));   ANIM_TRY_ASSIGN(const auto& clip, clips[i]);
// instead of `auto doc = read(...); if (!doc) return doc.error();` and `*doc` afterwards.
#define ANIM_TRY_ASSIGN(decl, expr) ANIM_TRY_ASSIGN_IMPL_(ANIM_TRY_CONCAT_(anim_try_value_, __LINE__), decl, expr)
// (tmp is a name and decl a declaration: neither can be parenthesised.)
// NOLINTBEGIN(bugprone-macro-parentheses)
#define ANIM_TRY_ASSIGN_IMPL_(tmp, decl, expr) \
  auto tmp = (expr);                           \
  if (!tmp) return tmp.error();                \
  decl = std::move(*tmp)
// NOLINTEND(bugprone-macro-parentheses)
