// Content hashes (core/hash.hpp).
#include "celkit/core/hash.hpp"

#include <cstring>
#include <fstream>

#include "celkit/core/error.hpp"

namespace celkit {

namespace {
constexpr std::uint64_t kFnvPrime = 1099511628211ull;
}

std::uint64_t hash_bytes(std::string_view bytes, std::uint64_t h)
{
    for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * kFnvPrime;
    return h;
}

std::uint64_t hash_file(const std::filesystem::path& file, std::uint64_t h)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw IoError(file.string() + ": cannot be read");
    char buffer[1 << 16];
    while (in) {
        in.read(buffer, sizeof buffer);
        h = hash_bytes(std::string_view(buffer, static_cast<std::size_t>(in.gcount())), h);
    }
    if (in.bad()) throw IoError(file.string() + ": read failed");
    return h;
}

std::uint64_t hash_words(std::span<const std::byte> bytes, std::uint64_t h)
{
    std::size_t i = 0;
    for (; i + 8 <= bytes.size(); i += 8) {
        std::uint64_t v;
        std::memcpy(&v, bytes.data() + i, 8);
        h = (h ^ v) * kFnvPrime;
        h ^= h >> 29;
    }
    for (; i < bytes.size(); ++i) h = (h ^ std::to_integer<std::uint64_t>(bytes[i])) * kFnvPrime;
    return h;
}

}  // namespace celkit
