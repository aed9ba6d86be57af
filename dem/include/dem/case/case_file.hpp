#pragma once
/// \file case_file.hpp
/// \brief Reading TOML case files (toml++): every key checked once, unknown keys rejected.
///
/// Errors throw ssdrag::dem::CaseError with a message of the form
/// `FILE:LINE: KEY = VALUE: what is wrong (allowed: RANGE)`; unknown keys name the key, the file and the keys
/// the section knows (with a "did you mean" for near misses).
#include <string>
#include <string_view>

#include "dem/case/case_spec.hpp"

namespace ssdrag::dem {

/// Parses case text. `file` is used in messages only. Checks every key's type and range and the references
/// between sections (materials by name, snapshot times within the run). Geometry that needs the stream
/// (reachability of the solid fraction) and the time-step check are done by build_case().
[[nodiscard]] CaseSpec parse_case(std::string_view text, const std::string& file);

/// Reads and parses a case file; CaseError if it cannot be read.
[[nodiscard]] CaseSpec load_case(const std::string& path);

/// Largest solid fraction the stream placement accepts up front (random sequential addition jams near
/// 0.38 in the bulk and lower near the box's faces; beyond this value placement gets slow or fails).
inline constexpr double max_stream_solid_fraction = 0.35;

/// Default largest expected impact speed = this factor x the largest initial particle speed (two particles
/// meeting head-on at the largest speed).
inline constexpr double impact_speed_factor = 2.0;

}  // namespace ssdrag::dem
