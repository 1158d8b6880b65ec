// Tests of celkit::io: exact round trips for every writable format and channel count, hand-made files
// for byte order and row orientation, rejection of corrupt input, atomic writes, and luminance.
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

namespace {

using Bytes = std::vector<unsigned char>;

void put_file(const fs::path& path, const Bytes& bytes)
{
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    ASSERT_TRUE(out.good()) << path;
}

Bytes get_file(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void append(Bytes& bytes, const std::string& text)
{
    bytes.insert(bytes.end(), text.begin(), text.end());
}

void append_float(Bytes& bytes, float v, bool big_endian)
{
    const auto bits = std::bit_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) {
        const int shift = big_endian ? 24 - 8 * i : 8 * i;
        bytes.push_back(static_cast<unsigned char>(bits >> shift));
    }
}

Bytes random_bytes(unsigned seed, std::size_t n)
{
    std::mt19937 engine(seed);
    Bytes bytes(n);
    for (auto& b : bytes) b = static_cast<unsigned char>(engine());
    return bytes;
}

bool bit_equal(const ImageF& a, const ImageF& b)
{
    return a.width() == b.width() && a.height() == b.height() && a.channels() == b.channels() &&
           std::memcmp(a.data().data(), b.data().data(), a.data().size_bytes()) == 0;
}

// Runs `f`, expects an IoError whose message names `file`, and returns the message.
template <typename F>
std::string io_error_of(F&& f, const fs::path& file)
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

// Arbitrary floats that a lossy or clamping path would change: signs, huge, tiny, denormal, inf, NaN.
float awkward_float(int i)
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

TEST_F(ImageIo, FormatFromPathIsCaseInsensitive)
{
    EXPECT_EQ(format_from_path("a/b.png"), FileFormat::png);
    EXPECT_EQ(format_from_path("x.PNG"), FileFormat::png);
    EXPECT_EQ(format_from_path("x.jpg"), FileFormat::jpeg);
    EXPECT_EQ(format_from_path("x.JPEG"), FileFormat::jpeg);
    EXPECT_EQ(format_from_path("x.Exr"), FileFormat::exr);
    EXPECT_EQ(format_from_path("x.pfm"), FileFormat::pfm);
    const std::string message = io_error_of([] { format_from_path("scan.tif"); }, "scan.tif");
    EXPECT_NE(message.find(".png"), std::string::npos) << message;
    io_error_of([] { format_from_path("noextension"); }, "noextension");
}

TEST_F(ImageIo, Png8BitRoundTripIsExactForAllChannelCounts)
{
    for (int channels = 1; channels <= 4; ++channels) {
        SCOPED_TRACE(channels);
        ImageF image(7, 5, channels);
        for (int c = 0; c < channels; ++c)
            for (int y = 0; y < 5; ++y)
                for (int x = 0; x < 7; ++x)
                    image.at(x, y, c) = static_cast<float>((x * 37 + y * 101 + c * 53) % 256) / 255.0f;
        image.at(0, 0, 0) = 1.0f;
        const fs::path path = dir_ / ("c" + std::to_string(channels) + ".png");
        write_png(path, image);
        const LoadedImage loaded = read_image(path);
        EXPECT_EQ(loaded.bit_depth, 8);
        EXPECT_EQ(loaded.format, FileFormat::png);
        ASSERT_EQ(loaded.pixels.channels(), channels);
        ASSERT_EQ(loaded.pixels.width(), 7);
        ASSERT_EQ(loaded.pixels.height(), 5);
        for (std::size_t i = 0; i < image.data().size(); ++i)
            ASSERT_NEAR(loaded.pixels.data()[i], image.data()[i], 1e-6) << "sample " << i;
    }
}

TEST_F(ImageIo, Png16BitRoundTripIsExactForAllChannelCounts)
{
    for (int channels = 1; channels <= 4; ++channels) {
        SCOPED_TRACE(channels);
        ImageF image(9, 4, channels);
        for (int c = 0; c < channels; ++c)
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 9; ++x)
                    image.at(x, y, c) = static_cast<float>((x * 7919 + y * 104729 + c * 1299709) % 65536) / 65535.0f;
        image.at(1, 0, 0) = 1.0f;
        image.at(2, 0, 0) = 0.0f;
        const fs::path path = dir_ / ("c" + std::to_string(channels) + ".png");
        write_png(path, image, 16);
        const LoadedImage loaded = read_image(path);
        EXPECT_EQ(loaded.bit_depth, 16);
        ASSERT_EQ(loaded.pixels.channels(), channels);
        for (std::size_t i = 0; i < image.data().size(); ++i)
            ASSERT_NEAR(loaded.pixels.data()[i], image.data()[i], 1e-7) << "sample " << i;
    }
}

