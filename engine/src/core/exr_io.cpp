// OpenEXR codec on tinyexr 1.0.1: single-part scanline images with 1-4 channels of any pixel type,
// returned as 32-bit floats; written as FLOAT channels with lossless ZIP compression.
#include <tinyexr.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numeric>
#include <optional>
#include <string_view>

#include "codecs.hpp"

namespace celkit::io::detail {
namespace {

class HeaderGuard {
public:
    HeaderGuard() { InitEXRHeader(&header); }
    ~HeaderGuard() { FreeEXRHeader(&header); }
    HeaderGuard(const HeaderGuard&) = delete;
    HeaderGuard& operator=(const HeaderGuard&) = delete;
    EXRHeader header;
};

// tinyexr frees (without clearing) the image itself when decoding fails, so only a successful load
// may be freed here.
class ImageGuard {
public:
    ImageGuard() { InitEXRImage(&image); }
    ~ImageGuard()
    {
        if (loaded) FreeEXRImage(&image);
    }
    ImageGuard(const ImageGuard&) = delete;
    ImageGuard& operator=(const ImageGuard&) = delete;
    EXRImage image;
    bool loaded = false;
};

std::string take_message(const char* err)
{
    std::string message = err != nullptr ? err : "unknown error";
    if (err != nullptr) FreeEXRErrorMessage(err);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    return message;
}

std::int64_t read_le(const unsigned char* p, int bytes)
{
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
    return bytes == 4 ? static_cast<std::int32_t>(static_cast<std::uint32_t>(v)) : static_cast<std::int64_t>(v);
}

// tinyexr 1.0.1 asserts (aborts the process) on a "type" attribute that is unknown or disagrees with
// the version's tiled flag (found by fuzzing). celkit reads single-part scanline images (the flags are
// checked before): the only valid type is "scanlineimage". Walks the header's attributes (name\0
// type\0 size value) up to its end; a malformed list is left to tinyexr, which reports it.
void check_type_attribute(const std::string& name, std::span<const unsigned char> bytes)
{
    std::size_t p = 8;  // after the magic number and the version
    auto text = [&](std::size_t& at) -> std::optional<std::string_view> {
        const std::size_t start = at;
        while (at < bytes.size() && bytes[at] != 0) ++at;
        if (at >= bytes.size()) return std::nullopt;
        return std::string_view(reinterpret_cast<const char*>(bytes.data()) + start, at++ - start);
    };
    while (p < bytes.size()) {
        const auto attribute = text(p);
        if (!attribute || attribute->empty()) return;  // the end of the header, or malformed
        const auto type = text(p);
        if (!type || p + 4 > bytes.size()) return;
        const std::int64_t size = read_le(bytes.data() + p, 4);
        p += 4;
        if (size < 0 || static_cast<std::uint64_t>(size) > bytes.size() - p) return;
        if (*attribute == "type") {
            std::string_view value(reinterpret_cast<const char*>(bytes.data()) + p, static_cast<std::size_t>(size));
            while (!value.empty() && value.back() == '\0') value.remove_suffix(1);
            if (value != "scanlineimage")
                throw IoError(name + ": EXR part type '" + std::string(value.substr(0, 32)) +
                              "' is not supported (scanline images only)");
        }
        p += static_cast<std::size_t>(size);
    }
}

// tinyexr 1.0.1 allocates the whole image before it looks at the chunks, and for uncompressed files
// indexes rows by chunk number trusting chunkCount (a heap overflow when it exceeds the height).
// Checking the offset table and chunk headers first turns truncated or lying files into a clean error
// before anything is allocated.
void check_chunks(const std::string& name, const EXRHeader& h, std::span<const unsigned char> bytes, int height)
{
    const auto corrupt = [&](const std::string& what) {
        return IoError(name + ": corrupt or truncated EXR file (" + what + ")");
    };
    int lines_per_chunk = 1;
    if (h.compression_type == TINYEXR_COMPRESSIONTYPE_ZIP) lines_per_chunk = 16;
    if (h.compression_type == TINYEXR_COMPRESSIONTYPE_PIZ) lines_per_chunk = 32;
    const std::size_t chunks = static_cast<std::size_t>((height + lines_per_chunk - 1) / lines_per_chunk);
    if (h.chunk_count > 0 && static_cast<std::size_t>(h.chunk_count) != chunks)
        throw corrupt("chunkCount does not match the image height");

    const std::size_t table = std::size_t{8} + h.header_len;
    if (table > bytes.size() || (bytes.size() - table) / 8 < chunks) throw corrupt("offset table cut short");

    std::size_t pixel_bytes = 0;
    for (int c = 0; c < h.num_channels; ++c) pixel_bytes += h.channels[c].pixel_type == TINYEXR_PIXELTYPE_HALF ? 2 : 4;
    const std::size_t width = static_cast<std::size_t>(h.data_window.max_x - h.data_window.min_x) + 1;

    for (std::size_t i = 0; i < chunks; ++i) {
        const auto offset = static_cast<std::uint64_t>(read_le(bytes.data() + table + 8 * i, 8));
        if (offset == 0) continue;  // tinyexr rebuilds missing offsets from the chunks themselves
        if (offset > bytes.size() - 8) throw corrupt("chunk offset past the end of the file");
        const std::int64_t line = read_le(bytes.data() + offset, 4) - h.data_window.min_y;
        const std::int64_t length = read_le(bytes.data() + offset + 4, 4);
        if (line < 0 || line >= height) throw corrupt("chunk for a row outside the data window");
        if (length <= 0 || static_cast<std::uint64_t>(length) > bytes.size() - 8 - offset)
            throw corrupt("chunk data cut short");
        if (h.compression_type == TINYEXR_COMPRESSIONTYPE_NONE &&
            static_cast<std::size_t>(length) < width * pixel_bytes)
            throw corrupt("uncompressed chunk shorter than a scanline");
    }
}

// Where each file channel goes: R,G,B,A (and Y,A) are reordered to celkit's order, anything else keeps
// the file's (alphabetical) order.
std::vector<int> channel_order(const std::vector<std::string>& names)
{
    const int n = static_cast<int>(names.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    static constexpr std::array<const char*, 5> known = {"Y", "R", "G", "B", "A"};
    std::vector<int> rank(n);
    bool has_y = false, has_rgb = false;
    for (int c = 0; c < n; ++c) {
        const auto it = std::find_if(known.begin(), known.end(), [&](const char* k) { return names[c] == k; });
        if (it == known.end()) return order;
        rank[c] = static_cast<int>(it - known.begin());
        has_y = has_y || rank[c] == 0;
        has_rgb = has_rgb || (rank[c] >= 1 && rank[c] <= 3);
    }
    if (has_y && has_rgb) return order;  // Y mixed with colour has no celkit layout
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank[a] < rank[b]; });
    return order;
}

// The chromaticities attribute: 8 little-endian floats (red, green, blue, white; x then y each).
constexpr const char* kChromaticities = "chromaticities";

}  // namespace

