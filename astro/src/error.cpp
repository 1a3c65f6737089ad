#include "adcs/astro/error.hpp"

namespace adcs::astro {

const char* errorCodeName(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::NotFinite: return "not_finite";
    case ErrorCode::ZeroVector: return "zero_vector";
    case ErrorCode::OutOfRange: return "out_of_range";
    case ErrorCode::ParseError: return "parse_error";
    case ErrorCode::ChecksumError: return "checksum_error";
    case ErrorCode::FileError: return "file_error";
    case ErrorCode::Sgp4Error: return "sgp4_error";
  }
  return "unknown";
}

}  // namespace adcs::astro
