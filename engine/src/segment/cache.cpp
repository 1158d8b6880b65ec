// Segmentation cache (segment/cache.hpp).
#include "celkit/segment/cache.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <string_view>
#include <vector>

#include "celkit/core/error.hpp"
#include "celkit/core/hash.hpp"
#include "celkit/core/image_io.hpp"

namespace celkit::segment {

namespace {

constexpr char kMagic[8] = {'C', 'E', 'L', 'K', 'S', 'E', 'G', '1'};

// Every parameter as text: a field added to SegmentParams without a line here would let an entry of
// other parameters be taken, so the sizes below stop the build until it is added (libstdc++ sizes).
std::string describe(const SegmentParams& p)
{
    std::string s;
    const auto num = [&](const char* name, double v) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s=%.9g;", name, v);
        s += buf;
    };
    num("sigma", p.sigma);
    for (float c : p.sigma_fit.candidates) num("fit.candidate", c);
    num("fit.min_response", p.sigma_fit.min_response), num("fit.line_contrast", p.sigma_fit.line_contrast);
    num("fit.quantile", p.sigma_fit.quantile), num("fit.min_measured", p.sigma_fit.min_measured);
    num("fit.fallback", p.sigma_fit.fallback);
    num("supersample", p.supersample), num("negative_threshold", p.negative_threshold);
    num("outline.min_contrast", p.outline.min_contrast), num("outline.min_dark_contrast", p.outline.min_dark_contrast);
    num("outline.min_area", p.outline.min_area), num("outline.zero_crossing_step", p.outline.zero_crossing_step);
    num("outline.authenticate", p.outline.authenticate);
    num("min_region_area", p.min_region_area);
    num("strokes.max_width", p.strokes.max_width), num("strokes.ink_gap", p.strokes.ink_gap);
    num("split.enabled", p.colour_split.enabled), num("split.edge_delta_e", p.colour_split.edge_delta_e);
    num("split.min_area", p.colour_split.min_area);
    num("classify.background_area", p.classify.background_area);
    num("classify.paper_from_border", p.classify.paper_from_border);
    const HomogeneityParams& h = p.classify.homogeneity;
    num("homogeneity.bin_width", h.bin_width), num("homogeneity.peak_mass", h.peak_mass);
    num("homogeneity.valley", h.valley), num("homogeneity.min_samples", h.min_samples);
    for (const auto& [id, c] : p.classify.overrides) num(c == RegionClass::foreground ? "fg" : "bg", id);
    num("colour.bandwidth", p.colour.bandwidth), num("colour.max_iterations", p.colour.max_iterations);
    return s;
}
static_assert(sizeof(SigmaFitParams) == 48 && sizeof(OutlineParams) == 20 && sizeof(StrokeCoreParams) == 8 &&
                  sizeof(ColourSplitParams) == 12 && sizeof(HomogeneityParams) == 16 && sizeof(ClassifyParams) == 72 &&
                  sizeof(MeanShiftParams) == 8 && sizeof(SegmentParams) == 192,
              "a segmentation parameter was added or changed: describe() must key it");

class Writer {
public:
    template <typename T>
    void put(const T& v)
    {
        const auto* p = reinterpret_cast<const char*>(&v);
        bytes_.insert(bytes_.end(), p, p + sizeof v);
    }
    template <typename T>
    void image(const Image<T>& im)
    {
        put(std::int32_t{im.width()}), put(std::int32_t{im.height()});
        const auto* p = reinterpret_cast<const char*>(im.data().data());
        bytes_.insert(bytes_.end(), p, p + im.data().size_bytes());
    }
    std::vector<char>& bytes() { return bytes_; }

private:
    std::vector<char> bytes_;
};

class Reader {
public:
    explicit Reader(std::span<const char> bytes) : bytes_(bytes) {}
    template <typename T>
    T get()
    {
        need(sizeof(T));
        T v;
        std::memcpy(&v, bytes_.data() + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    template <typename T>
    Image<T> image(int max_w, int max_h)
    {
        const int w = get<std::int32_t>(), h = get<std::int32_t>();
        if (w < 1 || h < 1 || w > max_w || h > max_h) throw InvalidArgument("an image of a bad size");
        need(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * sizeof(T));  // before allocating it
        Image<T> im(w, h, 1);
        std::memcpy(im.data().data(), bytes_.data() + at_, im.data().size_bytes());
        at_ += im.data().size_bytes();
        return im;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    void need(std::size_t n) const
    {
        if (bytes_.size() - at_ < n) throw InvalidArgument("truncated");
    }
    std::span<const char> bytes_;
    std::size_t at_ = 0;
};

std::filesystem::path entry(const std::filesystem::path& dir, std::uint64_t key)
{
    char name[40];
    std::snprintf(name, sizeof name, "seg-%016llx.bin", static_cast<unsigned long long>(key));
    return dir / name;
}

}  // namespace

Segmentation decode_segmentation(std::span<const char> payload)
{
    Reader r(payload);
    Segmentation s;
    s.sigma = r.get<float>();
    s.supersample = r.get<std::int32_t>();
    if (s.supersample < 1 || s.supersample > 8) throw InvalidArgument("a bad supersampling factor");
    s.labels = r.image<std::int32_t>(1 << 20, 1 << 20);
    const int dw = s.labels.width() * s.supersample, dh = s.labels.height() * s.supersample;
    s.dense_labels = r.image<std::int32_t>(dw, dh);
    s.dense_outline = r.image<std::uint8_t>(dw, dh);
    if (s.dense_labels.width() != dw || s.dense_labels.height() != dh || s.dense_outline.width() != dw ||
        s.dense_outline.height() != dh)
        throw InvalidArgument("dense images not supersample x the labels' size");
    const auto regions = r.get<std::uint32_t>();
    if (regions > s.labels.plane_size()) throw InvalidArgument("more regions than pixels");
    const auto palette = r.get<std::uint32_t>();
    if (palette > regions + 1) throw InvalidArgument("more colours than regions");
    for (std::uint32_t i = 0; i < palette; ++i) s.palette.push_back({r.get<float>(), r.get<float>(), r.get<float>()});
    for (std::uint32_t i = 0; i < regions; ++i) {
        Region g;
        g.area = r.get<std::int32_t>();
        const auto c = r.get<std::uint8_t>();
        if (c > 1) throw InvalidArgument("a bad region class");
        g.region_class = static_cast<RegionClass>(c);
        g.cluster = r.get<std::int32_t>();
        if (g.cluster < 0 || static_cast<std::uint32_t>(g.cluster) >= std::max<std::uint32_t>(palette, 1))
            throw InvalidArgument("a region of no cluster");
        for (float& v : g.colour) v = r.get<float>();
        for (float& v : g.median) v = r.get<float>();
        const auto t = r.get<std::uint8_t>();
        if (t > 1) throw InvalidArgument("a bad texture flag");  // the encoding is canonical: 0 or 1
        g.textured = t != 0;
        s.regions.push_back(g);
    }
    if (!r.done()) throw InvalidArgument("bytes after the palette");
    for (const auto* im : {&s.labels, &s.dense_labels})
        for (const std::int32_t id : im->data())
            if (id < 0 || static_cast<std::uint32_t>(id) > regions)
                throw InvalidArgument("a label outside the regions");
    return s;
}

std::vector<char> encode_segmentation(const Segmentation& s)
{
    Writer w;
    w.put(s.sigma), w.put(std::int32_t{s.supersample});
    w.image(s.labels), w.image(s.dense_labels), w.image(s.dense_outline);
    w.put(static_cast<std::uint32_t>(s.regions.size())), w.put(static_cast<std::uint32_t>(s.palette.size()));
    for (const Lab& c : s.palette) w.put(c[0]), w.put(c[1]), w.put(c[2]);
    for (const Region& g : s.regions) {
        w.put(std::int32_t{g.area}), w.put(static_cast<std::uint8_t>(g.region_class)), w.put(std::int32_t{g.cluster});
        for (float v : g.colour) w.put(v);
        for (float v : g.median) w.put(v);
        w.put(static_cast<std::uint8_t>(g.textured));
    }
    return std::move(w.bytes());
}

std::uint64_t segmentation_key(const std::filesystem::path& image_file, const SegmentParams& params,
                               ops::Backend backend)
{
    std::uint64_t h = hash_bytes("celkit-segmentation-3 " CELKIT_VERSION_TEXT "\n");
    h = hash_bytes(describe(params), h);
    h = hash_bytes(backend == ops::Backend::gpu ? "\ngpu\n" : "\ncpu\n", h);
    return hash_file(image_file, h);
}

void save_segmentation(const std::filesystem::path& dir, std::uint64_t key, const Segmentation& s)
{
    const std::vector<char> payload = encode_segmentation(s);
    std::vector<char> file(kMagic, kMagic + sizeof kMagic);
    const std::uint64_t sum = hash_words(std::as_bytes(std::span(payload)));
    file.insert(file.end(), reinterpret_cast<const char*>(&key), reinterpret_cast<const char*>(&key) + 8);
    file.insert(file.end(), reinterpret_cast<const char*>(&sum), reinterpret_cast<const char*>(&sum) + 8);
    file.insert(file.end(), payload.begin(), payload.end());
    std::filesystem::create_directories(dir);
    io::write_file_atomic(entry(dir, key), std::as_bytes(std::span(file)));
}

std::optional<Segmentation> load_segmentation(const std::filesystem::path& dir, std::uint64_t key, std::string* problem)
{
    const std::filesystem::path file = entry(dir, key);
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    auto bad = [&](const std::string& why) -> std::optional<Segmentation> {
        if (problem) *problem = file.string() + ": " + why;
        return std::nullopt;
    };
    if (bytes.size() < 24 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        return bad("not a segmentation entry");
    std::uint64_t stored_key, sum;
    std::memcpy(&stored_key, bytes.data() + 8, 8);
    std::memcpy(&sum, bytes.data() + 16, 8);
    if (stored_key != key) return bad("the entry of another key");
    const std::span<const char> payload(bytes.data() + 24, bytes.size() - 24);
    if (hash_words(std::as_bytes(payload)) != sum) return bad("its checksum does not match (damaged)");
    try {
        Segmentation s = decode_segmentation(payload);
        s.times.push_back(
            {"cache", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
        return s;
    } catch (const std::exception& e) {
        return bad(std::string("inconsistent (") + e.what() + ")");
    }
}

Segmentation cached_segment(const std::filesystem::path& dir, const std::filesystem::path& image_file,
                            const ImageF& image, const SegmentParams& params, const ops::Exec& exec,
                            const Progress& progress, bool* hit, const std::function<void(const std::string&)>& warn)
{
    const std::uint64_t key = segmentation_key(image_file, params, exec.backend);
    std::string problem;
    if (std::optional<Segmentation> s = load_segmentation(dir, key, &problem)) {
        if (s->labels.width() == image.width() && s->labels.height() == image.height()) {
            if (hit) *hit = true;
            return std::move(*s);
        }
        problem = "the entry is not the image's size";
    }
    if (!problem.empty() && warn) warn("segmentation cache: " + problem + "; segmented again");
    if (hit) *hit = false;
    Segmentation s = segment(image, params, exec, progress);
    save_segmentation(dir, key, s);
    return s;
}

}  // namespace celkit::segment
