// The segmentation cache (segment/cache.hpp): an entry comes back exactly as it was saved; the key
// follows the image's bytes, the parameters and the backend; a damaged, truncated or foreign entry is
// refused with a reason, and cached_segment then segments again, warns and rewrites it. Also the FNV-1a
// values of core/hash.hpp against the published test vectors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "celkit/core/hash.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/segment/cache.hpp"
#include "cli_test_util.hpp"
#include "segment_cartoon.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

TEST(Hash, FnvTestVectors)
{
    EXPECT_EQ(hash_bytes(""), 0xcbf29ce484222325ull);
    EXPECT_EQ(hash_bytes("a"), 0xaf63dc4c8601ec8cull);
    EXPECT_EQ(hash_bytes("foobar"), 0x85944171f73967e8ull);
    EXPECT_EQ(hash_bytes("bar", hash_bytes("foo")), hash_bytes("foobar"));  // continues
    const std::string text(1000, 'x');
    EXPECT_NE(hash_words(std::as_bytes(std::span(text.data(), text.size()))),
              hash_words(std::as_bytes(std::span(text.data(), text.size() - 1))));
}

void expect_same(const segment::Segmentation& a, const segment::Segmentation& b)
{
    EXPECT_EQ(a.sigma, b.sigma);
    EXPECT_EQ(a.supersample, b.supersample);
    EXPECT_TRUE(
        std::equal(a.labels.data().begin(), a.labels.data().end(), b.labels.data().begin(), b.labels.data().end()));
    EXPECT_TRUE(std::equal(a.dense_labels.data().begin(), a.dense_labels.data().end(), b.dense_labels.data().begin(),
                           b.dense_labels.data().end()));
    EXPECT_TRUE(std::equal(a.dense_outline.data().begin(), a.dense_outline.data().end(), b.dense_outline.data().begin(),
                           b.dense_outline.data().end()));
    ASSERT_EQ(a.regions.size(), b.regions.size());
    for (std::size_t i = 0; i < a.regions.size(); ++i) {
        EXPECT_EQ(a.regions[i].area, b.regions[i].area);
        EXPECT_EQ(a.regions[i].region_class, b.regions[i].region_class);
        EXPECT_EQ(a.regions[i].cluster, b.regions[i].cluster);
        EXPECT_EQ(a.regions[i].colour, b.regions[i].colour);
        EXPECT_EQ(a.regions[i].median, b.regions[i].median);
        EXPECT_EQ(a.regions[i].textured, b.regions[i].textured);
    }
    EXPECT_EQ(a.palette, b.palette);
}

class SegmentCache : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = fresh_dir("celkit_segment_cache");
        sample::CartoonOptions o;
        o.width = 157, o.height = 113;  // not multiples of anything
        image_ = sample::make_cartoon(o, sample::default_cartoon_shapes()).image;
        io::write_png(dir_ / "cartoon.png", image_);
        image_ = io::read_image(dir_ / "cartoon.png").pixels;  // what the commands segment
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
    ImageF image_;
};

TEST_F(SegmentCache, AnEntryComesBackExactly)
{
    const segment::Segmentation fresh = segment::segment(image_, {}, ops::Exec::cpu());
    bool hit = true;
    const segment::Segmentation first =
        segment::cached_segment(dir_ / "cache", dir_ / "cartoon.png", image_, {}, ops::Exec::cpu(), {}, &hit);
    EXPECT_FALSE(hit);
    expect_same(first, fresh);
    const segment::Segmentation second =
        segment::cached_segment(dir_ / "cache", dir_ / "cartoon.png", image_, {}, ops::Exec::cpu(), {}, &hit);
    EXPECT_TRUE(hit);
    expect_same(second, fresh);
    ASSERT_EQ(second.times.size(), 1u);
    EXPECT_EQ(second.times[0].name, "cache");
}

