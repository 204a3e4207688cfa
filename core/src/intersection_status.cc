#include "bb/core/intersection.h"

namespace bb {

std::string_view ToString(IntersectionStatus status) {
  switch (status) {
    case IntersectionStatus::kUpdated:
      return "updated";
    case IntersectionStatus::kUnchanged:
      return "unchanged";
    case IntersectionStatus::kEmpty:
      return "empty";
    case IntersectionStatus::kNonFinite:
      return "non-finite";
  }
  return "unknown";
}

}  // namespace bb
