// PNG and JPEG codecs: stb_image decodes both (8 or 16 bits per sample), stb_image_write encodes 8-bit
// PNG and libpng encodes 16-bit PNG, which stb_image_write cannot. stb and libpng work on interleaved
// samples; celkit images are planar, so every path converts at the boundary.
#include <png.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>

#include "codecs.hpp"

namespace celkit::io::detail {
namespace {

struct StbFree {
    void operator()(void* pixels) const { stbi_image_free(pixels); }
};

// [0,1] float to an integer sample: clamped, NaN to 0, rounded to nearest.
template <typename T>
T quantise(float v, float max_value)
{
    if (!(v > 0.0f)) return 0;  // also catches NaN
    if (v >= 1.0f) return static_cast<T>(max_value);
    return static_cast<T>(std::lround(v * max_value));
}

template <typename T>
LoadedImage planar_from_interleaved(const T* samples, int width, int height, int channels, int bit_depth,
                                    FileFormat format)
{
    const float scale = 1.0f / static_cast<float>((1 << bit_depth) - 1);
    LoadedImage loaded{ImageF(width, height, channels), bit_depth, format};
    const std::size_t n = loaded.pixels.plane_size();
    for (int c = 0; c < channels; ++c) {
        auto plane = loaded.pixels.plane(c);
        for (std::size_t i = 0; i < n; ++i) plane[i] = static_cast<float>(samples[i * channels + c]) * scale;
    }
    return loaded;
}

// stb_image_write is C: an exception must not unwind through it, so a failed append is recorded.
struct StbSink {
    std::vector<unsigned char> bytes;
    bool failed = false;
};

void append_to_sink(void* context, void* data, int size)
{
    auto* sink = static_cast<StbSink*>(context);
    const auto* first = static_cast<const unsigned char*>(data);
    try {
        sink->bytes.insert(sink->bytes.end(), first, first + size);
    } catch (...) {
        sink->failed = true;
    }
}

// Everything the libpng writer needs, as plain data: run_libpng() longjmps on error, so its frame
// must not hold objects with destructors.
struct PngJob {
    png_bytep* rows;
    png_uint_32 width;
    png_uint_32 height;
    int color_type;
    std::vector<unsigned char>* out;
    char error[256];
};

void png_on_error(png_structp png, png_const_charp message)
{
    auto* job = static_cast<PngJob*>(png_get_error_ptr(png));
    std::snprintf(job->error, sizeof job->error, "%s", message);
    png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

void png_on_write(png_structp png, png_bytep data, std::size_t length)
{
    auto* job = static_cast<PngJob*>(png_get_io_ptr(png));
    bool appended = true;
    try {
        job->out->insert(job->out->end(), data, data + length);
    } catch (...) {
        appended = false;
    }
    // Outside the catch block: png_error longjmps and must not cross an active exception.
    if (!appended) png_error(png, "out of memory");
}

void png_on_flush(png_structp) {}

bool run_libpng(PngJob* job)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, job, png_on_error, png_on_warning);
    if (png == nullptr) {
        std::snprintf(job->error, sizeof job->error, "libpng could not create a write struct");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        std::snprintf(job->error, sizeof job->error, "libpng could not create an info struct");
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, job, png_on_write, png_on_flush);
    png_set_IHDR(png, info, job->width, job->height, 16, job->color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, job->rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

LoadedImage decode_png_jpeg(const std::string& name, std::span<const unsigned char> bytes, FileFormat format)
{
    const char* kind = format == FileFormat::png ? "PNG" : "JPEG";
    if (bytes.size() > static_cast<std::size_t>(INT_MAX))
        throw IoError(name + ": " + kind + " file too large (over 2 GiB)");
    const int length = static_cast<int>(bytes.size());

    // Header first, so the size limits apply before stb allocates anything for the pixels.
    int width = 0, height = 0, channels = 0;
    if (!stbi_info_from_memory(bytes.data(), length, &width, &height, &channels))
        throw IoError(name + ": corrupt or truncated " + kind + " file (" + stbi_failure_reason() + ")");
    check_dimensions(name, width, height);

    if (stbi_is_16_bit_from_memory(bytes.data(), length)) {
        std::unique_ptr<stbi_us, StbFree> pixels(
            stbi_load_16_from_memory(bytes.data(), length, &width, &height, &channels, 0));
        if (!pixels) throw IoError(name + ": corrupt or truncated " + kind + " file (" + stbi_failure_reason() + ")");
        return planar_from_interleaved(pixels.get(), width, height, channels, 16, format);
    }
    std::unique_ptr<stbi_uc, StbFree> pixels(
        stbi_load_from_memory(bytes.data(), length, &width, &height, &channels, 0));
    if (!pixels) throw IoError(name + ": corrupt or truncated " + kind + " file (" + stbi_failure_reason() + ")");
    return planar_from_interleaved(pixels.get(), width, height, channels, 8, format);
}

std::vector<unsigned char> encode_png8(const std::string& name, const ImageF& image)
{
    const int channels = image.channels();
    const std::size_t n = image.plane_size();
    std::vector<unsigned char> interleaved(n * channels);
    for (int c = 0; c < channels; ++c) {
        auto plane = image.plane(c);
        for (std::size_t i = 0; i < n; ++i) interleaved[i * channels + c] = quantise<unsigned char>(plane[i], 255.0f);
    }
    StbSink sink;
    if (!stbi_write_png_to_func(append_to_sink, &sink, image.width(), image.height(), channels, interleaved.data(),
                                image.width() * channels) ||
        sink.failed)
        throw IoError(name + ": stb_image_write could not encode the PNG");
    return std::move(sink.bytes);
}

std::vector<unsigned char> encode_png16(const std::string& name, const ImageF& image)
{
    static constexpr int color_types[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                          PNG_COLOR_TYPE_RGB_ALPHA};
    const int channels = image.channels();
    const std::size_t n = image.plane_size();
    // PNG stores 16-bit samples big-endian whatever the host order.
    std::vector<unsigned char> samples(n * channels * 2);
    for (int c = 0; c < channels; ++c) {
        auto plane = image.plane(c);
        for (std::size_t i = 0; i < n; ++i) {
            const auto v = quantise<std::uint16_t>(plane[i], 65535.0f);
            samples[(i * channels + c) * 2] = static_cast<unsigned char>(v >> 8);
            samples[(i * channels + c) * 2 + 1] = static_cast<unsigned char>(v & 0xff);
        }
    }
    const std::size_t row_bytes = static_cast<std::size_t>(image.width()) * channels * 2;
    std::vector<png_bytep> rows(image.height());
    for (int y = 0; y < image.height(); ++y) rows[y] = samples.data() + y * row_bytes;

    std::vector<unsigned char> out;
    PngJob job{rows.data(),
               static_cast<png_uint_32>(image.width()),
               static_cast<png_uint_32>(image.height()),
               color_types[channels - 1],
               &out,
               {}};
    if (!run_libpng(&job)) throw IoError(name + ": libpng could not encode the 16-bit PNG (" + job.error + ")");
    return out;
}

}  // namespace celkit::io::detail
