#include "mpbench/backend/backend.hpp"

namespace mpb {

std::string_view to_string(BackEndStatus status) {
  switch (status) {
    case BackEndStatus::solved:
      return "solved";
    case BackEndStatus::infeasible:
      return "infeasible";
    case BackEndStatus::max_iterations:
      return "max_iterations";
    case BackEndStatus::constraint_violation:
      return "constraint_violation";
    case BackEndStatus::invalid_input:
      return "invalid_input";
    case BackEndStatus::crash:
      return "crash";
    case BackEndStatus::timeout:
      return "timeout";
    case BackEndStatus::protocol_error:
      return "protocol_error";
    case BackEndStatus::invalid_trajectory:
      return "invalid_trajectory";
  }
  return "crash";
}

}  // namespace mpb
