// Warnings that name what they found (inconsistent steps, bound violations) name the first few
// and count the rest, the same way wherever they are printed or raised.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace bb {

// A warning names at most this many places.
inline constexpr std::size_t kMaxListed = 10;

// item(0), ..., item(min(count, kMaxListed) - 1) joined by ", ", then " and K more" when
// count exceeds kMaxListed ("t = 3, t = 7 and 12 more").
std::string ListFirst(std::size_t count, const std::function<std::string(std::size_t)>& item);

}  // namespace bb
