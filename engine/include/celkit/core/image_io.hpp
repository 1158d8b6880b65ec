// Image files: PNG/JPEG (8/16-bit, grey/grey+alpha/RGB/RGBA) read with stb_image, PNG written with
// stb_image_write (8-bit) or libpng (16-bit, which stb cannot write), float images as OpenEXR (tinyexr)
// and PFM. Every write goes through write_file_atomic: a failure never leaves a partial file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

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

// PNG from [0,1] floats (clamped, rounded to nearest), 1-4 channels, bit_depth 8 or 16.
void write_png(const std::filesystem::path& path, const ImageF& image, int bit_depth = 8);
// OpenEXR, 32-bit float channels: 1 channel "Y", 2 "R,G", 3 "R,G,B", 4 "R,G,B,A".
void write_exr(const std::filesystem::path& path, const ImageF& image);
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
