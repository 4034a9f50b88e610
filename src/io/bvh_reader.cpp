#include "io/bvh_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "base/read_file.h"

namespace improv::io {

namespace {

// A run of characters between white space, with where it starts.
struct Token {
  std::string_view text;
  SourcePos pos;
};

// What a joint's CHANNELS line names: positions and rotations about x, y, z.
enum class ChannelKind : std::uint8_t {
  x_position,
  y_position,
  z_position,
  x_rotation,
  y_rotation,
  z_rotation
};

struct JointChannels {
  std::uint32_t first = 0;  // the joint's first value in a frame's line
  std::uint8_t count = 0;
  ChannelKind kinds[6] = {};
};

// Thrown at the first error (after reporting it), caught by read_bvh: never leaves this file.
struct Stop {};

class Reader {
 public:
  Reader(std::uint32_t file, std::string_view text, Diagnostics& diagnostics,
         const BvhLimits& limits)
      : file_(file), text_(text), diagnostics_(diagnostics), limits_(limits) {}

  motion::Clip read() {
    motion::Clip clip;
    expect_word("HIERARCHY", "'HIERARCHY' to begin a BVH file");
    Token root = next("'ROOT' and the root joint");
    if (root.text != "ROOT")
      fail(root.pos, fmt::format("expected 'ROOT', found '{}'", shown(root.text)));
    read_hierarchy(clip, root.pos);
    expect_word("MOTION", "'MOTION' after the hierarchy");
    expect_word("Frames:", "'Frames:' and the number of frames");
    Token count = next("the number of frames");
    const double frames = number(count);
    if (frames < 1 || frames != std::floor(frames)) {
      fail(count.pos,
           fmt::format("the number of frames must be a whole number of at least 1, not {}",
                       shown(count.text)));
    }
    if (frames > static_cast<double>(limits_.max_frames)) {
      fail(count.pos, fmt::format("{} frames is more than the {} a file may have",
                                  shown(count.text), limits_.max_frames));
    }
    clip.frame_count = static_cast<std::uint32_t>(frames);
    // What the clip will hold: a value a channel and a rotation a joint, each frame.
    const std::size_t per_frame = std::max<std::size_t>(channel_count_, clip.joints.size());
    if (static_cast<double>(clip.frame_count) * static_cast<double>(per_frame) >
        static_cast<double>(limits_.max_values)) {
      fail(count.pos,
           fmt::format("{} frames of {} joints and {} channels is more than the {} "
                       "values a file may have",
                       clip.frame_count, clip.joints.size(), channel_count_, limits_.max_values));
    }
    expect_word("Frame", "'Frame Time:' and the seconds between frames");
    expect_word("Time:", "'Time:' after 'Frame'");
    Token time = next("the seconds between frames");
    clip.frame_time = number(time);
    if (!(clip.frame_time > 0) || clip.frame_time > limits_.max_frame_time) {
      fail(time.pos,
           fmt::format("the frame time must be more than 0 and at most {} seconds, not {}",
                       limits_.max_frame_time, shown(time.text)));
    }
    read_frames(clip);
    return clip;
  }

 private:
  // --- tokens ----------------------------------------------------------------------------------

