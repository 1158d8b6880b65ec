// Tests of celkit::io: exact round trips for every writable format and channel count, and hand-made files
// for byte order and row orientation (test_image_io_errors.cpp: corrupt input, atomic writes, luminance).
#include "image_io_test_util.hpp"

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
