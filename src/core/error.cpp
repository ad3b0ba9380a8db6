#include "core/error.hpp"

namespace graincal {

std::string to_string(Failure::Kind kind) {
  switch (kind) {
    case Failure::Kind::engine_error: return "engine_error";
    case Failure::Kind::lost_atoms: return "lost_atoms";
    case Failure::Kind::timeout: return "timeout";
    case Failure::Kind::nan: return "nan";
    case Failure::Kind::crashed: return "crashed";
    case Failure::Kind::parse: return "parse";
    case Failure::Kind::io: return "io";
    case Failure::Kind::not_run: return "not_run";
  }
  return "unknown";
}

}  // namespace graincal