TEST_F(SegmentCache, TheKeyFollowsBytesParametersAndBackend)
{
    const fs::path png = dir_ / "cartoon.png";
    const std::uint64_t base = segment::segmentation_key(png, {}, ops::Backend::cpu);
    EXPECT_EQ(segment::segmentation_key(png, {}, ops::Backend::cpu), base);
    segment::SegmentParams p;
    p.colour.bandwidth = 9.0f;
    EXPECT_NE(segment::segmentation_key(png, p, ops::Backend::cpu), base);
    p = {};
    p.classify.overrides[3] = segment::RegionClass::foreground;
    EXPECT_NE(segment::segmentation_key(png, p, ops::Backend::cpu), base);
    EXPECT_NE(segment::segmentation_key(png, {}, ops::Backend::gpu), base);
    ImageF other = image_;
    other.at(5, 5, 0) = 1.0f - other.at(5, 5, 0);
    io::write_png(dir_ / "other.png", other);
    EXPECT_NE(segment::segmentation_key(dir_ / "other.png", {}, ops::Backend::cpu), base);
}

// The payload's encoding is canonical: what decodes encodes back to the same bytes, so a flag byte
// other than 0 or 1 is refused (fuzz_segcache found a texture flag of 0x8c that decoded as true).
TEST_F(SegmentCache, APayloadDecodesOnlyFromItsCanonicalBytes)
{
    const segment::Segmentation fresh = segment::segment(image_, {}, ops::Exec::cpu());
    std::vector<char> bytes = segment::encode_segmentation(fresh);
    ASSERT_FALSE(fresh.regions.empty());
    expect_same(segment::decode_segmentation(bytes), fresh);
    ASSERT_EQ(bytes.back(), fresh.regions.back().textured ? 1 : 0);  // the last region's texture flag
    bytes.back() = 2;
    try {
        (void)segment::decode_segmentation(bytes);
        ADD_FAILURE() << "a texture flag of 2 decoded";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("texture flag"), std::string::npos) << e.what();
    }
}

TEST_F(SegmentCache, DamagedEntriesAreRefusedAndRedone)
{
    const fs::path png = dir_ / "cartoon.png", cache = dir_ / "cache";
    const segment::Segmentation fresh = segment::segment(image_, {}, ops::Exec::cpu());
    const std::uint64_t key = segment::segmentation_key(png, {}, ops::Backend::cpu);
    segment::save_segmentation(cache, key, fresh);
    fs::path file;
    for (const auto& e : fs::directory_iterator(cache)) file = e.path();
    const std::uintmax_t size = fs::file_size(file);
    const auto damage = [&](auto&& edit) {
        segment::save_segmentation(cache, key, fresh);
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        edit(f);
    };
    std::string problem;
    // A flipped byte in the labels.
    damage([&](std::fstream& f) {
        f.seekp(static_cast<std::streamoff>(size / 2));
        f.put('\x7f');
    });
    EXPECT_FALSE(segment::load_segmentation(cache, key, &problem));
    EXPECT_NE(problem.find("checksum"), std::string::npos) << problem;
    // Truncated.
    segment::save_segmentation(cache, key, fresh);
    fs::resize_file(file, size - 100);
    problem.clear();
    EXPECT_FALSE(segment::load_segmentation(cache, key, &problem));
    EXPECT_FALSE(problem.empty());
    // Not an entry at all.
    std::ofstream(file, std::ios::trunc) << "hello";
    problem.clear();
    EXPECT_FALSE(segment::load_segmentation(cache, key, &problem));
    EXPECT_NE(problem.find("not a segmentation entry"), std::string::npos) << problem;
    // cached_segment segments again, warns once and rewrites the entry.
    std::vector<std::string> warnings;
    bool hit = true;
    const segment::Segmentation redone = segment::cached_segment(cache, png, image_, {}, ops::Exec::cpu(), {}, &hit,
                                                                 [&](const std::string& w) { warnings.push_back(w); });
    EXPECT_FALSE(hit);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(file.filename().string()), std::string::npos) << warnings[0];
    expect_same(redone, fresh);
    ASSERT_TRUE(segment::load_segmentation(cache, key));
    // No entry: nothing to report.
    problem.clear();
    EXPECT_FALSE(segment::load_segmentation(dir_ / "nowhere", key, &problem));
    EXPECT_TRUE(problem.empty());
}

}  // namespace
}  // namespace celkit::test
