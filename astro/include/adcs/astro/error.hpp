#pragma once
// Typed errors of adcs::astro (ARCHITECTURE.md "Errors": typed values, never crashes).
#include <string>

#include <tl/expected.hpp>

namespace adcs::astro {

enum class ErrorCode {
  NotFinite,        // NaN or infinity in an input
  ZeroVector,       // a vector input of zero (or near-zero) length
  OutOfRange,       // a value outside its valid domain (dates, latitudes, degrees, ...)
  ParseError,       // malformed text (TLE column, coefficient file row, ISO time)
  ChecksumError,    // TLE line checksum mismatch
  FileError,        // coefficient file missing or unreadable
  Sgp4Error,        // SGP4 propagation error; see Error::sgp4Code (Vallado codes 1..6)
};

struct Error {
  ErrorCode code{ErrorCode::OutOfRange};
  std::string field;    // the name of the bad input field, e.g. "line2.eccentricity", "decimalYear"
  std::string message;  // one human-readable line
  int sgp4Code{0};      // Vallado et al. 2006 error code when code == Sgp4Error, else 0
};

template <typename T>
using Result = tl::expected<T, Error>;

inline tl::unexpected<Error> makeError(ErrorCode code, std::string field, std::string message,
                                       int sgp4Code = 0) {
  return tl::unexpected<Error>(Error{code, std::move(field), std::move(message), sgp4Code});
}

/// Short name of an error code, for messages ("not_finite", "out_of_range", ...).
const char* errorCodeName(ErrorCode code) noexcept;

}  // namespace adcs::astro
