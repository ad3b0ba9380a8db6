#pragma once
// Error types shared by every module.
// Invalid configuration throws ConfigError (the message names file, line and field);
// recoverable failures (a subprocess, a parse) travel as tl::expected<T, Failure>.
#include <stdexcept>
#include <string>

#include <tl/expected.hpp>

#include "numerics/error.hpp"

namespace graincal {

// A classified failure of a simulation or a parse. `kind` is one short word a report can
// group by; `message` is for people.
struct Failure {
  // not_run: the run never started or was cut short from outside (Ctrl-C, a scheduler that
  // refused the job): nothing of the deck's, so, like a timeout, a rerun tries it again.
  enum class Kind { engine_error, lost_atoms, timeout, nan, crashed, parse, io, not_run };
  Kind kind;
  std::string message;
};

std::string to_string(Failure::Kind kind);

template <class T>
using Expected = tl::expected<T, Failure>;

inline tl::unexpected<Failure> fail(Failure::Kind kind, std::string message) {
  return tl::unexpected<Failure>(Failure{kind, std::move(message)});
}

}  // namespace graincal
