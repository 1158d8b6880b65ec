// Private interface between image_io.cpp and the codecs: each codec decodes a whole file already read
// into memory and encodes an image into memory; image_io.cpp owns file access and atomic writes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"

namespace celkit::io::detail {

// Limits applied to every decoded header before any pixel buffer is allocated, so that a lying
// header cannot make a reader allocate gigabytes: 65536 per side, 2^28 pixels in all.
inline constexpr std::int64_t max_dimension = 65536;
inline constexpr std::int64_t max_pixels = std::int64_t{1} << 28;

// Throws IoError("<name>: image size WxH exceeds ...") when a header asks for an unreasonable size.
void check_dimensions(const std::string& name, std::int64_t width, std::int64_t height);

// `name` is the file name used in error messages; `bytes` is the complete file.
LoadedImage decode_png_jpeg(const std::string& name, std::span<const unsigned char> bytes, FileFormat format);
LoadedImage decode_exr(const std::string& name, std::span<const unsigned char> bytes);
// Every channel of a single-part scanline EXR, in the file's order (up to max_channels).
ExrChannels decode_exr_channels(const std::string& name, std::span<const unsigned char> bytes, int max_channels);
LoadedImage decode_pfm(const std::string& name, std::span<const unsigned char> bytes);

// Encoders take a non-empty image whose channel count and bit depth the caller has validated.
std::vector<unsigned char> encode_png8(const std::string& name, const ImageF& image);
std::vector<unsigned char> encode_png16(const std::string& name, const ImageF& image);
// colour: state the Rec.709 chromaticities (a scene-linear colour image).
std::vector<unsigned char> encode_exr(const std::string& name, const ImageF& image, bool colour);
// FLOAT channels of one size, named (written sorted by name), with an optional chromaticities attribute.
std::vector<unsigned char> encode_exr_channels(const std::string& name, int width, int height,
                                               const std::vector<const float*>& planes,
                                               const std::vector<std::string>& names,
                                               const std::optional<std::array<float, 8>>& chromaticities);
std::vector<unsigned char> encode_pfm(const ImageF& image);

}  // namespace celkit::io::detail