ExrChannels decode_exr_channels(const std::string& name, std::span<const unsigned char> bytes, int max_channels)
{
    EXRVersion version{};
    if (ParseEXRVersionFromMemory(&version, bytes.data(), bytes.size()) != TINYEXR_SUCCESS)
        throw IoError(name + ": corrupt or truncated EXR file (bad magic number or version)");
    if (version.multipart) throw IoError(name + ": multi-part EXR files are not supported");
    if (version.non_image) throw IoError(name + ": deep EXR files are not supported");
    if (version.tiled) throw IoError(name + ": tiled EXR files are not supported (scanline images only)");
    check_type_attribute(name, bytes);

    HeaderGuard guard;
    EXRHeader& h = guard.header;
    const char* err = nullptr;
    if (ParseEXRHeaderFromMemory(&h, &version, bytes.data(), bytes.size(), &err) != TINYEXR_SUCCESS)
        throw IoError(name + ": corrupt or truncated EXR header (" + take_message(err) + ")");
    if (h.num_channels < 1 || h.num_channels > max_channels)
        throw IoError(name + ": EXR file has " + std::to_string(h.num_channels) + " channels; celkit reads 1-" +
                      std::to_string(max_channels) + (max_channels == 4 ? " (a layered file: read_exr_channels)" : ""));
    for (int c = 0; c < h.num_channels; ++c) {
        if (h.channels[c].x_sampling != 1 || h.channels[c].y_sampling != 1)
            throw IoError(name + ": EXR channel '" + h.channels[c].name + "' is subsampled (not supported)");
        if (h.pixel_types[c] < TINYEXR_PIXELTYPE_UINT || h.pixel_types[c] > TINYEXR_PIXELTYPE_FLOAT)
            throw IoError(name + ": EXR channel '" + h.channels[c].name + "' has an unknown pixel type");
    }
    const std::int64_t width = std::int64_t{h.data_window.max_x} - h.data_window.min_x + 1;
    const std::int64_t height = std::int64_t{h.data_window.max_y} - h.data_window.min_y + 1;
    check_dimensions(name, width, height);
    check_chunks(name, h, bytes, static_cast<int>(height));

    // tinyexr converts HALF to FLOAT itself; UINT must be requested as UINT and is converted below.
    for (int c = 0; c < h.num_channels; ++c)
        if (h.pixel_types[c] == TINYEXR_PIXELTYPE_HALF) h.requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;

    ImageGuard loaded;
    // tinyexr frees a half-decoded image on failure but sets num_channels only on success, so without
    // this the channel planes of a corrupt file would leak.
    loaded.image.num_channels = h.num_channels;
    if (LoadEXRImageFromMemory(&loaded.image, &h, bytes.data(), bytes.size(), &err) != TINYEXR_SUCCESS)
        throw IoError(name + ": corrupt or truncated EXR file (" + take_message(err) + ")");
    loaded.loaded = true;
    const EXRImage& img = loaded.image;
    if (img.images == nullptr || img.width != width || img.height != height || img.num_channels != h.num_channels)
        throw IoError(name + ": EXR decoder returned an unexpected image layout");

    ExrChannels result;
    result.width = img.width, result.height = img.height;
    result.planes.resize(static_cast<std::size_t>(img.num_channels));
    for (int c = 0; c < img.num_channels; ++c) {
        result.names.emplace_back(h.channels[c].name);
        std::vector<float>& plane = result.planes[static_cast<std::size_t>(c)];
        plane.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
        if (h.requested_pixel_types[c] == TINYEXR_PIXELTYPE_UINT) {
            const auto* samples = reinterpret_cast<const std::uint32_t*>(img.images[c]);
            std::transform(samples, samples + plane.size(), plane.begin(),
                           [](std::uint32_t v) { return static_cast<float>(v); });
        } else {
            std::memcpy(plane.data(), img.images[c], plane.size() * sizeof(float));
        }
    }
    for (int i = 0; i < h.num_custom_attributes; ++i) {
        const EXRAttribute& at = h.custom_attributes[i];
        if (std::strcmp(at.name, kChromaticities) == 0 && std::strcmp(at.type, kChromaticities) == 0 &&
            at.size == 32 && at.value != nullptr) {
            std::array<float, 8> c{};
            std::memcpy(c.data(), at.value, sizeof c);
            result.chromaticities = c;
        }
    }
    return result;
}

