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
// empty when the error is not about one place in the document.
struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
  std::string pointer;
};

inline Error make_error(ErrorCode code, std::string message, std::string pointer = {}) {
  return Error{code, std::move(message), std::move(pointer)};
}

// Wraps an Error so that `return Unexpected(err);` reads like std::unexpected.
struct Unexpected {
  Error error;
  explicit Unexpected(Error e) : error(std::move(e)) {}
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}  // NOLINT: implicit like std::expected
  Result(Unexpected u) : state_(std::move(u.error)) {}  // NOLINT
  Result(Error e) : state_(std::move(e)) {}  // NOLINT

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
  Result(Error e) : error_(std::move(e)), ok_(false) {}  // NOLINT

  bool has_value() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace anim

// Propagates an error from an expression returning Result<...>; the usual early-return idiom.
#define ANIM_TRY(expr)                                  \
  do {                                                  \
    auto anim_try_result_ = (expr);                     \
    if (!anim_try_result_) return anim_try_result_.error(); \
  } while (0)
