// 64-bit hashes for content keys and checksums of caches (the animation chain's, the segmentation's,
// the multigrid hierarchy's). Not cryptographic: they tell apart what changed, not what an adversary made.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace celkit {

inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;  // FNV-1a 64 offset basis

// FNV-1a 64 over bytes, continuing from `h`.
std::uint64_t hash_bytes(std::string_view bytes, std::uint64_t h = kFnvOffset);
// FNV-1a 64 over a file's bytes, continuing from `h` (IoError naming the file if it cannot be read).
std::uint64_t hash_file(const std::filesystem::path& file, std::uint64_t h = kFnvOffset);
// A multiply-xorshift over 8-byte words (bytes left over as FNV-1a): for buffers of megabytes, about 8x
// FNV-1a's speed; its values are its own.
std::uint64_t hash_words(std::span<const std::byte> bytes, std::uint64_t h = kFnvOffset);

}  // namespace celkit