LoadedImage decode_exr(const std::string& name, std::span<const unsigned char> bytes)
{
    const ExrChannels channels = decode_exr_channels(name, bytes, 4);
    const int n = static_cast<int>(channels.planes.size());
    LoadedImage result{ImageF(channels.width, channels.height, n), 32, FileFormat::exr};
    const std::vector<int> order = channel_order(channels.names);
    for (int c = 0; c < n; ++c) {
        const std::vector<float>& from = channels.planes[static_cast<std::size_t>(order[c])];
        std::copy(from.begin(), from.end(), result.pixels.plane(c).begin());
    }
    return result;
}

std::vector<unsigned char> encode_exr_channels(const std::string& name, int width, int height,
                                               const std::vector<const float*>& planes,
                                               const std::vector<std::string>& names,
                                               const std::optional<std::array<float, 8>>& chromaticities)
{
    // EXR readers expect the channels sorted by name.
    const int n = static_cast<int>(planes.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return names[a] < names[b]; });
    std::vector<EXRChannelInfo> infos(n);
    std::vector<int> pixel_types(n, TINYEXR_PIXELTYPE_FLOAT);
    std::vector<int> requested_types(n, TINYEXR_PIXELTYPE_FLOAT);
    std::vector<unsigned char*> data(n);
    for (int c = 0; c < n; ++c) {
        const std::string& channel = names[order[c]];
        if (channel.empty() || channel.size() >= sizeof infos[c].name)
            throw InvalidArgument(name + ": EXR channel name '" + channel + "' is empty or too long");
        if (c > 0 && channel == names[order[c - 1]]) throw InvalidArgument(name + ": two EXR channels named " + channel);
        std::strncpy(infos[c].name, channel.c_str(), sizeof infos[c].name - 1);
        // tinyexr's EXRImage has no const member; it only reads the planes it is given.
        data[c] = reinterpret_cast<unsigned char*>(const_cast<float*>(planes[order[c]]));
    }

    // Only the fields tinyexr's writer reads are filled; the header is never passed to FreeEXRHeader.
    EXRHeader header;
    InitEXRHeader(&header);
    header.num_channels = n;
    header.channels = infos.data();
    header.pixel_types = pixel_types.data();
    header.requested_pixel_types = requested_types.data();
    header.compression_type = TINYEXR_COMPRESSIONTYPE_ZIP;
    EXRAttribute chroma{};
    std::array<float, 8> chroma_value{};
    if (chromaticities) {
        chroma_value = *chromaticities;
        std::strncpy(chroma.name, kChromaticities, sizeof chroma.name - 1);
        std::strncpy(chroma.type, kChromaticities, sizeof chroma.type - 1);
        chroma.value = reinterpret_cast<unsigned char*>(chroma_value.data());
        chroma.size = static_cast<int>(sizeof chroma_value);
        header.num_custom_attributes = 1;
        header.custom_attributes = &chroma;
    }

    EXRImage exr;
    InitEXRImage(&exr);
    exr.num_channels = n;
    exr.width = width;
    exr.height = height;
    exr.images = data.data();

    unsigned char* memory = nullptr;
    const char* err = nullptr;
    const std::size_t size = SaveEXRImageToMemory(&exr, &header, &memory, &err);
    const std::unique_ptr<unsigned char, decltype(&std::free)> owned(memory, &std::free);
    if (size == 0 || memory == nullptr)
        throw IoError(name + ": tinyexr could not encode the EXR (" + take_message(err) + ")");
    return {memory, memory + size};
}

std::vector<unsigned char> encode_exr(const std::string& name, const ImageF& image, bool colour)
{
    static const std::vector<std::string> layouts[] = {{"Y"}, {"R", "G"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
    std::vector<const float*> planes;
    for (int c = 0; c < image.channels(); ++c) planes.push_back(image.plane(c).data());
    return encode_exr_channels(name, image.width(), image.height(), planes, layouts[image.channels() - 1],
                               colour ? std::optional(kRec709Chromaticities) : std::nullopt);
}

}  // namespace celkit::io::detail