TEST_F(ImageIo, PngWriteClampsRoundsAndZeroesNan)
{
    ImageF image(6, 1, 1);
    const float in[] = {-0.5f,          1.5f,           std::numeric_limits<float>::quiet_NaN(),
                        10.4f / 255.0f, 10.6f / 255.0f, std::numeric_limits<float>::infinity()};
    const float expected[] = {0.0f, 1.0f, 0.0f, 10.0f / 255.0f, 11.0f / 255.0f, 1.0f};
    std::copy(std::begin(in), std::end(in), image.data().begin());
    write_png(dir_ / "clamp.png", image);
    const LoadedImage loaded = read_image(dir_ / "clamp.png");
    for (int x = 0; x < 6; ++x) EXPECT_NEAR(loaded.pixels.at(x, 0), expected[x], 1e-6) << "x=" << x;
}

TEST_F(ImageIo, WritesRejectBadArguments)
{
    const ImageF image(2, 2, 3, 0.5f);
    EXPECT_THROW(write_png(dir_ / "a.png", image, 12), InvalidArgument);
    EXPECT_THROW(write_png(dir_ / "a.png", ImageF{}), InvalidArgument);
    EXPECT_THROW(write_exr(dir_ / "a.exr", ImageF{}), InvalidArgument);
    EXPECT_THROW(write_pfm(dir_ / "a.pfm", ImageF{}), InvalidArgument);
    EXPECT_THROW(write_image(dir_ / "a.png", ImageF{}), InvalidArgument);
    EXPECT_THROW(to_luminance(ImageF{}), InvalidArgument);
    EXPECT_TRUE(dir_entries().empty());
}

TEST_F(ImageIo, WriteImageDispatchesOnExtension)
{
    ImageF image(3, 2, 3);
    for (std::size_t i = 0; i < image.data().size(); ++i) image.data()[i] = static_cast<float>(i) / 65535.0f;
    write_image(dir_ / "a.png", image, 16);
    EXPECT_EQ(read_image(dir_ / "a.png").bit_depth, 16);
    write_image(dir_ / "a.exr", image);
    EXPECT_EQ(read_image(dir_ / "a.exr").format, FileFormat::exr);
    write_image(dir_ / "a.pfm", image);
    EXPECT_EQ(read_image(dir_ / "a.pfm").format, FileFormat::pfm);
    const std::string message = io_error_of([&] { write_image(dir_ / "a.jpg", image); }, "a.jpg");
    EXPECT_NE(message.find("JPEG output not supported"), std::string::npos) << message;
    io_error_of([&] { write_image(dir_ / "a.bmp", image); }, "a.bmp");
    EXPECT_EQ(dir_entries(), (std::vector<std::string>{"a.exr", "a.pfm", "a.png"}));
}

TEST_F(ImageIo, ExrRoundTripIsBitExactForAllChannelCounts)
{
    for (int channels = 1; channels <= 4; ++channels) {
        SCOPED_TRACE(channels);
        ImageF image(5, 19, channels);  // 19 rows: more than one 16-line ZIP chunk, the last one short
        for (std::size_t i = 0; i < image.data().size(); ++i)
            image.data()[i] = awkward_float(static_cast<int>(i)) + static_cast<float>(i % 7);
        const fs::path path = dir_ / (std::string("c") += std::to_string(channels) + ".exr");
        write_exr(path, image);
        const LoadedImage loaded = read_image(path);
        EXPECT_EQ(loaded.bit_depth, 32);
        EXPECT_EQ(loaded.format, FileFormat::exr);
        EXPECT_TRUE(bit_equal(loaded.pixels, image));
    }
}

