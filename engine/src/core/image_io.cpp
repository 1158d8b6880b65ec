// Image file entry points: format choice by extension, whole-file reads with a content check before any
// codec runs, atomic writes (temporary file + rename), and luminance for line-art inputs. The codecs
// themselves live in png_io.cpp, exr_io.cpp and pfm_io.cpp.
#include "celkit/core/image_io.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <optional>
#include <random>
#include <string_view>
#include <system_error>

#include "celkit/core/color_space.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "codecs.hpp"

namespace celkit::io {
namespace {

std::string errno_text(int error)
{
    return std::generic_category().message(error);
}

// Callers pass errno straight in: `what` is a view, so building the arguments allocates nothing that
// could change errno before it is read.
[[noreturn]] void fail(const std::string& name, std::string_view what, int error)
{
    throw IoError(name + ": " + std::string(what) + " (" + errno_text(error) + ")");
}

const char* format_name(FileFormat format)
{
    switch (format) {
        case FileFormat::png:
            return "PNG";
        case FileFormat::jpeg:
            return "JPEG";
        case FileFormat::exr:
            return "EXR";
        case FileFormat::pfm:
            return "PFM";
    }
    return "unknown";
}

// Read side only; the write side is TempFile, which must also check close().
class UniqueFd {
public:
    explicit UniqueFd(int fd) : fd_(fd) {}
    ~UniqueFd()
    {
        if (fd_ >= 0) ::close(fd_);
    }
    UniqueFd(const UniqueFd&) = delete;
    UniqueFd& operator=(const UniqueFd&) = delete;
    int get() const { return fd_; }

private:
    int fd_;
};

std::vector<unsigned char> read_file(const std::filesystem::path& path)
{
    const std::string name = path.string();
    const UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        const int error = errno;
        if (error == ENOENT) throw IoError(name + ": no such file");
        fail(name, "cannot open", error);
    }
    struct stat info {};
    if (::fstat(fd.get(), &info) != 0) fail(name, "cannot stat", errno);
    if (S_ISDIR(info.st_mode)) throw IoError(name + ": is a directory, not an image file");

    // st_size is only a hint (pipes report 0, files may change); read until end of file.
    std::vector<unsigned char> bytes;
    bytes.reserve(S_ISREG(info.st_mode) ? static_cast<std::size_t>(info.st_size) : 0);
    unsigned char chunk[1 << 16];
    for (;;) {
        const ssize_t got = ::read(fd.get(), chunk, sizeof chunk);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) fail(name, "read failed", errno);
        if (got == 0) break;
        bytes.insert(bytes.end(), chunk, chunk + got);
    }
    if (bytes.empty()) throw IoError(name + ": empty file (0 bytes)");
    return bytes;
}

