#include "bb/reports/listing.h"

#include <fmt/format.h>

#include <algorithm>

namespace bb {

std::string ListFirst(std::size_t count, const std::function<std::string(std::size_t)>& item) {
  std::string text;
  const std::size_t listed = std::min(count, kMaxListed);
  for (std::size_t i = 0; i < listed; ++i) {
    if (i > 0) text += ", ";
    text += item(i);
  }
  if (count > listed) text += fmt::format(" and {} more", count - listed);
  return text;
}

}  // namespace bb
