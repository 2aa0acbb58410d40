// How a long op says how far it is: a callback the tool layer turns into a line on a terminal.
#pragma once

#include <cstddef>
#include <functional>

namespace anim {

// Called with the units done so far and the total (frames baked, targets solved), from the thread
// that runs the op, at most a few hundred times per op; an empty function reports nothing.
using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

}  // namespace anim
