// Shared by the celkit::io tests (test_image_io*.cpp): byte helpers, awkward floats and the fixture
// that gives each test a fresh directory.
#pragma once

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>
#include <sys/stat.h>
#include <tinyexr.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "celkit/core/image_io.hpp"

namespace fs = std::filesystem;
using celkit::ImageF;
using celkit::InvalidArgument;
using celkit::IoError;
using namespace celkit::io;

namespace celkit::test::io_util {

using Bytes = std::vector<unsigned char>;

inline void put_file(const fs::path& path, const Bytes& bytes)
{
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    ASSERT_TRUE(out.good()) << path;
}

inline Bytes get_file(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void append(Bytes& bytes, const std::string& text)
{
    bytes.insert(bytes.end(), text.begin(), text.end());
}

inline void append_float(Bytes& bytes, float v, bool big_endian)
{
    const auto bits = std::bit_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) {
        const int shift = big_endian ? 24 - 8 * i : 8 * i;
        bytes.push_back(static_cast<unsigned char>(bits >> shift));
    }
}

inline Bytes random_bytes(unsigned seed, std::size_t n)
{
    std::mt19937 engine(seed);
    Bytes bytes(n);
    for (auto& b : bytes) b = static_cast<unsigned char>(engine());
    return bytes;
}

inline bool bit_equal(const ImageF& a, const ImageF& b)
{
    return a.width() == b.width() && a.height() == b.height() && a.channels() == b.channels() &&
           std::memcmp(a.data().data(), b.data().data(), a.data().size_bytes()) == 0;
}

// Runs `f`, expects an IoError whose message names `file`, and returns the message.
template <typename F>
inline std::string io_error_of(F&& f, const fs::path& file)
{
    try {
        f();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "expected an IoError for " << file;
    return {};
}

}  // namespace celkit::test::io_util

using namespace celkit::test::io_util;

// Arbitrary floats that a lossy or clamping path would change: signs, huge, tiny, denormal, inf, NaN.
inline float awkward_float(int i)
{
    static const float values[] = {0.0f,
                                   -0.0f,
                                   1.0f,
                                   -1.5f,
                                   3.14159265f,
                                   1e30f,
                                   -7e-8f,
                                   65504.f,
                                   1e-40f,
                                   std::numeric_limits<float>::infinity(),
                                   std::numeric_limits<float>::quiet_NaN(),
                                   123456.789f};
    return values[i % 12] * (i % 5 == 4 ? -3.0f : 1.0f);
}

class ImageIo : public ::testing::Test {
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("celkit_io_" + std::string(info->test_suite_name()) + "_" + info->name() +
                                            "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::vector<std::string> dir_entries() const
    {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

    fs::path dir_;
};

