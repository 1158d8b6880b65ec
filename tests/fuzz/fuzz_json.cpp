// libFuzzer targets of the JSON loaders, through the functions the CLI uses: CELKIT_FUZZ_FORMAT picks
// scene (core/scene.hpp), composition (compose/composition.hpp) or selection (segment/select.hpp).
// Malformed input must end in a celkit::Error, never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "celkit/compose/composition.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/segment/select.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
#if CELKIT_FUZZ_FORMAT == 1
        const celkit::Scene s = celkit::parse_scene(text, "base");
        (void)celkit::scene_to_json(s);  // the writer must take whatever the reader accepted
#elif CELKIT_FUZZ_FORMAT == 2
        const celkit::compose::Composition c = celkit::compose::parse_composition(text, "base");
        (void)celkit::compose::composition_to_json(c);  // the writer must take whatever the reader accepted
#else
        (void)celkit::segment::parse_selection(text);
#endif
    } catch (const celkit::Error&) {
    }
    return 0;
}
