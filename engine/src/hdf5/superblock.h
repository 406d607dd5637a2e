// Repairs the superblock of an image taken with H5Fget_file_image (HDF5 1.10.8):
// the library clears the "open for writing" flag in the copy but keeps the checksum
// computed with the flag set, so the image does not open ("incorrect metadata
// checksum"). Found writing files in memory (hdf5_io.h, create_memory_file); the
// checksum is HDF5's, Bob Jenkins' lookup3 hashlittle with initial value 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace jammap::h5 {

inline std::uint32_t lookup3(const std::uint8_t* k, std::size_t length) {
  auto rot = [](std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
  auto word = [](const std::uint8_t* p, std::size_t n) {
    std::uint32_t w = 0;
    for (std::size_t i = 0; i < n && i < 4; ++i) w |= static_cast<std::uint32_t>(p[i]) << (8 * i);
    return w;
  };
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + static_cast<std::uint32_t>(length);
  while (length > 12) {
    a += word(k, 4), b += word(k + 4, 4), c += word(k + 8, 4);
    a -= c, a ^= rot(c, 4), c += b;
    b -= a, b ^= rot(a, 6), a += c;
    c -= b, c ^= rot(b, 8), b += a;
    a -= c, a ^= rot(c, 16), c += b;
    b -= a, b ^= rot(a, 19), a += c;
    c -= b, c ^= rot(b, 4), b += a;
    length -= 12, k += 12;
  }
  if (length == 0) return c;
  a += word(k, length), b += length > 4 ? word(k + 4, length - 4) : 0, c += length > 8 ? word(k + 8, length - 8) : 0;
  c ^= b, c -= rot(b, 14);
  a ^= c, a -= rot(c, 11);
  b ^= a, b -= rot(a, 25);
  c ^= b, c -= rot(b, 16);
  a ^= c, a -= rot(c, 4);
  b ^= a, b -= rot(a, 14);
  c ^= b, c -= rot(b, 24);
  return c;
}

// Superblock version 2 or 3 at offset 0: signature (8), version, size of offsets,
// size of lengths, flags, four addresses, then the checksum of all before it.
inline void repair_image_superblock(std::vector<std::uint8_t>& image) {
  if (image.size() < 12 || (image[8] != 2 && image[8] != 3)) return;
  const std::size_t offsets = image[9];
  const std::size_t checksum_at = 12 + 4 * offsets;
  if (image.size() < checksum_at + 4) return;
  image[11] = 0;  // closed: not open for writing (what H5Fclose leaves)
  const std::uint32_t sum = lookup3(image.data(), checksum_at);
  for (int i = 0; i < 4; ++i) image[checksum_at + i] = static_cast<std::uint8_t>(sum >> (8 * i));
}

}  // namespace jammap::h5
