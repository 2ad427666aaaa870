#pragma once
/// @file error.h
/// Typed errors. Each class maps to one exit code of the command line
/// (DESIGN §5): usage 2, bad input 3, numerical failure 4.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace lsmap {

/// Exit codes of the command line tools.
enum class ExitCode : int { ok = 0, usage = 2, bad_input = 3, numerical = 4 };

/// Base class of all lsmap errors.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  /// The process exit code this error maps to.
  virtual ExitCode exit_code() const noexcept = 0;
};

/// Wrong use of an API or command line (bad option value, missing argument).
class UsageError : public Error {
 public:
  using Error::Error;
  ExitCode exit_code() const noexcept override { return ExitCode::usage; }
};

/// Bad input data: unreadable or malformed file, index out of range, invalid mesh.
/// The message names the source (file), the element (line, face, vertex) and what was expected.
class InputError : public Error {
 public:
  using Error::Error;
  ExitCode exit_code() const noexcept override { return ExitCode::bad_input; }
};

/// A computation that would need more memory than the configured cap (a
/// Cholesky factor, a dense basis). Bad input for this machine, so exit code 3
/// like InputError; the message gives the estimate and the cap.
class ResourceError : public InputError {
 public:
  using InputError::InputError;
};

/// A numerical failure: matrix not positive definite, non-finite result, failed update.
class NumericalError : public Error {
 public:
  using Error::Error;
  ExitCode exit_code() const noexcept override { return ExitCode::numerical; }
};

/// Builds "source: element: message" (parts that are empty are left out), the
/// one format every error message of the project uses.
std::string error_message(const std::string& source, const std::string& element,
                          const std::string& message);

/// A byte count for messages: "512 B", "3.2 KiB", "31.2 GiB" (binary units, 3 significant digits).
std::string format_bytes(double bytes);

/// Throws InputError with error_message(source, element, message).
[[noreturn]] void throw_input_error(const std::string& source, const std::string& element,
                                    const std::string& message);

/// Whether `message` already names `source` ("source: ..." or "...: source: ...").
bool names_source(const std::string& message, const std::string& source);

/// Runs f() and returns what it returns; a NumericalError thrown by f that
/// does not name `source` yet (a solver's "CholeskySolver::factorize: ...")
/// is rethrown as NumericalError(error_message(source, "", what)), so that
/// every numerical failure says which mesh it concerns (issue 15).
/// @throws whatever f throws, NumericalError renamed as described.
template <class F>
decltype(auto) naming_numerical_errors(const std::string& source, F&& f) {
  try {
    return f();
  } catch (const NumericalError& e) {
    if (source.empty() || names_source(e.what(), source)) throw;
    throw NumericalError(error_message(source, "", e.what()));
  }
}

}  // namespace lsmap
