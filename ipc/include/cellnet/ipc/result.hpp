// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Errors a user can cause (a wrong segment, a dead cell, a bad request) as values with messages.

#include <string>
#include <utility>
#include <variant>

namespace cellnet::ipc {

/// What kind of thing went wrong, so that a caller can act on it (the CLI maps NO_SUCH_CELL to exit code 5).
enum class ErrorCode {
  NO_SUCH_CELL,      ///< no segment or no socket of that name, or nobody listening
  ALREADY_RUNNING,   ///< a live process owns the segment or the endpoint
  MISMATCH,          ///< magic, layout version or layout hash differ
  STALE,             ///< the creator of the segment is dead
  INVALID_ARGUMENT,  ///< a name or size the caller chose is not allowed
  PROTOCOL,          ///< the other side answered something that is not our protocol
  TIMEOUT,           ///< the other side did not answer in time
  PERMISSION_DENIED, ///< the file mode, or the server's check of the client's user, keeps this user out
  SYSTEM,            ///< a system call failed; the message names it and errno
};

/// One error, already phrased for the user.
struct Error {
  ErrorCode code = ErrorCode::SYSTEM;
  std::string message;
};

/// Either a value or an Error (std::expected is C++23; this is the part of it we need).
template <class T>
class [[nodiscard]] Result {
 public:
  /// A successful result.
  Result(T value)
      : state_(std::in_place_index<0>, std::move(value)) {}  // NOLINT(google-explicit-constructor)
  /// A failed result.
  Result(Error error)
      : state_(std::in_place_index<1>, std::move(error)) {}  // NOLINT(google-explicit-constructor)

  /// True when this holds a value.
  [[nodiscard]] bool ok() const noexcept { return state_.index() == 0; }
  /// True when this holds a value.
  explicit operator bool() const noexcept { return ok(); }
  /// The value; only when ok().
  [[nodiscard]] T& value() & { return std::get<0>(state_); }
  /// The value; only when ok().
  [[nodiscard]] const T& value() const& { return std::get<0>(state_); }
  /// The value, moved out; only when ok().
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(state_)); }
  /// The error; only when !ok().
  [[nodiscard]] const Error& error() const { return std::get<1>(state_); }
  /// Member access to the value.
  T* operator->() { return &value(); }
  /// Member access to the value.
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> state_;
};

/// Success without a value (Result<Done> for an operation that returns nothing but may fail).
struct Done {};

}  // namespace cellnet::ipc
