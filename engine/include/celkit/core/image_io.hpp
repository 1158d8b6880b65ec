// Image files: PNG/JPEG (8/16-bit, grey/grey+alpha/RGB/RGBA) read with stb_image, PNG written with
// stb_image_write (8-bit) or libpng (16-bit, which stb cannot write), float images as OpenEXR (tinyexr)
// and PFM. Every write goes through write_file_atomic: a failure never leaves a partial file.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "celkit/core/image.hpp"

namespace celkit::io {

enum class FileFormat { png, jpeg, exr, pfm };

// Format from the file extension (case-insensitive: .png, .jpg/.jpeg, .exr, .pfm); IoError otherwise.
FileFormat format_from_path(const std::filesystem::path& path);

struct LoadedImage {
    ImageF pixels;      // PNG/JPEG: values / (2^bit_depth - 1), in [0,1]; EXR/PFM: the stored floats
    int bit_depth = 0;  // 8 or 16 for PNG/JPEG, 32 for EXR/PFM
    FileFormat format = FileFormat::png;
};

// Reads any supported file; IoError naming the file for missing, unreadable, corrupt or unsupported data.
LoadedImage read_image(const std::filesystem::path& path);
// The same from bytes in memory that must hold `format` (`name` for messages): read_image's decoder.
LoadedImage decode_image(const std::string& name, std::span<const unsigned char> bytes, FileFormat format);
// The pixels in linear light (core/color_space.hpp): PNG/JPEG colour channels decoded from sRGB, alpha
// and EXR/PFM values as stored.
ImageF linear_pixels(const LoadedImage& image);

// PNG from [0,1] floats (clamped, rounded to nearest), 1-4 channels, bit_depth 8 or 16.
void write_png(const std::filesystem::path& path, const ImageF& image, int bit_depth = 8);
// OpenEXR, 32-bit float channels: 1 channel "Y", 2 "R,G", 3 "R,G,B", 4 "R,G,B,A". colour: a scene-linear
// colour image, with the Rec.709 chromaticities attribute (kRec709Chromaticities) stated.
void write_exr(const std::filesystem::path& path, const ImageF& image, bool colour = false);
// Multi-layer OpenEXR (one part; channels named "layer.channel" as compositing tools expect:
// color.R, normals.X, ...). Each layer is an image with one name per channel; all of one size.
struct ExrLayer {
    std::string name;                   // e.g. "color"
    const ImageF* image = nullptr;      // its channels
    std::vector<std::string> channels;  // one name per channel, e.g. {"R", "G", "B", "A"}
};
// The chromaticities attribute of Rec.709 / sRGB primaries with a D65 white point (red, green, blue,
// white; x then y each), which write_exr_layers states.
inline constexpr std::array<float, 8> kRec709Chromaticities = {0.64f, 0.33f, 0.30f, 0.60f,
                                                                0.15f, 0.06f, 0.3127f, 0.3290f};
// Writes every layer's channels as 32-bit float (ZIP) channels "NAME.CHANNEL", sorted by name, with the
// Rec.709 chromaticities attribute; atomic like every write. InvalidArgument for layers of different
// sizes, a channel-name count that does not match its image, or two channels of one full name.
void write_exr_layers(const std::filesystem::path& path, const std::vector<ExrLayer>& layers);

// Every channel of an EXR file by name (in the file's order, up to 256), e.g. to read a layered file back.
struct ExrChannels {
    int width = 0, height = 0;
    std::vector<std::string> names;
    std::vector<std::vector<float>> planes;  // one row-major plane per channel
    std::optional<std::array<float, 8>> chromaticities;
    // The plane of a channel ("normals.X"); IoError naming the file's channels when it has none.
    std::span<const float> plane(const std::string& name) const;
};
ExrChannels read_exr_channels(const std::filesystem::path& path);
// The same from the bytes of an EXR file (`name` for messages): read_exr_channels's decoder.
ExrChannels decode_exr_channels(const std::string& name, std::span<const unsigned char> bytes);

// PFM (little-endian), 1 channel ("Pf") or 3 channels ("PF"); other channel counts are an IoError.
void write_pfm(const std::filesystem::path& path, const ImageF& image);
// Dispatches on the extension; JPEG output is refused (lossy formats are input only).
void write_image(const std::filesystem::path& path, const ImageF& image, int png_bit_depth = 8);

// Writes bytes to a temporary file next to `path` (.NAME.tmp-PID-XXXXXXXX), then renames it over
// `path`. Temporaries of `path` left by a process that no longer runs (killed mid-write) are removed.
void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes);

// Removes the files in `dir` named `prefix` + PID + "-..." whose process no longer runs on this host:
// what a killed writer left. Files of running processes (another writer at work) are kept.
void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix);

// Grey luminance in [0,1]: grey as is, RGB by Rec.709 weights (0.2126, 0.7152, 0.0722) on the stored
// values, an alpha channel composites the colour over white paper first.
ImageF to_luminance(const ImageF& image);

}  // namespace celkit::io
