// Typed planar images: channel c of an Image<T> is one contiguous W*H plane, rows top to bottom.
// Planar storage matches the GPU buffers the operators dispatch on (one plane per z-slice).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "celkit/core/error.hpp"

namespace celkit {

template <typename T>
class Image {
public:
    Image() = default;
    Image(int width, int height, int channels, T fill = T{}) : width_(width), height_(height), channels_(channels)
    {
        if (width <= 0 || height <= 0 || channels < 1 || channels > 4)
            throw InvalidArgument("image size must be positive with 1-4 channels (got " + std::to_string(width) +
                                  "x" + std::to_string(height) + "x" + std::to_string(channels) + ")");
        data_.assign(static_cast<std::size_t>(width) * height * channels, fill);
    }

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    bool empty() const { return data_.empty(); }
    std::size_t plane_size() const { return static_cast<std::size_t>(width_) * height_; }

    std::span<T> plane(int c) { return {data_.data() + c * plane_size(), plane_size()}; }
    std::span<const T> plane(int c) const { return {data_.data() + c * plane_size(), plane_size()}; }
    std::span<T> data() { return data_; }
    std::span<const T> data() const { return data_; }

    T& at(int x, int y, int c = 0) { return data_[index(x, y, c)]; }
    const T& at(int x, int y, int c = 0) const { return data_[index(x, y, c)]; }

    // Clamp-to-edge read: the border rule of every filter in celkit.
    const T& clamped(int x, int y, int c = 0) const
    {
        x = x < 0 ? 0 : (x >= width_ ? width_ - 1 : x);
        y = y < 0 ? 0 : (y >= height_ ? height_ - 1 : y);
        return data_[index(x, y, c)];
    }

private:
    std::size_t index(int x, int y, int c) const
    {
        return (static_cast<std::size_t>(c) * height_ + y) * width_ + x;
    }

    int width_ = 0;
    int height_ = 0;
    int channels_ = 0;
    std::vector<T> data_;
};

using ImageF = Image<float>;
using ImageU8 = Image<std::uint8_t>;
using ImageU16 = Image<std::uint16_t>;
using ImageI32 = Image<std::int32_t>;

}  // namespace celkit
