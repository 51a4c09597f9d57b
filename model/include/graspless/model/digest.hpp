#pragma once

#include <string>
#include <string_view>

namespace graspless {

// The SHA-256 of `data` as 64 lowercase hex digits.
std::string sha256_hex(std::string_view data);

// How files name a digest: the algorithm, a colon and the hex digits ("sha256:9f86d0...").
std::string sha256_digest(std::string_view data);

}  // namespace graspless
