// libFuzzer target of the segmentation cache's entry decoder (segment/cache.hpp): whatever the bytes,
// decode_segmentation ends in a celkit::Error or a consistent segmentation (every label id within its
// regions: checked here too), never a crash, a hang, a huge allocation or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "celkit/core/error.hpp"
#include "celkit/segment/cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    try {
        const celkit::segment::Segmentation s =
            celkit::segment::decode_segmentation(std::span(reinterpret_cast<const char*>(data), size));
        for (const std::int32_t id : s.dense_labels.data())
            if (id < 0 || static_cast<std::size_t>(id) > s.regions.size()) std::abort();
        // What it decoded encodes back to the same bytes.
        const std::vector<char> again = celkit::segment::encode_segmentation(s);
        if (again.size() != size || !std::equal(again.begin(), again.end(), reinterpret_cast<const char*>(data))) std::abort();
    } catch (const celkit::Error&) {
    }
    return 0;
}