TEST_F(ImageIo, ExrStoresChannelsUnderSortedNames)
{
    write_exr(dir_ / "rgba.exr", ImageF(2, 2, 4, 0.25f));
    EXRVersion version{};
    ASSERT_EQ(ParseEXRVersionFromFile(&version, (dir_ / "rgba.exr").c_str()), TINYEXR_SUCCESS);
    EXRHeader header;
    InitEXRHeader(&header);
    const char* err = nullptr;
    ASSERT_EQ(ParseEXRHeaderFromFile(&header, &version, (dir_ / "rgba.exr").c_str(), &err), TINYEXR_SUCCESS);
    std::string names;
    for (int c = 0; c < header.num_channels; ++c) names += header.channels[c].name;
    EXPECT_EQ(names, "ABGR");
    EXPECT_EQ(header.pixel_types[0], TINYEXR_PIXELTYPE_FLOAT);
    FreeEXRHeader(&header);
}

TEST_F(ImageIo, ExrHalfChannelsAreReadAsFloats)
{
    // A Y+A file in HALF, made with tinyexr directly: read back as grey+alpha in that order.
    std::vector<float> y = {0.5f, -2.0f, 1024.0f, 0.125f}, a = {1.0f, 0.0f, 0.25f, 0.75f};
    EXRChannelInfo infos[2] = {};
    std::strcpy(infos[0].name, "A");
    std::strcpy(infos[1].name, "Y");
    int pixel_types[2] = {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT};
    int stored_types[2] = {TINYEXR_PIXELTYPE_HALF, TINYEXR_PIXELTYPE_HALF};
    unsigned char* planes[2] = {reinterpret_cast<unsigned char*>(a.data()), reinterpret_cast<unsigned char*>(y.data())};
    EXRHeader header;
    InitEXRHeader(&header);
    header.num_channels = 2;
    header.channels = infos;
    header.pixel_types = pixel_types;
    header.requested_pixel_types = stored_types;
    header.compression_type = TINYEXR_COMPRESSIONTYPE_NONE;
    EXRImage exr;
    InitEXRImage(&exr);
    exr.num_channels = 2;
    exr.width = 2;
    exr.height = 2;
    exr.images = planes;
    const char* err = nullptr;
    ASSERT_EQ(SaveEXRImageToFile(&exr, &header, (dir_ / "half.exr").c_str(), &err), TINYEXR_SUCCESS);

    const LoadedImage loaded = read_image(dir_ / "half.exr");
    ASSERT_EQ(loaded.pixels.channels(), 2);
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(loaded.pixels.plane(0)[i], y[i]) << i;
        EXPECT_EQ(loaded.pixels.plane(1)[i], a[i]) << i;
    }
}

TEST_F(ImageIo, PfmRoundTripIsBitExact)
{
    for (int channels : {1, 3}) {
        SCOPED_TRACE(channels);
        ImageF image(4, 3, channels);
        for (std::size_t i = 0; i < image.data().size(); ++i) image.data()[i] = awkward_float(static_cast<int>(i));
        const fs::path path = dir_ / ("c" + std::to_string(channels) + ".pfm");
        write_pfm(path, image);
        const LoadedImage loaded = read_image(path);
        EXPECT_EQ(loaded.bit_depth, 32);
        EXPECT_EQ(loaded.format, FileFormat::pfm);
        EXPECT_TRUE(bit_equal(loaded.pixels, image));
    }
}

TEST_F(ImageIo, PfmRefusesTwoAndFourChannels)
{
    io_error_of([&] { write_pfm(dir_ / "ga.pfm", ImageF(2, 2, 2)); }, "ga.pfm");
    io_error_of([&] { write_pfm(dir_ / "rgba.pfm", ImageF(2, 2, 4)); }, "rgba.pfm");
    EXPECT_TRUE(dir_entries().empty());
}