// What the first bytes say the file is, independent of its name.
std::optional<FileFormat> sniff_format(std::span<const unsigned char> b)
{
    static constexpr unsigned char png_magic[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (b.size() >= 8 && std::equal(png_magic, png_magic + 8, b.begin())) return FileFormat::png;
    if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return FileFormat::jpeg;
    if (b.size() >= 4 && b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01) return FileFormat::exr;
    if (b.size() >= 3 && b[0] == 'P' && (b[1] == 'F' || b[1] == 'f') &&
        (b[2] == ' ' || b[2] == '\t' || b[2] == '\n' || b[2] == '\r'))
        return FileFormat::pfm;
    return std::nullopt;
}

// ".NAME.tmp-": what write_file_atomic's temporaries of `target` start with, before the writer's PID.
std::string temp_prefix(const std::filesystem::path& target)
{
    std::string name = ".";
    name += target.filename().string().substr(0, 200);
    name += ".tmp-";
    return name;
}

// The temporary file of write_file_atomic; removed unless commit() renamed it into place.
class TempFile {
public:
    explicit TempFile(const std::filesystem::path& target)
    {
        const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
        thread_local std::mt19937_64 engine{std::random_device{}()};
        static constexpr char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
        // O_EXCL makes the name unique as mkstemp does, while mode 0666 lets the umask apply as it would
        // for a plain open (mkstemp forces 0600).
        int error = 0;
        for (int attempt = 0; attempt < 100; ++attempt) {
            std::string suffix(8, '0');
            for (char& c : suffix) c = digits[engine() % (sizeof digits - 1)];
            // The stem is shortened so that a long target name still leaves a valid (<= 255 byte) name.
            // Built by append: GCC 12 warns falsely (-Wrestrict, bug 105329) on "literal" + std::string&&.
            std::string name = temp_prefix(target);
            name += std::to_string(::getpid());
            name += '-';
            name += suffix;
            path_ = dir / name;
            fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            error = errno;
            if (fd_ >= 0 || error != EEXIST) break;
        }
        if (fd_ < 0) fail(target.string(), "cannot create a temporary file in '" + dir.string() + "'", error);
    }
    ~TempFile()
    {
        if (fd_ >= 0) ::close(fd_);
        if (!committed_) ::unlink(path_.c_str());
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    int fd() const { return fd_; }
    const std::filesystem::path& path() const { return path_; }
    int close()
    {
        const int rc = ::close(fd_);
        fd_ = -1;
        return rc;
    }
    void commit() { committed_ = true; }

private:
    std::filesystem::path path_;
    int fd_ = -1;
    bool committed_ = false;
};

void require_pixels(const std::filesystem::path& path, const ImageF& image)
{
    if (image.empty()) throw InvalidArgument(path.string() + ": cannot write an empty image");
}

}  // namespace

namespace detail {

void check_dimensions(const std::string& name, std::int64_t width, std::int64_t height)
{
    if (width <= 0 || height <= 0 || width > max_dimension || height > max_dimension || width * height > max_pixels)
        throw IoError(name + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is outside the supported range (1-" + std::to_string(max_dimension) + " per side, " +
                      std::to_string(max_pixels) + " pixels in all; corrupt header?)");
    check_pixel_budget(name, width, height);  // before decoding allocates
}

}  // namespace detail

FileFormat format_from_path(const std::filesystem::path& path)
{
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png") return FileFormat::png;
    if (ext == ".jpg" || ext == ".jpeg") return FileFormat::jpeg;
    if (ext == ".exr") return FileFormat::exr;
    if (ext == ".pfm") return FileFormat::pfm;
    throw IoError(path.string() + ": unsupported file extension '" + path.extension().string() +
                  "' (supported: .png, .jpg, .jpeg, .exr, .pfm)");
}

LoadedImage read_image(const std::filesystem::path& path)
{
    const FileFormat format = format_from_path(path);
    return decode_image(path.string(), read_file(path), format);
}

LoadedImage decode_image(const std::string& name, std::span<const unsigned char> bytes, FileFormat format)
{
    const std::optional<FileFormat> content = sniff_format(bytes);
    if (!content) throw IoError(name + ": not a PNG/JPEG/EXR/PFM file (corrupt or truncated)");
    if (*content != format)
        throw IoError(name + ": holds " + format_name(*content) + " data but its extension says " +
                      format_name(format));
    switch (format) {
        case FileFormat::png:
        case FileFormat::jpeg:
            return detail::decode_png_jpeg(name, bytes, format);
        case FileFormat::exr:
            return detail::decode_exr(name, bytes);
        case FileFormat::pfm:
            return detail::decode_pfm(name, bytes);
    }
    throw IoError(name + ": unsupported format");
}

void write_png(const std::filesystem::path& path, const ImageF& image, int bit_depth)
{
    if (bit_depth != 8 && bit_depth != 16)
        throw InvalidArgument(path.string() + ": PNG bit_depth must be 8 or 16 (got " + std::to_string(bit_depth) +
                              ")");
    require_pixels(path, image);
    const auto bytes =
        bit_depth == 8 ? detail::encode_png8(path.string(), image) : detail::encode_png16(path.string(), image);
    write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

void write_exr(const std::filesystem::path& path, const ImageF& image, bool colour)
{
    require_pixels(path, image);
    const auto bytes = detail::encode_exr(path.string(), image, colour);
    write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

void write_exr_layers(const std::filesystem::path& path, const std::vector<ExrLayer>& layers)
{
    if (layers.empty()) throw InvalidArgument(path.string() + ": an EXR needs at least one layer");
    std::vector<const float*> planes;
    std::vector<std::string> names;
    const ImageF& first = *layers.front().image;
    for (const ExrLayer& layer : layers) {
        require_pixels(path, *layer.image);
        const ImageF& image = *layer.image;
        if (image.width() != first.width() || image.height() != first.height())
            throw InvalidArgument(path.string() + ": layer " + layer.name + " is " + std::to_string(image.width()) +
                                  "x" + std::to_string(image.height()) + ", the first " +
                                  std::to_string(first.width()) + "x" + std::to_string(first.height()));
        if (static_cast<int>(layer.channels.size()) != image.channels())
            throw InvalidArgument(path.string() + ": layer " + layer.name + " names " +
                                  std::to_string(layer.channels.size()) + " channels of " +
                                  std::to_string(image.channels()));
        for (int c = 0; c < image.channels(); ++c) {
            planes.push_back(image.plane(c).data());
            names.push_back(layer.name + "." + layer.channels[static_cast<std::size_t>(c)]);
        }
    }
    const auto bytes = detail::encode_exr_channels(path.string(), first.width(), first.height(), planes, names,
                                                   kRec709Chromaticities);
    write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

std::span<const float> ExrChannels::plane(const std::string& name) const
{
    for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == name) return planes[c];
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw IoError("the EXR has no channel " + name + " (it has " + list + ")");
}

ExrChannels read_exr_channels(const std::filesystem::path& path)
{
    return decode_exr_channels(path.string(), read_file(path));
}

ExrChannels decode_exr_channels(const std::string& name, std::span<const unsigned char> bytes)
{
    if (sniff_format(bytes) != FileFormat::exr) throw IoError(name + ": not an EXR file");
    return detail::decode_exr_channels(name, bytes, 256);
}

void write_pfm(const std::filesystem::path& path, const ImageF& image)
{
    require_pixels(path, image);
    if (image.channels() != 1 && image.channels() != 3)
        throw IoError(path.string() + ": PFM holds 1 or 3 channels, the image has " + std::to_string(image.channels()));
    const auto bytes = detail::encode_pfm(image);
    write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

void write_image(const std::filesystem::path& path, const ImageF& image, int png_bit_depth)
{
    switch (format_from_path(path)) {
        case FileFormat::png:
            return write_png(path, image, png_bit_depth);
        case FileFormat::exr:
            return write_exr(path, image);
        case FileFormat::pfm:
            return write_pfm(path, image);
        case FileFormat::jpeg:
            throw IoError(path.string() + ": JPEG output not supported (lossy formats are input only)");
    }
}

void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix)
{
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
        std::size_t digits = 0;
        long pid = 0;
        while (prefix.size() + digits < name.size() && digits < 10 &&
               std::isdigit(static_cast<unsigned char>(name[prefix.size() + digits])))
            pid = pid * 10 + (name[prefix.size() + digits++] - '0');
        if (digits == 0 || prefix.size() + digits >= name.size() || name[prefix.size() + digits] != '-') continue;
        if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
            std::error_code ignored;
            std::filesystem::remove(it->path(), ignored);
        }
    }
}

void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes)
{
    const std::string name = path.string();
    if (!path.has_filename()) throw IoError(name + ": not a file path");
    remove_stale_temporaries(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."), temp_prefix(path));
    TempFile temp(path);

    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t put = ::write(temp.fd(), p, left);
        if (put < 0 && errno == EINTR) continue;
        if (put <= 0) fail(name, "write failed", put < 0 ? errno : EIO);
        p += put;
        left -= static_cast<std::size_t>(put);
    }
    // Replacing a file keeps its permissions, as editing it in place would.
    struct stat old {};
    if (::stat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode)) ::fchmod(temp.fd(), old.st_mode & 07777);
    // fsync before rename, or a crash can leave an empty file under the new name on some filesystems.
    if (::fsync(temp.fd()) != 0) fail(name, "fsync failed", errno);
    if (temp.close() != 0) fail(name, "close failed", errno);
    if (::rename(temp.path().c_str(), path.c_str()) != 0)
        fail(name, "cannot rename the temporary file into place", errno);
    temp.commit();
}

