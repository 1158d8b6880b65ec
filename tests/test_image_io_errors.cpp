// Tests of celkit::io, continued: rejection of missing, empty, random, truncated and mismatched files,
// atomic writes that leave nothing behind on failure, and luminance.
#include "image_io_test_util.hpp"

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

// Found by fuzz_exr: a "type" attribute that tinyexr does not know made it assert (abort the process).
// The same with each part type celkit does not read, in an otherwise valid file.
TEST_F(ImageIo, ExrWithAnUnsupportedPartTypeIsAnIoError)
{
    const unsigned char crash[] = {0x76, 0x2f, 0x31, 0x01, 0x02, 0x61, 0xee, 0x43, 0x74, 0x79, 0x70, 0x65, 0x00, 0x8b, 0x6e, 0x00, 0x01, 0x00, 0x00, 0x00, 0x05, 0x64, 0x61, 0x68, 0x00, 0x66, 0x6c, 0x6e, 0x61, 0x74, 0x00, 0x04, 0x00, 0x00, 0x63, 0x68, 0x61, 0x6e, 0x6e, 0x65, 0x6c, 0x73, 0x64, 0x00, 0x6c, 0x6c, 0x74, 0x00, 0x13, 0x00, 0x00, 0x00, 0xf6, 0xff, 0x62, 0x72, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x2d, 0xff, 0xff};
    put_file(dir_ / "crash.exr", Bytes(std::begin(crash), std::end(crash)));
    io_error_of([&] { read_image(dir_ / "crash.exr"); }, "crash.exr");

    write_exr(dir_ / "plain.exr", ImageF(3, 2, 1, 0.5f));
    const Bytes exr = get_file(dir_ / "plain.exr");
    for (const std::string type : {"tiledimage", "deepscanline", "deeptile", "nonsense"}) {
        SCOPED_TRACE(type);
        // A "type" attribute inserted as the header's first: name, type name, size, value.
        Bytes with(exr.begin(), exr.begin() + 8);
        append(with, std::string("type") + '\0' + "string" + '\0');
        const auto n = static_cast<unsigned char>(type.size());
        with.insert(with.end(), {n, 0, 0, 0});
        append(with, type);
        with.insert(with.end(), exr.begin() + 8, exr.end());
        put_file(dir_ / "typed.exr", with);
        const std::string message = io_error_of([&] { read_image(dir_ / "typed.exr"); }, "typed.exr");
        EXPECT_NE(message.find("scanline images only"), std::string::npos) << message;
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
