// The breadth-first walk over 4-connected pixels that labelling, colour splitting and cuts share.
#pragma once

#include <cstddef>
#include <vector>

namespace celkit::segment {

// Grows `queue` (pixel indices of a w x h grid, the seeds) breadth-first: for each queued pixel p and
// each 4-neighbour q, take(p, q) decides whether q is queued (and marks it so it is not taken twice).
template <class Take>
void grow4(std::vector<int>& queue, int w, int h, Take&& take)
{
    for (std::size_t i = 0; i < queue.size(); ++i) {
        const int p = queue[i], x = p % w, y = p / w;
        if (x > 0 && take(p, p - 1)) queue.push_back(p - 1);
        if (x + 1 < w && take(p, p + 1)) queue.push_back(p + 1);
        if (y > 0 && take(p, p - w)) queue.push_back(p - w);
        if (y + 1 < h && take(p, p + w)) queue.push_back(p + w);
    }
}

}  // namespace celkit::segment
