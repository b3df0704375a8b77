#pragma once
// Number text every library prints the same way: a double that reads back exactly (shortest,
// or with 17 digits), a 64-bit hash, a byte count.

#include <cstdint>
#include <string>

namespace lc {

/// The shortest text that reads back as the same double (std::to_chars): "0.1", "1e+300",
/// "-0", "inf", "nan".
std::string shortestText(double v);

/// "%.17g": enough significant digits that the text reads back as the same double (a message
/// quoting a bad value must not round it to a good one). "0.10000000000000001", "inf", "nan".
std::string roundTripText(double v);

/// "0x%016llx": 0x and 16 lowercase hex digits, "0x00000000deadbeef".
std::string hex64(uint64_t v);

/// A byte count for messages, in binary units: "870 B", "1.2 GiB", "512 MiB" (one decimal
/// below 100 of a unit, none from 100 up).
std::string formatBytes(uint64_t bytes);

}  // namespace lc