TEST_F(ImageIo, HandMadeBigEndianPfmIsReadBottomRowFirst)
{
    Bytes grey;
    append(grey, "Pf\n2 2\n1.0\n");
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) append_float(grey, v, true);
    put_file(dir_ / "be.pfm", grey);
    const ImageF g = read_image(dir_ / "be.pfm").pixels;
    ASSERT_EQ(g.channels(), 1);
    EXPECT_EQ(g.at(0, 1), 1.0f);  // first row in the file is the bottom row
    EXPECT_EQ(g.at(1, 1), 2.0f);
    EXPECT_EQ(g.at(0, 0), 3.0f);
    EXPECT_EQ(g.at(1, 0), 4.0f);

    Bytes rgb;
    append(rgb, "PF 1\t2 2.5\n");  // any whitespace between fields; only the sign of the scale counts
    for (float v : {1.0f, 2.0f, 3.0f, -4.0f, -5.0f, -6.0f}) append_float(rgb, v, true);
    put_file(dir_ / "be3.pfm", rgb);
    const ImageF c = read_image(dir_ / "be3.pfm").pixels;
    ASSERT_EQ(c.channels(), 3);
    EXPECT_EQ(c.at(0, 1, 0), 1.0f);
    EXPECT_EQ(c.at(0, 1, 2), 3.0f);
    EXPECT_EQ(c.at(0, 0, 0), -4.0f);
    EXPECT_EQ(c.at(0, 0, 2), -6.0f);
}

TEST_F(ImageIo, HandMadeLittleEndianPfmIsReadBottomRowFirst)
{
    Bytes grey;
    append(grey, "Pf\r\n1 2\r\n-1.0\r\n");
    for (float v : {7.0f, 8.0f}) append_float(grey, v, false);
    put_file(dir_ / "le.pfm", grey);
    const ImageF g = read_image(dir_ / "le.pfm").pixels;
    EXPECT_EQ(g.at(0, 1), 7.0f);
    EXPECT_EQ(g.at(0, 0), 8.0f);
}

