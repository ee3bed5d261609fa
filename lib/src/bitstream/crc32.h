// CRC-32 (ISO-HDLC, the zlib / PNG polynomial 0xEDB88320 reflected), spec A.2.2: every
// section ends with the CRC of its preceding bytes, so a single altered byte is detected.
#pragma once
#include <cstddef>
#include <cstdint>

namespace morphpack {
uint32_t Crc32(const uint8_t* data, size_t size);
}