ImageF linear_pixels(const LoadedImage& image)
{
    const bool encoded = image.format == FileFormat::png || image.format == FileFormat::jpeg;
    return encoded ? srgb_to_linear(image.pixels) : image.pixels;
}

ImageF to_luminance(const ImageF& image)
{
    if (image.empty()) throw InvalidArgument("to_luminance: empty image");
    constexpr float wr = 0.2126f, wg = 0.7152f, wb = 0.0722f;
    ImageF out(image.width(), image.height(), 1);
    const auto lum = out.plane(0);
    const auto c0 = image.plane(0);
    // Alpha composites over white paper: c' = a*c + (1 - a).
    const auto over_white = [](float c, float a) { return a * c + (1.0f - a); };
    switch (image.channels()) {
        case 1:
            std::copy(c0.begin(), c0.end(), lum.begin());
            break;
        case 2: {
            const auto alpha = image.plane(1);
            for (std::size_t i = 0; i < lum.size(); ++i) lum[i] = over_white(c0[i], alpha[i]);
            break;
        }
        case 3: {
            const auto g = image.plane(1), b = image.plane(2);
            for (std::size_t i = 0; i < lum.size(); ++i) lum[i] = wr * c0[i] + wg * g[i] + wb * b[i];
            break;
        }
        default: {
            const auto g = image.plane(1), b = image.plane(2), alpha = image.plane(3);
            for (std::size_t i = 0; i < lum.size(); ++i)
                lum[i] = wr * over_white(c0[i], alpha[i]) + wg * over_white(g[i], alpha[i]) +
                         wb * over_white(b[i], alpha[i]);
        }
    }
    return out;
}

}  // namespace celkit::io
