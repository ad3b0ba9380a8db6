#include "core/engine_capability.hpp"

namespace graincal {

std::string to_string(EngineCapability capability) {
  switch (capability) {
    case EngineCapability::plastic_contacts: return "plastic contacts";
    case EngineCapability::multisphere_clumps: return "multisphere clumps";
    case EngineCapability::cohesion: return "cohesion";
  }
  return "unknown";
}

}  // namespace graincal