  // The next token, or nothing at the end of the text. Checks each line's length on the way.
  std::optional<Token> scan() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        ++at_;
        ++line_;
        line_start_ = at_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++at_;
      } else {
        break;
      }
      check_line();
    }
    if (at_ >= text_.size()) return std::nullopt;
    const std::size_t start = at_;
    while (at_ < text_.size() && text_[at_] != ' ' && text_[at_] != '\t' && text_[at_] != '\r' &&
           text_[at_] != '\n') {
      ++at_;
      check_line();
    }
    return Token{text_.substr(start, at_ - start), pos_at(start)};
  }

  void check_line() {
    if (at_ - line_start_ > limits_.max_line_bytes) {
      fail(pos_at(line_start_), fmt::format("this line is longer than the {} bytes a line may have",
                                            limits_.max_line_bytes));
    }
  }

  std::optional<Token> peek() {
    if (!peeked_) peeked_ = scan();
    return *peeked_;
  }

  Token next(std::string_view expected) {
    std::optional<Token> t = peek();
    peeked_.reset();
    if (!t) fail(end_pos(), fmt::format("the file ends where {} should be", expected));
    return *t;
  }

  void expect_word(std::string_view word, std::string_view expected) {
    Token t = next(expected);
    if (t.text != word)
      fail(t.pos, fmt::format("expected {}, found '{}'", expected, shown(t.text)));
  }

  SourcePos pos_at(std::size_t offset) const {
    return {file_, line_, static_cast<std::uint32_t>(offset - line_start_ + 1)};
  }
  SourcePos end_pos() const { return pos_at(at_); }

  // At most 40 bytes of a token, for a message.
  static std::string shown(std::string_view text) {
    return text.size() <= 40 ? std::string(text) : std::string(text.substr(0, 40)) + "...";
  }

  [[noreturn]] void fail(SourcePos pos, std::string message) {
    diagnostics_.error(pos, std::move(message));
    throw Stop{};
  }

  // A finite decimal number within max_magnitude.
  double number(const Token& t) {
    double value = 0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    if (first != last && *first == '+') ++first;  // from_chars takes no '+'
    auto [end, error] = std::from_chars(first, last, value, std::chars_format::general);
    if (error != std::errc{} || end != last || !std::isfinite(value)) {
      fail(t.pos, fmt::format("expected a number, found '{}'", shown(t.text)));
    }
    if (std::fabs(value) > limits_.max_magnitude) {
      fail(t.pos, fmt::format("{} is larger than the {} a value may be", shown(t.text),
                              limits_.max_magnitude));
    }
    return value;
  }

  // --- the hierarchy ---------------------------------------------------------------------------

  // ROOT name { OFFSET x y z CHANNELS n ... (JOINT name { ... } | End Site { OFFSET x y z })* }
  // read with an explicit stack of open joints, so no nesting overflows ours.
  void read_hierarchy(motion::Clip& clip, SourcePos root_pos) {
    std::vector<std::uint32_t> open;  // joints whose '}' is still to come
    begin_joint(clip, motion::kNoJoint, root_pos, open);
    while (!open.empty()) {
      Token t = next("'JOINT', 'End Site' or '}'");
      if (t.text == "}") {
        open.pop_back();
      } else if (t.text == "JOINT") {
        begin_joint(clip, open.back(), t.pos, open);
      } else if (t.text == "End") {
        expect_word("Site", "'Site' after 'End'");
        motion::Joint& joint = clip.joints[open.back()];
        if (joint.has_end) fail(t.pos, fmt::format("joint '{}' has a second End Site", joint.name));
        expect_word("{", "'{' to open the End Site");
        expect_word("OFFSET", "'OFFSET' and the End Site's position");
        joint.end = vec3();
        joint.has_end = true;
        expect_word("}", "'}' to close the End Site");
      } else if (t.text == "ROOT") {
        fail(t.pos, "a second ROOT inside a joint: one skeleton a file");
      } else {
        fail(t.pos, fmt::format("expected 'JOINT', 'End Site' or '}}', found '{}'", shown(t.text)));
      }
    }
  }

  void begin_joint(motion::Clip& clip, std::uint32_t parent, SourcePos pos,
                   std::vector<std::uint32_t>& open) {
    if (clip.joints.size() >= limits_.max_joints) {
      fail(pos, fmt::format("more than the {} joints a file may have", limits_.max_joints));
    }
    Token name = next("the joint's name");
    if (name.text == "{") fail(name.pos, "expected the joint's name before '{'");
    motion::Joint joint;
    joint.name = std::string(name.text);
    joint.parent = parent;
    for (const motion::Joint& other : clip.joints) {
      if (other.name == joint.name) {
        fail(name.pos, fmt::format("a second joint named '{}'", shown(joint.name)));
      }
    }
    expect_word("{", "'{' to open the joint");
    expect_word("OFFSET", "'OFFSET' and the joint's position in its parent");
    joint.offset = vec3();
    JointChannels channels;
    channels.first = channel_count_;
    std::optional<Token> t = peek();
    if (t && t->text == "CHANNELS") {
      next("CHANNELS");
      Token count = next("the number of channels");
      const double n = number(count);
      if (n < 0 || n > 6 || n != std::floor(n)) {
        fail(count.pos, fmt::format("a joint has from 0 to 6 channels, not {}", shown(count.text)));
      }
      channels.count = static_cast<std::uint8_t>(n);
      bool seen[6] = {};
      for (std::uint8_t i = 0; i < channels.count; ++i) {
        Token c = next("a channel name such as 'Zrotation'");
        const ChannelKind kind = channel_kind(c);
        if (seen[static_cast<int>(kind)]) {
          fail(c.pos, fmt::format("channel '{}' twice in one joint", shown(c.text)));
        }
        seen[static_cast<int>(kind)] = true;
        channels.kinds[i] = kind;
      }
    } else if (parent == motion::kNoJoint) {
      // A root without channels does not move; allowed, as joints without channels are.
    }
    channel_count_ += channels.count;
    channels_.push_back(channels);
    open.push_back(static_cast<std::uint32_t>(clip.joints.size()));
    clip.joints.push_back(std::move(joint));
  }

  ChannelKind channel_kind(const Token& c) {
    static constexpr std::string_view kNames[6] = {"Xposition", "Yposition", "Zposition",
                                                   "Xrotation", "Yrotation", "Zrotation"};
    for (int k = 0; k < 6; ++k) {
      if (c.text == kNames[k]) return static_cast<ChannelKind>(k);
    }
    fail(c.pos,
         fmt::format("expected a channel (Xposition … Zrotation), found '{}'", shown(c.text)));
  }

  motion::Vec3 vec3() {
    motion::Vec3 v;
    v.x = number(next("three numbers (x y z)"));
    v.y = number(next("three numbers (x y z)"));
    v.z = number(next("three numbers (x y z)"));
    return v;
  }

  // --- the frames ------------------------------------------------------------------------------

  void read_frames(motion::Clip& clip) {
    const std::size_t joints = clip.joints.size();
    // Filled frame by frame, in order: reserved, not written twice.
    clip.rotations.reserve(static_cast<std::size_t>(clip.frame_count) * joints);
    clip.root_positions.reserve(clip.frame_count);
    std::vector<double> values(channel_count_);
    for (std::uint32_t frame = 0; frame < clip.frame_count; ++frame) {
      if (!fast_frame(values)) slow_frame(clip, frame, values);
      for (std::size_t j = 0; j < joints; ++j) {
        const JointChannels& channels = channels_[j];
        motion::Quat rotation;
        motion::Vec3 position = clip.joints[j].offset;
        bool positioned = false;
        for (std::uint8_t c = 0; c < channels.count; ++c) {
          const double v = values[channels.first + c];
          const int k = static_cast<int>(channels.kinds[c]);
          if (k >= 3) {
            // BVH's order: the channels as listed, R = R1 · R2 · R3, so the last applies first.
            rotation = then_about(rotation, k - 3, v);
          } else {
            (k == 0 ? position.x : k == 1 ? position.y : position.z) = v;
            positioned = true;
          }
        }
        clip.rotations.push_back(rotation);
        if (j == 0) clip.root_positions.push_back(positioned ? position : clip.joints[0].offset);
      }
    }
    if (std::optional<Token> extra = peek()) {
      fail(extra->pos, fmt::format("more than the {} frames the file says it has ('{}')",
                                   clip.frame_count, shown(extra->text)));
    }
  }

  // q · axis_rotation(axis, degrees), with the product's zero terms left out (a quarter of the
  // multiplications: a take of a million frames turns every joint three times a frame).
  static motion::Quat then_about(const motion::Quat& q, int axis, double degrees) {
    const double half = degrees * (std::numbers::pi / 360.0), s = std::sin(half),
                 c = std::cos(half);
    switch (axis) {
      case 0:
        return {q.w * c - q.x * s, q.w * s + q.x * c, q.y * c + q.z * s, q.z * c - q.y * s};
      case 1:
        return {q.w * c - q.y * s, q.x * c - q.z * s, q.w * s + q.y * c, q.z * c + q.x * s};
      default:
        return {q.w * c - q.z * s, q.x * c + q.y * s, q.y * c - q.x * s, q.w * s + q.z * c};
    }
  }

  // One frame's line read straight from the text, the common case of a long take: its values,
  // each a finite decimal within the limits, on one line of at most max_line_bytes, then the
  // line's end. False, having moved nothing, for anything else, which slow_frame then reads
  // token by token to say what is wrong and where.
  bool fast_frame(std::vector<double>& values) {
    if (peeked_ || channel_count_ == 0) return false;
    std::size_t at = at_;
    const char* const text = text_.data();
    const std::size_t size = text_.size();
    auto blank = [&](std::size_t i) {
      return text[i] == ' ' || text[i] == '\t' || text[i] == '\r';
    };
    // Blank lines before the frame, as the token reader skips them.
    std::size_t line_start = line_start_;
    std::uint32_t lines = 0;
    for (;;) {
      while (at < size && blank(at)) ++at;
      if (at - line_start > limits_.max_line_bytes) return false;
      if (at < size && text[at] == '\n') {
        ++at, ++lines, line_start = at;
        continue;
      }
      break;
    }
    for (std::uint32_t i = 0; i < channel_count_; ++i) {
      while (at < size && blank(at)) ++at;
      if (at >= size || text[at] == '\n') return false;
      const char* first = text + at;
      if (*first == '+') ++first;
      double value = 0;
      auto [end, error] = std::from_chars(first, text + size, value, std::chars_format::general);
      if (error != std::errc{} || (end != text + size && !blank(end - text) && *end != '\n') ||
          !std::isfinite(value) || std::fabs(value) > limits_.max_magnitude) {
        return false;
      }
      values[i] = value;
      at = static_cast<std::size_t>(end - text);
    }
    while (at < size && blank(at)) ++at;
    if (at < size && text[at] != '\n') return false;  // more values than the channels need
    if (at - line_start > limits_.max_line_bytes) return false;
    if (at < size) ++at, ++lines, line_start = at;
    at_ = at;
    line_ += lines;
    line_start_ = line_start;
    return true;
  }

  // One frame token by token, with an error at the place for whatever is wrong.
  void slow_frame(const motion::Clip& clip, std::uint32_t frame, std::vector<double>& values) {
    {
      std::uint32_t line = 0;
      for (std::uint32_t i = 0; i < channel_count_; ++i) {
        std::optional<Token> t = peek();
        if (!t) {
          fail(end_pos(), fmt::format("the file ends in frame {} of {} ({} of its {} values)",
                                      frame + 1, clip.frame_count, i, channel_count_));
        }
        if (i == 0) {
          line = t->pos.line;
        } else if (t->pos.line != line) {
          fail(t->pos, fmt::format("frame {} has {} values, not the {} the channels need",
                                   frame + 1, i, channel_count_));
        }
        values[i] = number(next("a value"));
      }
      std::optional<Token> after = peek();
      if (after && channel_count_ > 0 && after->pos.line == line) {
        fail(after->pos, fmt::format("frame {} has more than the {} values the channels need",
                                     frame + 1, channel_count_));
      }
    }
  }

  std::uint32_t file_;
  std::string_view text_;
  Diagnostics& diagnostics_;
  const BvhLimits& limits_;
  std::size_t at_ = 0, line_start_ = 0;
  std::uint32_t line_ = 1;
  std::optional<std::optional<Token>> peeked_;
  std::vector<JointChannels> channels_;  // by joint
  std::uint32_t channel_count_ = 0;
};

}  // namespace

std::optional<motion::Clip> read_bvh(std::uint32_t file, std::string_view text,
                                     Diagnostics& diagnostics, const BvhLimits& limits) {
  try {
    return Reader(file, text, diagnostics, limits).read();
  } catch (const Stop&) {
    return std::nullopt;
  }
}

std::optional<motion::Clip> read_bvh_file(const std::string& path, SourcePos at, SourceSet& sources,
                                          Diagnostics& diagnostics, const BvhLimits& limits) {
  std::optional<std::string> text = read_file(path, at, diagnostics, kMaxMotionFileBytes);
  if (!text) return std::nullopt;
  const std::uint32_t file = sources.add(path, std::move(*text));
  return read_bvh(file, sources.file(file).text(), diagnostics, limits);
}

}  // namespace improv::io
