#pragma once
// A reader of BVH motion files (Biovision Hierarchy: HIERARCHY with ROOT, JOINT and End Site,
// OFFSET and CHANNELS; then MOTION with Frames, Frame Time and one line of values a frame) into
// a motion::Clip. Our own rather than a library's: the format is a page of text, and a strict
// reader of it can give every error at its path, line and column and bound everything it
// holds (see docs/ARCHITECTURE.md, "Importing motion").
//
// Strict and bounded: a joint list, channel list, frame count, value count or line beyond the
// limits below, a number that is not a finite decimal, a frame with too few or too many values,
// a file that ends early — each is one error at the place in the file, and nothing is returned.
// Never a crash, never unbounded memory, whatever the bytes (fuzz/bvh_fuzzer.cpp).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "base/diagnostics.h"
#include "base/source.h"
#include "motion/clip.h"

namespace improv::io {

struct BvhLimits {
  std::size_t max_joints = 1024;       // ROOT and JOINT entries (End Sites not counted)
  std::size_t max_frames = 1000000;    // the Frames: count
  std::size_t max_values = 16u << 20;  // Frames × channels
  std::size_t max_line_bytes = 1u << 16;
  double max_frame_time = 10;  // seconds; Frame Time must be in (0, this]
  double max_magnitude = 1e7;  // the largest offset, position or angle a file may give
};

// The clip that BVH text `text` holds; `file` is its id in the SourceSet, for the positions of
// errors. Nothing, after one error, when the text is not a BVH file within `limits`.
std::optional<motion::Clip> read_bvh(std::uint32_t file, std::string_view text,
                                     Diagnostics& diagnostics, const BvhLimits& limits = {});

// Reads the file at `path` (base/read_file.h: a regular file of at most kMaxMotionFileBytes, 256
// MiB, else an error at `at`), adds it to `sources` and reads it as above.
std::optional<motion::Clip> read_bvh_file(const std::string& path, SourcePos at, SourceSet& sources,
                                          Diagnostics& diagnostics, const BvhLimits& limits = {});

}  // namespace improv::io
