// libFuzzer targets of the image decoders (core/image_io.hpp decode_image, read_image's decoder):
// CELKIT_FUZZ_FORMAT picks PNG or JPEG (stb_image), EXR (tinyexr; also decode_exr_channels, the layered
// reader) or PFM (the io::FileFormat value).
#include <cstddef>
#include <cstdint>
#include <span>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/pixel_budget.hpp"

namespace {

const celkit::io::FileFormat kFormat = static_cast<celkit::io::FileFormat>(CELKIT_FUZZ_FORMAT);

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    celkit::set_max_pixels(std::int64_t{1} << 22);  // 4 Mpx: a fuzzed header may not exhaust memory
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    try {
        const celkit::io::LoadedImage img = celkit::io::decode_image("fuzz", std::span(data, size), kFormat);
        if (img.pixels.empty()) __builtin_trap();  // a decoder's success is an image
    } catch (const celkit::Error&) {
    }
    if (kFormat == celkit::io::FileFormat::exr) {  // the layered reader: any channel count, by name
        try {
            const celkit::io::ExrChannels c = celkit::io::decode_exr_channels("fuzz", std::span(data, size));
            if (c.planes.empty() || c.planes.size() != c.names.size()) __builtin_trap();
        } catch (const celkit::Error&) {
        }
    }
    return 0;
}