TEST_F(ImageIo, JpegIsReadAsEightBit)
{
    const std::vector<unsigned char> grey(16 * 8, 128);
    Bytes jpeg;
    const auto sink = [](void* context, void* data, int size) {
        auto* out = static_cast<Bytes*>(context);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    ASSERT_NE(stbi_write_jpg_to_func(sink, &jpeg, 16, 8, 1, grey.data(), 95), 0);
    put_file(dir_ / "grey.jpg", jpeg);
    const LoadedImage loaded = read_image(dir_ / "grey.jpg");
    EXPECT_EQ(loaded.format, FileFormat::jpeg);
    EXPECT_EQ(loaded.bit_depth, 8);
    // stb_image_write always stores YCbCr, so even a grey input comes back as three channels.
    ASSERT_EQ(loaded.pixels.channels(), 3);
    ASSERT_EQ(loaded.pixels.width(), 16);
    ASSERT_EQ(loaded.pixels.height(), 8);
    for (float v : loaded.pixels.data()) ASSERT_NEAR(v, 128.0f / 255.0f, 2.0f / 255.0f);
}

TEST_F(ImageIo, MissingFileAndUnknownExtensionAreIoErrors)
{
    const std::string missing = io_error_of([&] { read_image(dir_ / "absent.png"); }, "absent.png");
    EXPECT_NE(missing.find("no such file"), std::string::npos) << missing;
    put_file(dir_ / "image.tiff", {1, 2, 3});
    const std::string unknown = io_error_of([&] { read_image(dir_ / "image.tiff"); }, "image.tiff");
    EXPECT_NE(unknown.find(".exr"), std::string::npos) << unknown;
    io_error_of([&] { read_image(dir_); }, dir_);  // no extension
}

TEST_F(ImageIo, EmptyAndRandomFilesAreIoErrors)
{
    for (const char* ext : {".png", ".jpg", ".exr", ".pfm"}) {
        SCOPED_TRACE(ext);
        put_file(dir_ / (std::string("empty") + ext), {});
        io_error_of([&] { read_image(dir_ / (std::string("empty") + ext)); }, std::string("empty") + ext);
        put_file(dir_ / (std::string("noise") + ext), random_bytes(7, 3000));
        io_error_of([&] { read_image(dir_ / (std::string("noise") + ext)); }, std::string("noise") + ext);
    }
}

TEST_F(ImageIo, RandomDataAfterAValidMagicNumberIsAnIoError)
{
    const std::pair<const char*, Bytes> magics[] = {
        {"m.png", {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}},
        {"m.jpg", {0xff, 0xd8, 0xff}},
        {"m.exr", {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0}},
        {"m.pfm", {'P', 'F', '\n'}},
    };
    for (const auto& [file, magic] : magics) {
        for (unsigned seed = 0; seed < 20; ++seed) {
            SCOPED_TRACE(std::string(file) + " seed " + std::to_string(seed));
            Bytes bytes = magic;
            const Bytes noise = random_bytes(seed, 64 + 97 * seed);
            bytes.insert(bytes.end(), noise.begin(), noise.end());
            put_file(dir_ / file, bytes);
            io_error_of([&] { read_image(dir_ / file); }, file);
        }
    }
}

TEST_F(ImageIo, TruncatedFilesAreIoErrors)
{
    ImageF image(40, 37, 4);
    for (std::size_t i = 0; i < image.data().size(); ++i)
        image.data()[i] = static_cast<float>((i * 2654435761u) % 1000) / 999.0f;
    write_png(dir_ / "full.png", image);
    write_exr(dir_ / "full.exr", image);
    const Bytes png = get_file(dir_ / "full.png");
    put_file(dir_ / "half.png", Bytes(png.begin(), png.begin() + static_cast<long>(png.size() / 2)));
    io_error_of([&] { read_image(dir_ / "half.png"); }, "half.png");

    // Every cut of the EXR, in steps, including inside the header, the offset table and the chunks.
    const Bytes exr = get_file(dir_ / "full.exr");
    for (std::size_t cut = 1; cut < exr.size(); cut += 1 + cut / 8) {
        SCOPED_TRACE(cut);
        put_file(dir_ / "cut.exr", Bytes(exr.begin(), exr.begin() + static_cast<long>(cut)));
        io_error_of([&] { read_image(dir_ / "cut.exr"); }, "cut.exr");
    }
}

TEST_F(ImageIo, PfmWithBadHeadersIsAnIoError)
{
    const std::pair<std::string, std::size_t> cases[] = {
        {"PF\n100000000 100000000\n-1.0\n", 64},        // absurd size
        {"PF\n65536 65536\n-1.0\n", 64},                // each side allowed, total pixels not
        {"PF\n99999999999999999999999 1\n-1.0\n", 12},  // would overflow a 64-bit integer
        {"Pf\n4 4\n-1.0\n", 15 * 4},                    // header promises 16 floats, file has 15
        {"Pf\n4 4\n-1.0\n", 17 * 4},                    // or 17
        {"Pf\n0 4\n-1.0\n", 0},                         // zero width
        {"Pf\n-4 4\n-1.0\n", 64},                       // negative width
        {"Pf\nfour 4\n-1.0\n", 64},                     // not a number
        {"Pf\n4 4\n0.0\n", 64},                         // zero scale has no byte order
        {"Pf\n4 4\nnan\n", 64},                         // nor has NaN
        {"Pf\n4 4\n-1.0", 0},                           // no whitespace after the scale
        {"Pf 4 4", 0},                                  // header cut short
        {"PX\n4 4\n-1.0\n", 64},                        // bad magic
    };
    for (const auto& [header, data_bytes] : cases) {
        SCOPED_TRACE(header);
        Bytes bytes;
        append(bytes, header);
        bytes.resize(bytes.size() + data_bytes, 0);
        put_file(dir_ / "bad.pfm", bytes);
        io_error_of([&] { read_image(dir_ / "bad.pfm"); }, "bad.pfm");
    }
}

TEST_F(ImageIo, ContentMustMatchTheExtension)
{
    write_png(dir_ / "real.png", ImageF(2, 2, 1));
    fs::copy_file(dir_ / "real.png", dir_ / "fake.exr");
    const std::string message = io_error_of([&] { read_image(dir_ / "fake.exr"); }, "fake.exr");
    EXPECT_NE(message.find("PNG"), std::string::npos) << message;
    fs::copy_file(dir_ / "real.png", dir_ / "fake.jpg");
    io_error_of([&] { read_image(dir_ / "fake.jpg"); }, "fake.jpg");
}

TEST_F(ImageIo, WriteIntoMissingDirectoryCreatesNothing)
{
    io_error_of([&] { write_png(dir_ / "missing" / "out.png", ImageF(2, 2, 1)); }, "out.png");
    io_error_of([&] { write_exr(dir_ / "missing" / "out.exr", ImageF(2, 2, 1)); }, "out.exr");
    EXPECT_FALSE(fs::exists(dir_ / "missing"));
    EXPECT_TRUE(dir_entries().empty());
}

TEST_F(ImageIo, FailedWriteLeavesTheOldFileIntact)
{
    const fs::path path = dir_ / "keep.pfm";
    write_pfm(path, ImageF(3, 2, 1, 0.5f));
    const Bytes before = get_file(path);
    io_error_of([&] { write_pfm(path, ImageF(3, 2, 2, 0.25f)); }, "keep.pfm");
    EXPECT_EQ(get_file(path), before);
    EXPECT_EQ(dir_entries(), std::vector<std::string>{"keep.pfm"});
}

TEST_F(ImageIo, FailedRenameRemovesTheTemporaryFile)
{
    // A non-empty directory at the target makes the final rename fail after the data was written.
    fs::create_directories(dir_ / "target.png" / "inside");
    io_error_of([&] { write_png(dir_ / "target.png", ImageF(2, 2, 3)); }, "target.png");
    EXPECT_EQ(dir_entries(), std::vector<std::string>{"target.png"});
    EXPECT_TRUE(fs::is_directory(dir_ / "target.png" / "inside"));
}

TEST_F(ImageIo, AtomicWriteReplacesContentKeepsModeAndLeavesNoTemporaries)
{
    const fs::path path = dir_ / "data.bin";
    const std::byte first[] = {std::byte{1}, std::byte{2}, std::byte{3}};
    write_file_atomic(path, first);
    ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
    const std::byte second[] = {std::byte{9}, std::byte{8}};
    write_file_atomic(path, second);
    EXPECT_EQ(get_file(path), (Bytes{9, 8}));
    struct stat info {};
    ASSERT_EQ(::stat(path.c_str(), &info), 0);
    EXPECT_EQ(info.st_mode & 07777, 0640u);
    write_file_atomic(path, std::span<const std::byte>{});  // empty files are valid too
    EXPECT_TRUE(get_file(path).empty());
    EXPECT_EQ(dir_entries(), std::vector<std::string>{"data.bin"});
}

TEST_F(ImageIo, LuminanceMatchesHandComputedValues)
{
    ImageF grey(2, 1, 1);
    grey.at(0, 0) = 0.25f;
    grey.at(1, 0) = 0.75f;
    const ImageF g = to_luminance(grey);
    ASSERT_EQ(g.channels(), 1);
    EXPECT_EQ(g.at(0, 0), 0.25f);
    EXPECT_EQ(g.at(1, 0), 0.75f);

    ImageF grey_alpha(3, 1, 2);
    const float ga[3][2] = {{0.2f, 0.5f}, {0.8f, 0.0f}, {0.3f, 1.0f}};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 2; ++c) grey_alpha.at(x, 0, c) = ga[x][c];
    const ImageF l2 = to_luminance(grey_alpha);
    EXPECT_NEAR(l2.at(0, 0), 0.6f, 1e-6);  // half-transparent 0.2 over white
    EXPECT_NEAR(l2.at(1, 0), 1.0f, 1e-6);  // fully transparent: paper
    EXPECT_NEAR(l2.at(2, 0), 0.3f, 1e-6);

    ImageF rgb(4, 1, 3);
    const float colours[4][3] = {{1, 0, 0}, {0, 1, 0}, {0.5f, 0.5f, 0.5f}, {0.2f, 0.4f, 0.6f}};
    for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 3; ++c) rgb.at(x, 0, c) = colours[x][c];
    const ImageF l3 = to_luminance(rgb);
    EXPECT_NEAR(l3.at(0, 0), 0.2126f, 1e-6);
    EXPECT_NEAR(l3.at(1, 0), 0.7152f, 1e-6);
    EXPECT_NEAR(l3.at(2, 0), 0.5f, 1e-6);
    EXPECT_NEAR(l3.at(3, 0), 0.2126f * 0.2f + 0.7152f * 0.4f + 0.0722f * 0.6f, 1e-6);  // 0.37192

    ImageF rgba(3, 1, 4);
    const float pixels[3][4] = {{0, 0, 0, 1}, {0, 0, 0, 0}, {1, 0, 0, 0.5f}};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 4; ++c) rgba.at(x, 0, c) = pixels[x][c];
    const ImageF l4 = to_luminance(rgba);
    EXPECT_NEAR(l4.at(0, 0), 0.0f, 1e-6);
    EXPECT_NEAR(l4.at(1, 0), 1.0f, 1e-6);
    EXPECT_NEAR(l4.at(2, 0), 0.2126f + 0.5f * (0.7152f + 0.0722f), 1e-6);  // (1, .5, .5) after compositing
}

}  // namespace
